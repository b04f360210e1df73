#include "formation/hardware/transport.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <memory>

namespace formation::hardware {

namespace {

[[noreturn]] void fail(const std::string& what, int err) { throw LinkError(what + ": " + std::strerror(err)); }

const char* file_kind(mode_t mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISBLK(mode)) return "a block device";
  return "not a character device";
}

// Waits for fd to be readable; false on timeout. EINTR counts as a timeout
// so a signal (Ctrl-C) gets back to the caller promptly.
bool wait_readable(int fd, std::chrono::milliseconds timeout, const std::string& where) {
  pollfd p{fd, POLLIN, 0};
  const int n = ::poll(&p, 1, static_cast<int>(timeout.count()));
  if (n < 0) {
    if (errno == EINTR) return false;
    fail("waiting for " + where, errno);
  }
  return n > 0;
}

using AddressList = std::unique_ptr<addrinfo, decltype(&::freeaddrinfo)>;

AddressList resolve(const std::string& host, std::uint16_t port, bool passive) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  if (passive) hints.ai_flags = AI_PASSIVE;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  const int rc = ::getaddrinfo(host.empty() ? nullptr : host.c_str(), service.c_str(), &hints, &found);
  if (rc != 0) throw AddressError("cannot resolve '" + host + "': " + ::gai_strerror(rc));
  return AddressList(found, &::freeaddrinfo);
}

// A UDP socket for the first address, connected to it (a robot) or bound
// to it (the emulator's side).
FileDescriptor udp_socket(const addrinfo& ai, bool bind_to, int flags, const std::string& where) {
  FileDescriptor fd(::socket(ai.ai_family, ai.ai_socktype | SOCK_CLOEXEC | flags, ai.ai_protocol));
  if (!fd.valid()) fail("cannot open a UDP socket for " + where, errno);
  const int rc = bind_to ? ::bind(fd.get(), ai.ai_addr, ai.ai_addrlen) : ::connect(fd.get(), ai.ai_addr, ai.ai_addrlen);
  if (rc != 0) {
    const int err = errno;
    throw AddressError((bind_to ? "cannot listen on " : "cannot connect to ") + where + ": " + std::strerror(err));
  }
  return fd;
}

class UdpLink final : public Transport {
 public:
  UdpLink(const std::string& host, std::uint16_t port) : where_("udp://" + host + ":" + std::to_string(port)) {
    // Connected: datagrams from anyone but the robot are not delivered.
    fd_ = udp_socket(*resolve(host, port, false), false, 0, where_);
  }

  void send(std::span<const std::uint8_t> bytes) override {
    const ssize_t n = ::send(fd_.get(), bytes.data(), bytes.size(), MSG_NOSIGNAL);
    // A refused datagram (nothing listening yet) is a lost one, as on a
    // radio link: the watchdog and the link timeout deal with it.
    if (n < 0 && errno != ECONNREFUSED && errno != EAGAIN && errno != EINTR) fail("cannot send to " + where_, errno);
  }

  bool receive(x80::StreamDecoder& into, std::chrono::milliseconds timeout) override {
    if (!wait_readable(fd_.get(), timeout, where_)) return false;
    bool any = false;
    std::array<std::uint8_t, 2048> buf{};
    // Up to kMaxReceiveBytes a call: a flooding peer must not hold the
    // caller past its deadlines (nor past a signal).
    std::size_t taken = 0;
    while (taken < kMaxReceiveBytes) {
      const ssize_t n = ::recv(fd_.get(), buf.data(), buf.size(), MSG_DONTWAIT);
      if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR || errno == ECONNREFUSED) return any;
        fail("cannot receive from " + where_, errno);
      }
      into.push(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)), true);
      taken += std::max<std::size_t>(static_cast<std::size_t>(n), 1);
      any = true;
    }
    return any;
  }

  const std::string& describe() const override { return where_; }

 private:
  std::string where_;
  FileDescriptor fd_;
};

class SerialLink final : public Transport {
 public:
  explicit SerialLink(const std::string& device) : where_(device) {
    // Looked at before it is opened: opening some devices does something
    // (a watchdog starts, a tape rewinds), and a regular file would take
    // X80 frames into it.
    struct stat before {};
    if (::stat(device.c_str(), &before) != 0) {
      const int err = errno;
      throw AddressError("cannot use serial device " + device + ": " + std::strerror(err));
    }
    if (!S_ISCHR(before.st_mode))
      throw AddressError(device + " is " + file_kind(before.st_mode) +
                         ", not a serial device (a character device that is a terminal)");
    fd_ = FileDescriptor(::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
    if (!fd_.valid()) {
      const int err = errno;
      throw AddressError("cannot open serial device " + device + ": " + std::strerror(err));
    }
    struct stat opened {};
    if (::fstat(fd_.get(), &opened) != 0 || opened.st_dev != before.st_dev || opened.st_ino != before.st_ino)
      throw AddressError(device + " changed while it was being opened");
    termios tio{};
    // A terminal has termios; /dev/zero, /dev/null or a sound card do not.
    if (!::isatty(fd_.get()) || ::tcgetattr(fd_.get(), &tio) != 0)
      throw AddressError(device + " is a character device but not a terminal, so not a serial port");
    ::cfmakeraw(&tio);  // 8 data bits, no parity, 1 stop bit
    ::cfsetispeed(&tio, B115200);
    ::cfsetospeed(&tio, B115200);
    if (::tcsetattr(fd_.get(), TCSAFLUSH, &tio) != 0) fail("cannot set up serial device " + device, errno);
    ::tcflush(fd_.get(), TCIOFLUSH);
  }

  void send(std::span<const std::uint8_t> bytes) override {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd_.get(), bytes.data() + done, bytes.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        if (errno == EAGAIN) {
          pollfd p{fd_.get(), POLLOUT, 0};
          if (::poll(&p, 1, 100) <= 0) throw LinkError("serial device " + where_ + " does not take bytes");
          continue;
        }
        fail("cannot write to " + where_, errno);
      }
      done += static_cast<std::size_t>(n);
    }
  }

  // One read of at most 512 bytes a call, within kMaxReceiveBytes.
  bool receive(x80::StreamDecoder& into, std::chrono::milliseconds timeout) override {
    if (!wait_readable(fd_.get(), timeout, where_)) return false;
    std::array<std::uint8_t, 512> buf{};
    const ssize_t n = ::read(fd_.get(), buf.data(), buf.size());
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) return false;
      fail("cannot read from " + where_, errno);
    }
    into.push(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)));
    return n > 0;
  }

  const std::string& describe() const override { return where_; }

 private:
  std::string where_;
  FileDescriptor fd_;
};

}  // namespace

FileDescriptor& FileDescriptor::operator=(FileDescriptor&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.release();
  }
  return *this;
}

FileDescriptor::~FileDescriptor() {
  if (fd_ >= 0) ::close(fd_);
}

LinkAddress parse_link_address(const std::string& text) {
  if (text.empty()) throw AddressError("an empty address (want HOST:PORT or a serial device's path)");
  if (text.front() == '/') return LinkAddress{LinkAddress::Kind::serial, text, 0};
  LinkAddress a;
  const std::size_t colon = text.rfind(':');
  a.host = text.substr(0, colon);
  if (a.host.empty()) throw AddressError("no host in '" + text + "'");
  if (colon != std::string::npos) {
    const std::string p = text.substr(colon + 1);
    unsigned value = 0;
    const auto [end, ec] = std::from_chars(p.data(), p.data() + p.size(), value);
    if (ec != std::errc() || end != p.data() + p.size() || value == 0 || value > 65535)
      throw AddressError("bad port '" + p + "' in '" + text + "' (want 1 to 65535)");
    a.port = static_cast<std::uint16_t>(value);
  }
  return a;
}

std::string to_string(const LinkAddress& a) {
  return a.kind == LinkAddress::Kind::serial ? a.host : a.host + ":" + std::to_string(a.port);
}

std::unique_ptr<Transport> open_udp(const std::string& host, std::uint16_t port) {
  return std::make_unique<UdpLink>(host, port);
}

std::unique_ptr<Transport> open_serial(const std::string& device) { return std::make_unique<SerialLink>(device); }

std::unique_ptr<Transport> open_link(const LinkAddress& a) {
  return a.kind == LinkAddress::Kind::serial ? open_serial(a.host) : open_udp(a.host, a.port);
}

std::string to_string(const UdpPeer& peer) {
  in_addr a{};
  a.s_addr = htonl(peer.address);
  std::array<char, INET_ADDRSTRLEN> text{};
  ::inet_ntop(AF_INET, &a, text.data(), text.size());
  return std::string(text.data()) + ":" + std::to_string(peer.port);
}

UdpServer::UdpServer(const std::string& host, std::uint16_t port) {
  const std::string where = host + ":" + std::to_string(port);
  fd_ = udp_socket(*resolve(host, port, true), true, SOCK_NONBLOCK, where);
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  if (::getsockname(fd_.get(), reinterpret_cast<sockaddr*>(&bound), &len) != 0) fail("getsockname on " + where, errno);
  port_ = ntohs(bound.sin_port);
}

std::optional<Datagram> UdpServer::receive() {
  Datagram d;
  d.bytes.resize(2048);
  sockaddr_in from{};
  socklen_t len = sizeof from;
  const ssize_t n = ::recvfrom(fd_.get(), d.bytes.data(), d.bytes.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR || errno == ECONNREFUSED) return std::nullopt;
    fail("cannot receive on port " + std::to_string(port_), errno);
  }
  d.bytes.resize(static_cast<std::size_t>(n));
  if (from.sin_family == AF_INET && len >= sizeof from) d.from = {ntohl(from.sin_addr.s_addr), ntohs(from.sin_port)};
  return d;
}

void UdpServer::send(const UdpPeer& to, std::span<const std::uint8_t> bytes) {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(to.address);
  addr.sin_port = htons(to.port);
  const ssize_t n = ::sendto(fd_.get(), bytes.data(), bytes.size(), MSG_NOSIGNAL,
                             reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
  if (n < 0 && errno != EAGAIN && errno != ECONNREFUSED && errno != EINTR)
    fail("cannot send from port " + std::to_string(port_), errno);
}

bool is_loopback(const std::string& host) {
  if (host == "localhost") return true;
  in_addr a{};
  if (::inet_pton(AF_INET, host.c_str(), &a) != 1) return false;
  return (ntohl(a.s_addr) >> 24) == 127;  // 127.0.0.0/8
}

}  // namespace formation::hardware

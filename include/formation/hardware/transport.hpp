#pragma once

// The links an X80 is reached over: UDP to its WiFi module (port 10001 by
// default) or a serial line at 115200 baud, 8N1, raw. Each owns its file
// descriptor; failures at this boundary throw LinkError with what was
// being done and to which address.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "formation/hardware/x80_protocol.hpp"

namespace formation::hardware {

inline constexpr std::uint16_t kX80DefaultPort = 10001;

class LinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file descriptor closed when it goes out of scope.
class FileDescriptor {
 public:
  FileDescriptor() = default;
  explicit FileDescriptor(int fd) : fd_(fd) {}
  FileDescriptor(FileDescriptor&& o) noexcept : fd_(o.release()) {}
  FileDescriptor& operator=(FileDescriptor&& o) noexcept;
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor();

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }

 private:
  int fd_ = -1;
};

/// A byte link to one robot.
class Transport {
 public:
  virtual ~Transport() = default;
  /// Sends the bytes (one datagram on UDP); throws LinkError on failure.
  virtual void send(std::span<const std::uint8_t> bytes) = 0;
  /// Waits up to `timeout` for bytes and pushes what arrives into the
  /// decoder (a datagram at a time, each marked as a whole message, on
  /// UDP). Returns whether anything arrived.
  virtual bool receive(x80::StreamDecoder& into, std::chrono::milliseconds timeout) = 0;
  /// Where it goes, for messages.
  virtual const std::string& describe() const = 0;
};

/// Where a robot is: a HOST:PORT (or HOST, on port 10001) for UDP, or a
/// path starting with '/' for a serial device.
struct LinkAddress {
  enum class Kind { udp, serial };
  Kind kind = Kind::udp;
  std::string host;  // or the device's path
  std::uint16_t port = kX80DefaultPort;
};
/// Parses an address; nullopt (with why) when it is not one.
std::optional<LinkAddress> parse_link_address(const std::string& text, std::string* why = nullptr);
std::string to_string(const LinkAddress& a);

/// A UDP socket connected to the robot.
std::unique_ptr<Transport> open_udp(const std::string& host, std::uint16_t port);
/// A serial line, raw 8N1 at 115200 baud.
std::unique_ptr<Transport> open_serial(const std::string& device);
std::unique_ptr<Transport> open_link(const LinkAddress& address);

/// A UDP socket bound to a local address, answering whoever wrote to it
/// last: the emulator's side of the link.
class UdpServer {
 public:
  /// Binds host:port (port 0: any free one); throws LinkError.
  UdpServer(const std::string& host, std::uint16_t port);
  ~UdpServer();
  UdpServer(const UdpServer&) = delete;
  UdpServer& operator=(const UdpServer&) = delete;

  /// The port it is bound to.
  std::uint16_t port() const { return port_; }
  int fd() const { return fd_.get(); }
  /// The next datagram waiting, if any (does not block); its sender
  /// becomes the peer replies go to.
  std::optional<std::vector<std::uint8_t>> receive();
  /// Sends to the peer, if one has written; false when there is none yet.
  bool send(std::span<const std::uint8_t> bytes);
  bool has_peer() const { return has_peer_; }

 private:
  FileDescriptor fd_;
  std::uint16_t port_ = 0;
  struct Peer;
  std::unique_ptr<Peer> peer_;
  bool has_peer_ = false;
};

}  // namespace formation::hardware

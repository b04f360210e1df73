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
#include "formation/plant/plant.hpp"

namespace formation::hardware {

inline constexpr std::uint16_t kX80DefaultPort = 10001;
/// The most one receive() takes: about 60 feedback frames, a second of
/// every stream at 20 Hz.
inline constexpr std::size_t kMaxReceiveBytes = 4096;

/// The link failed while in use (no feedback, implausible feedback, a
/// robot that would not stop): the run ends with exit status 3.
class LinkError : public plant::LinkLost {
 public:
  using plant::LinkLost::LinkLost;
};

/// The address cannot be a robot's: it does not resolve, the port cannot
/// be bound, or the path is not a serial device. A mistake of the caller's,
/// found before anything was sent (exit status 2).
class AddressError : public std::runtime_error {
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
  /// UDP). Returns whether anything arrived. Takes at most
  /// kMaxReceiveBytes a call, so a peer or a device that never runs dry
  /// cannot hold the caller.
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
/// Parses an address; throws AddressError saying what is wrong when it is
/// not one.
LinkAddress parse_link_address(const std::string& text);
std::string to_string(const LinkAddress& a);

/// A UDP socket connected to the robot; AddressError when the host does
/// not resolve.
std::unique_ptr<Transport> open_udp(const std::string& host, std::uint16_t port);
/// A serial line, raw 8N1 at 115200 baud. The path must be a character
/// device that is a terminal (a serial port, a USB serial adapter, a
/// pseudo-terminal): anything else (a file, a FIFO, /dev/zero) is refused
/// with AddressError before it is written to.
std::unique_ptr<Transport> open_serial(const std::string& device);
std::unique_ptr<Transport> open_link(const LinkAddress& address);

/// Who sent a datagram: an IPv4 address and port.
struct UdpPeer {
  std::uint32_t address = 0;  ///< host byte order
  std::uint16_t port = 0;
  bool operator==(const UdpPeer&) const = default;
};
std::string to_string(const UdpPeer& peer);

/// A datagram and its sender.
struct Datagram {
  std::vector<std::uint8_t> bytes;
  UdpPeer from;
};

/// A UDP socket bound to a local address: the emulator's side of the
/// link. Whom it answers is the caller's choice (the emulator keeps to one
/// peer, see Emulator).
class UdpServer {
 public:
  /// Binds host:port (port 0: any free one); AddressError when it cannot.
  UdpServer(const std::string& host, std::uint16_t port);

  /// The port it is bound to.
  std::uint16_t port() const { return port_; }
  int fd() const { return fd_.get(); }
  /// The next datagram waiting, if any (does not block).
  std::optional<Datagram> receive();
  /// Sends to a peer; a peer gone away is a datagram lost, not an error.
  void send(const UdpPeer& to, std::span<const std::uint8_t> bytes);

 private:
  FileDescriptor fd_;
  std::uint16_t port_ = 0;
};

/// Whether an address (a host name or a dotted quad) is this machine's
/// loopback only, so that no other machine can reach what is bound to it.
bool is_loopback(const std::string& host);

}  // namespace formation::hardware

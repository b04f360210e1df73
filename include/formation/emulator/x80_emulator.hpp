#pragma once

// An emulated X80: a PMS5005 board that answers the protocol exactly as
// the driver expects, on a robot that moves in a simulated world. The
// wheels follow the velocity (or PWM) set points, the encoders count and
// wrap, the sonars and infrared sensors read the world through the
// simulator's range sensing and are put on the wire as centimetres and AD
// values. The board's watchdog stops the motors and pauses the streams
// when the host falls silent.
//
// What the thesis does not say and the emulator chooses (docs/hardware.md):
// each stream is sent every feedback_period_s (20 Hz) once requested; the
// watchdog trips after watchdog_s (1 s) without a frame from the host;
// suspend stops the motors until the next motion command; frames it does
// not know, or that are not for the board, are counted and ignored.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "formation/geometry/pose2.hpp"
#include "formation/geometry/shapes.hpp"
#include "formation/hardware/transport.hpp"
#include "formation/hardware/x80_physics.hpp"
#include "formation/hardware/x80_protocol.hpp"
#include "formation/robot/robot_model.hpp"
#include "formation/world/world.hpp"

namespace formation::emulator {

// The protocol and the links are the driver's (the hardware layer): the
// board speaks what the host expects because it shares its codec.
namespace x80 = hardware::x80;
using hardware::AddressError;
using hardware::Datagram;
using hardware::kX80DefaultPort;
using hardware::UdpPeer;
using hardware::UdpServer;

struct BoardOptions {
  double feedback_period_s = 0.05;                      ///< each requested stream, this often [s]
  double watchdog_s = 1.0;                              ///< host silent this long: motors stop, streams pause [s]
  double step_s = 0.005;                                ///< the physics' step [s]
  double top_wheel_speed_mps = x80::kTopWheelSpeedMps;  ///< set points beyond it are clipped
};

/// What a board has counted.
struct BoardStats {
  std::uint64_t frames = 0;          ///< frames taken from the host
  std::uint64_t ignored = 0;         ///< unknown, malformed or not for the board
  std::uint64_t watchdog_trips = 0;  ///< times the host fell silent
  std::uint64_t stalls = 0;          ///< physics steps the footprint was blocked
};

/// Faults put on a link for tests: each datagram is lost, corrupted (one
/// bit flipped), duplicated, held back behind later ones, or delayed, with
/// the given probabilities, from a seeded stream.
struct FaultOptions {
  double loss = 0.0;
  double corrupt = 0.0;
  double duplicate = 0.0;
  double reorder = 0.0;
  double delay_s = 0.0;           ///< every datagram, this much late
  double reorder_delay_s = 0.03;  ///< a reordered one, this much later still
  std::uint64_t seed = 1;
  bool any() const { return loss > 0 || corrupt > 0 || duplicate > 0 || reorder > 0 || delay_s > 0; }
};

/// A robot the emulator plays.
struct EmulatedRobot {
  std::string name;
  geometry::Pose2 start;
};

struct EmulatorConfig {
  std::string host = "127.0.0.1";
  /// The first robot's port, the next ones on port + 1, + 2, ...; 0: any
  /// free one for the first.
  std::uint16_t port = kX80DefaultPort;
  std::shared_ptr<const world::World> world;
  std::vector<EmulatedRobot> robots;
  BoardOptions board;
  FaultOptions faults;
  /// Each robot answers one host: the first to send it a valid frame,
  /// until that host has been silent this long [s]. Datagrams from anyone
  /// else meanwhile are counted and dropped, unanswered.
  double peer_timeout_s = 1.0;
};

/// The emulator: one UDP port and board per robot, all in one world (each
/// robot an obstacle to the others), against the steady clock.
class Emulator {
 public:
  /// Binds every robot's port; throws AddressError.
  explicit Emulator(EmulatorConfig config);
  ~Emulator();

  std::size_t robots() const { return robots_.size(); }
  std::uint16_t port(std::size_t i) const;
  const std::string& name(std::size_t i) const;
  /// Serves until stop is set (looked at every few milliseconds), calling
  /// report every report_every_s when both are given.
  void serve(const std::atomic<bool>& stop, double report_every_s = 0.0, const std::function<void()>& report = {});

  /// What a robot is doing now; safe to call while serve() runs.
  struct Snapshot {
    geometry::Pose2 pose;
    x80::WheelSpeeds wheels;
    BoardStats board;
    x80::StreamDecoder::Stats link;
    std::uint64_t foreign = 0;  ///< datagrams from others than the host it answers, dropped
  };
  Snapshot snapshot(std::size_t i) const;

 private:
  struct Robot;
  double clock() const;
  void poll_once(double now);

  EmulatorConfig config_;
  std::vector<std::unique_ptr<Robot>> robots_;
  mutable std::mutex mutex_;
  double started_ = 0.0;
};

}  // namespace formation::emulator

#pragma once

// Driving an X80 by hand, as the thesis' teleop program did (appendix M):
// a Linux joystick through the kernel's joystick event API
// (/dev/input/js*, 8-byte events: time, value, type, number), the robot
// moving only while the dead-man button is held; or keys in a terminal,
// the robot moving only while keys keep coming. Pure state machines: the
// command line feeds them events and sends what they say.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "formation/robot/kinematics.hpp"

namespace formation::hardware {

/// One event of the Linux joystick API (linux/joystick.h, struct js_event).
struct JoystickEvent {
  static constexpr std::uint8_t kButton = 0x01;
  static constexpr std::uint8_t kAxis = 0x02;
  static constexpr std::uint8_t kInit = 0x80;  ///< or-ed in: the state on opening
  std::uint32_t time_ms = 0;
  std::int16_t value = 0;  ///< axis -32767 .. 32767; button 0 or 1
  std::uint8_t type = 0;
  std::uint8_t number = 0;

  bool button() const { return (type & ~kInit) == kButton; }
  bool axis() const { return (type & ~kInit) == kAxis; }
};
inline constexpr std::size_t kJoystickEventBytes = 8;

/// Reads one event from its 8 bytes (host byte order, little-endian here).
JoystickEvent decode_joystick_event(std::span<const std::uint8_t, kJoystickEventBytes> bytes);
std::array<std::uint8_t, kJoystickEventBytes> encode_joystick_event(const JoystickEvent& e);
/// Whether an event can be one the kernel sends: a button (value 0 or 1)
/// or an axis (number below 64, the kernel's ABS_CNT), with no type bits
/// but those and the init bit.
bool plausible(const JoystickEvent& e);

/// The joystick's bytes cut into events, checked. Bytes that cannot begin
/// an event (a stray byte, a writer out of step) are dropped one at a time
/// until events line up again; the caller learns of it (out_of_step) and
/// stops the robot, so no misread event can drive it.
class JoystickStream {
 public:
  /// Appends bytes as read, in any pieces.
  void push(std::span<const std::uint8_t> bytes);
  /// The next whole, plausible event, if one is there.
  std::optional<JoystickEvent> next();
  /// Whether bytes were dropped since the last call; clears it.
  bool out_of_step();
  std::uint64_t dropped_bytes() const { return dropped_; }

 private:
  std::vector<std::uint8_t> buffer_;
  std::size_t start_ = 0;  // first byte not yet taken
  std::uint64_t dropped_ = 0;
  bool out_of_step_ = false;
};

struct TeleopOptions {
  double max_speed_mps = 0.3;   ///< full stick forward
  double max_turn_radps = 1.0;  ///< full stick sideways
  int speed_axis = 1;           ///< pushed forward reads negative, as the kernel reports it
  int turn_axis = 0;            ///< pushed left reads negative: turns left
  int deadman_button = 0;       ///< the thesis' button 1 (numbered from 0 here)
  double deadzone = 0.1;        ///< of full scale, read as centred
  double key_timeout_s = 0.6;   ///< keyboard: no key this long and the robot stops [s]
};

/// The joystick's state and the command it asks for: zero unless the
/// dead-man button is held.
class JoystickTeleop {
 public:
  explicit JoystickTeleop(const TeleopOptions& options) : options_(options) {}
  void feed(const JoystickEvent& e);
  /// Forgets the state (the dead-man released, the stick centred): after
  /// the input went out of step or silent, only a fresh press moves.
  void release() {
    deadman_ = false;
    speed_ = turn_ = 0.0;
  }
  robot::Twist command() const;
  bool deadman() const { return deadman_; }

 private:
  TeleopOptions options_;
  double speed_ = 0.0;  // -1 .. 1
  double turn_ = 0.0;
  bool deadman_ = false;
};

/// Keys: w / s forward and back, a / d turn left and right, space stops;
/// each key holds for key_timeout_s (a held key repeats).
class KeyboardTeleop {
 public:
  explicit KeyboardTeleop(const TeleopOptions& options) : options_(options) {}
  /// A key at time now [s]; false for a key that means nothing.
  bool key(char c, double now);
  robot::Twist command(double now) const;

 private:
  TeleopOptions options_;
  robot::Twist held_;
  double at_ = -1e9;
};

}  // namespace formation::hardware

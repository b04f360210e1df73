#include "formation/hardware/teleop.hpp"

#include <algorithm>
#include <cmath>

namespace formation::hardware {

namespace {

constexpr double kFullScale = 32767.0;

double scaled(std::int16_t value, double deadzone) {
  const double x = std::clamp(value / kFullScale, -1.0, 1.0);
  if (std::abs(x) <= deadzone) return 0.0;
  // Past the dead zone the command grows from zero, with no jump.
  return std::copysign((std::abs(x) - deadzone) / (1.0 - deadzone), x);
}

}  // namespace

JoystickEvent decode_joystick_event(std::span<const std::uint8_t, kJoystickEventBytes> b) {
  JoystickEvent e;
  e.time_ms = static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
              static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24;
  e.value = static_cast<std::int16_t>(static_cast<std::uint16_t>(b[4] | b[5] << 8));
  e.type = b[6];
  e.number = b[7];
  return e;
}

std::array<std::uint8_t, kJoystickEventBytes> encode_joystick_event(const JoystickEvent& e) {
  const auto v = static_cast<std::uint16_t>(e.value);
  return {static_cast<std::uint8_t>(e.time_ms & 0xff),
          static_cast<std::uint8_t>((e.time_ms >> 8) & 0xff),
          static_cast<std::uint8_t>((e.time_ms >> 16) & 0xff),
          static_cast<std::uint8_t>(e.time_ms >> 24),
          static_cast<std::uint8_t>(v & 0xff),
          static_cast<std::uint8_t>(v >> 8),
          e.type,
          e.number};
}

bool plausible(const JoystickEvent& e) {
  constexpr int kAxes = 64;  // ABS_CNT: the kernel reports no more
  if ((e.type & ~(JoystickEvent::kInit | JoystickEvent::kButton | JoystickEvent::kAxis)) != 0) return false;
  if (e.button()) return e.value == 0 || e.value == 1;
  return e.axis() && e.number < kAxes;
}

void JoystickStream::push(std::span<const std::uint8_t> bytes) {
  // What was taken is let go before more comes: the buffer holds at most
  // one event in part, and what one read brought.
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
  start_ = 0;
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

std::optional<JoystickEvent> JoystickStream::next() {
  while (buffer_.size() - start_ >= kJoystickEventBytes) {
    const JoystickEvent e = decode_joystick_event(
        std::span<const std::uint8_t, kJoystickEventBytes>(buffer_.data() + start_, kJoystickEventBytes));
    if (plausible(e)) {
      start_ += kJoystickEventBytes;
      return e;
    }
    ++start_;
    ++dropped_;
    out_of_step_ = true;
  }
  return std::nullopt;
}

bool JoystickStream::out_of_step() {
  const bool was = out_of_step_;
  out_of_step_ = false;
  return was;
}

void JoystickTeleop::feed(const JoystickEvent& e) {
  if (e.button() && e.number == options_.deadman_button) deadman_ = e.value != 0;
  if (e.axis() && e.number == options_.speed_axis) speed_ = -scaled(e.value, options_.deadzone);
  if (e.axis() && e.number == options_.turn_axis) turn_ = -scaled(e.value, options_.deadzone);
}

robot::Twist JoystickTeleop::command() const {
  if (!deadman_) return {};
  return {speed_ * options_.max_speed_mps, turn_ * options_.max_turn_radps};
}

bool KeyboardTeleop::key(char c, double now) {
  switch (c) {
    case 'w':
      held_ = {options_.max_speed_mps, 0.0};
      break;
    case 's':
      held_ = {-options_.max_speed_mps, 0.0};
      break;
    case 'a':
      held_ = {0.0, options_.max_turn_radps};
      break;
    case 'd':
      held_ = {0.0, -options_.max_turn_radps};
      break;
    case ' ':
      held_ = {};
      break;
    default:
      return false;
  }
  at_ = now;
  return true;
}

robot::Twist KeyboardTeleop::command(double now) const {
  if (now - at_ > options_.key_timeout_s) return {};
  return held_;
}

}  // namespace formation::hardware

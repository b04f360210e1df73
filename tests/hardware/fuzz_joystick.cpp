// libFuzzer target for the joystick's byte stream: any bytes, read in any
// pieces, must never crash the reader, every event it yields must be
// plausible and really in the bytes, and what the teleop then commands
// stays within its limits and is zero unless the dead-man's last plausible
// event in step was a press. Built with clang and run for a bounded time
// by `make test` (tests/CMakeLists.txt).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "formation/hardware/teleop.hpp"

namespace hw = formation::hardware;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // The first byte picks how the rest is cut into reads.
  const std::size_t piece = 1 + data[0] % 32;
  const std::span<const std::uint8_t> stream(data + 1, size - 1);
  hw::TeleopOptions options;
  hw::JoystickStream events;
  hw::JoystickTeleop teleop(options);
  for (std::size_t at = 0; at < stream.size(); at += piece) {
    events.push(stream.subspan(at, std::min(piece, stream.size() - at)));
    while (const auto e = events.next()) {
      if (events.out_of_step()) teleop.release();
      if (!hw::plausible(*e)) __builtin_trap();
      const auto wire = hw::encode_joystick_event(*e);
      if (std::search(stream.begin(), stream.end(), wire.begin(), wire.end()) == stream.end()) __builtin_trap();
      teleop.feed(*e);
    }
    if (events.out_of_step()) teleop.release();
    const formation::robot::Twist c = teleop.command();
    if (!std::isfinite(c.v) || !std::isfinite(c.omega)) __builtin_trap();
    if (std::abs(c.v) > options.max_speed_mps || std::abs(c.omega) > options.max_turn_radps) __builtin_trap();
    if (!teleop.deadman() && (c.v != 0.0 || c.omega != 0.0)) __builtin_trap();
  }
  return 0;
}

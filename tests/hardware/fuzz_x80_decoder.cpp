// libFuzzer target for the X80 stream decoder: any bytes, pushed in any
// pieces, must never crash it, and every frame it yields must be one that
// is really in the bytes, its CRC good. Built with clang
// (-fsanitize=fuzzer,address,undefined) and run for a bounded time by
// `make test` (tests/CMakeLists.txt).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "formation/hardware/x80_protocol.hpp"

namespace x80 = formation::hardware::x80;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // The first byte picks how the rest is cut into pushes, and whether
  // each push ends a datagram.
  const std::size_t piece = 1 + data[0] % 64;
  const bool datagrams = (data[0] & 0x80) != 0;
  const std::span<const std::uint8_t> stream(data + 1, size - 1);
  x80::StreamDecoder decoder;
  for (std::size_t at = 0; at < stream.size(); at += piece) {
    decoder.push(stream.subspan(at, std::min(piece, stream.size() - at)), datagrams);
    while (auto frame = decoder.next()) {
      const std::vector<std::uint8_t> wire = x80::encode_frame(*frame);
      if (std::search(stream.begin(), stream.end(), wire.begin(), wire.end()) == stream.end()) __builtin_trap();
      if (x80::decode_frame(wire) != frame) __builtin_trap();
      // The decoders of what a frame carries take any payload.
      (void)x80::decode_command(*frame);
      (void)x80::decode_motor_feedback(frame->payload);
      (void)x80::decode_custom_feedback(frame->payload);
      (void)x80::decode_sensor_feedback(frame->payload);
    }
    if (decoder.buffered() > x80::kMaxFrame + piece) __builtin_trap();
  }
  return 0;
}

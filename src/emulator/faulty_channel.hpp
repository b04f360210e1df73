#pragma once

// One direction of an emulated link, with the faults of FaultOptions.

#include <cstdint>
#include <optional>
#include <vector>

#include "formation/emulator/x80_emulator.hpp"
#include "random/stream.hpp"

namespace formation::emulator {

/// One direction of a link with faults on it.
class FaultyChannel {
 public:
  FaultyChannel(const FaultOptions& options, std::uint64_t stream);
  /// A datagram sent at now.
  void offer(std::vector<std::uint8_t> datagram, double now);
  /// The next datagram due by now, if any.
  std::optional<std::vector<std::uint8_t>> due(double now);

 private:
  struct Pending {
    double at;
    std::uint64_t order;
    std::vector<std::uint8_t> bytes;
  };
  FaultOptions options_;
  random::Stream rng_;
  std::vector<Pending> pending_;
  std::uint64_t sent_ = 0;
};

}  // namespace formation::emulator

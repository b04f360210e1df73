#pragma once

#include <cmath>
#include <cstdint>

namespace formation::sensing {

/// A small deterministic random stream (SplitMix64) with its own Gaussian,
/// so noise is the same on every standard library (std::normal_distribution
/// is not). One stream per robot and purpose, seeded from
/// (scenario seed, robot id, purpose), never from the clock.
class NoiseStream {
 public:
  NoiseStream() = default;
  NoiseStream(std::uint64_t seed, std::uint64_t robot_id, std::uint64_t purpose)
      : state_(mix(mix(mix(seed) ^ robot_id) ^ purpose)) {}

  /// Next 64 random bits.
  std::uint64_t next_u64() {
    state_ += 0x9e3779b97f4a7c15ULL;
    return mix(state_);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  /// Standard normal by Box-Muller (one value per call; the second is dropped
  /// so the stream position depends only on the number of calls).
  double gaussian() {
    const double u1 = 1.0 - uniform();  // (0, 1], so log is finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  static std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t state_ = 0;
};

/// Purposes of random streams, so two uses never share one.
enum class StreamPurpose : std::uint64_t { range_noise = 1, placement = 2 };

}  // namespace formation::sensing

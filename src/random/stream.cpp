#include "random/stream.hpp"

namespace formation::random {

// Out of line: made once per robot and purpose, so nothing is lost, and
// the layer has a library of its own like every other.
Stream::Stream(std::uint64_t seed, std::uint64_t robot_id, std::uint64_t purpose)
    : state_(mix(mix(mix(seed) ^ robot_id) ^ purpose)) {}

}  // namespace formation::random

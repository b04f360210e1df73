#include "emulator/faulty_channel.hpp"

#include <algorithm>

namespace formation::emulator {

FaultyChannel::FaultyChannel(const FaultOptions& options, std::uint64_t stream)
    : options_(options), rng_(options.seed, stream, 3) {}

void FaultyChannel::offer(std::vector<std::uint8_t> datagram, double now) {
  if (rng_.uniform() < options_.loss) return;
  if (!datagram.empty() && rng_.uniform() < options_.corrupt) {
    const std::uint64_t bit = rng_.next_u64() % (datagram.size() * 8);
    datagram[bit / 8] = static_cast<std::uint8_t>(datagram[bit / 8] ^ (1u << (bit % 8)));
  }
  double at = now + options_.delay_s;
  if (rng_.uniform() < options_.reorder) at += options_.reorder_delay_s;
  if (rng_.uniform() < options_.duplicate) pending_.push_back({at, sent_++, datagram});
  pending_.push_back({at, sent_++, std::move(datagram)});
}

std::optional<std::vector<std::uint8_t>> FaultyChannel::due(double now) {
  auto first = std::min_element(pending_.begin(), pending_.end(), [](const Pending& a, const Pending& b) {
    return a.at != b.at ? a.at < b.at : a.order < b.order;
  });
  if (first == pending_.end() || first->at > now) return std::nullopt;
  std::vector<std::uint8_t> bytes = std::move(first->bytes);
  pending_.erase(first);
  return bytes;
}

}  // namespace formation::emulator

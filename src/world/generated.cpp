#include "world/generated.hpp"

#include <cstddef>

namespace formation::world::detail {

namespace {
constexpr int kRounds = 4;    // smoothing rounds
constexpr int kRockFrom = 5;  // a cell becomes rock with this many rock cells in its 3 x 3
}  // namespace

std::vector<std::uint8_t> cave_automaton(int m, double rock_fill, random::Stream& rng) {
  auto at = [m](int x, int y) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(m) + x; };
  std::vector<std::uint8_t> g(static_cast<std::size_t>(m) * m);
  for (auto& c : g) c = rng.uniform() < rock_fill ? 1 : 0;
  std::vector<std::uint8_t> next(g.size());
  for (int round = 0; round < kRounds; ++round) {
    for (int y = 0; y < m; ++y) {
      for (int x = 0; x < m; ++x) {
        int rock = 0;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = x + dx, yy = y + dy;
            rock += (xx < 0 || yy < 0 || xx >= m || yy >= m) ? 1 : g[at(xx, yy)];
          }
        }
        next[at(x, y)] = rock >= kRockFrom ? 1 : 0;
      }
    }
    g.swap(next);
  }
  return g;
}

}  // namespace formation::world::detail

#include "world/cave.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "world/generated.hpp"

namespace formation::world {

namespace {

constexpr int kCoarse = 6;               // bitmap cells per automaton cell: 1.2 m at 0.2 m cells
constexpr double kRockFill = 0.45;       // chance an automaton cell starts as rock
constexpr int kBlurRadius = 2;           // of the box blur that rounds the walls [cells]
constexpr int kNoiseCells = 4;           // bitmap cells per cell of the walls' value noise: 0.8 m
constexpr double kWallNoise = 0.45;      // its amplitude, against the automaton's 0 (free) to 1 (rock)
constexpr double kCaveHeadroom = 1.005;  // the threshold aims this much over the area asked; the rest is trimmed
constexpr int kCaveThresholdRounds = 4;

std::size_t idx(int n, int col, int row) { return cave_cell(n, col, row); }

// Cells whose 3 x 3 block is free. A point in such a cell is at least one
// cell (0.2 m) from any occupied cell, more than a footprint's 0.19 m, and
// two such cells that touch (even at a corner) are joined by a path along
// which the footprint stays clear (the nearest occupied cell is 1.41 cells
// from the diagonal's midpoint): their connected regions are what robots
// can reach.
std::vector<std::uint8_t> centre_cells(int n, const std::vector<std::uint8_t>& rock) {
  std::vector<std::uint8_t> out(rock.size(), 0);
  for (int row = 1; row + 1 < n; ++row) {
    for (int col = 1; col + 1 < n; ++col) {
      bool clear = true;
      for (int dr = -1; dr <= 1 && clear; ++dr) {
        for (int dc = -1; dc <= 1 && clear; ++dc) clear = rock[idx(n, col + dc, row + dr)] == 0;
      }
      out[idx(n, col, row)] = clear ? 1 : 0;
    }
  }
  return out;
}

// Two passes of a box blur of kBlurRadius cells, across then along (about
// a Gaussian of 0.4 m), outside counting as rock. Running sums: O(cells).
void blur(std::vector<float>& field, int n) {
  std::vector<float> line(static_cast<std::size_t>(n));
  const int r = kBlurRadius;
  const float scale = 1.0f / static_cast<float>(2 * r + 1);
  auto pass = [&](auto&& at) {  // at(i, k): the k-th value of line i
    for (int i = 0; i < n; ++i) {
      auto value = [&](int k) { return k < 0 || k >= n ? 1.0f : at(i, k); };
      float sum = 0.0f;
      for (int k = -r; k <= r; ++k) sum += value(k);
      for (int k = 0; k < n; ++k) {
        line[static_cast<std::size_t>(k)] = sum * scale;
        sum += value(k + r + 1) - value(k - r);
      }
      for (int k = 0; k < n; ++k) at(i, k) = line[static_cast<std::size_t>(k)];
    }
  };
  for (int round = 0; round < 2; ++round) {
    pass([&](int row, int col) -> float& { return field[idx(n, col, row)]; });
    pass([&](int col, int row) -> float& { return field[idx(n, col, row)]; });
  }
}

// The cave's field on an n x n bitmap: the automaton (0 free, 1 rock)
// upsampled bilinearly between its cells' centres, value noise on a finer
// grid (kNoiseCells) added so walls wander instead of running along rows of
// automaton cells, then blurred: thresholded, it gives smooth walls instead
// of 1.2 m steps or bilinear's octagons.
std::vector<float> cave_field(int n, random::Stream& rng) {
  const int m = (n + kCoarse - 1) / kCoarse;
  const std::vector<std::uint8_t> g = detail::cave_automaton(m, kRockFill, rng);
  auto coarse = [&](int x, int y) -> double {
    return (x < 0 || y < 0 || x >= m || y >= m) ? 1.0 : static_cast<double>(g[idx(m, x, y)]);
  };
  const int nm = n / kNoiseCells + 2;
  std::vector<float> noise(static_cast<std::size_t>(nm) * nm);
  for (auto& v : noise) v = static_cast<float>(kWallNoise * (2.0 * rng.uniform() - 1.0));
  std::vector<float> field(static_cast<std::size_t>(n) * n);
  for (int row = 0; row < n; ++row) {
    const double v = (row + 0.5) / kCoarse - 0.5;
    const int y0 = static_cast<int>(std::floor(v));
    const double ty = v - y0;
    const double b = static_cast<double>(row) / kNoiseCells;
    const int j0 = static_cast<int>(b);
    const double fb = b - j0;
    for (int col = 0; col < n; ++col) {
      const double u = (col + 0.5) / kCoarse - 0.5;
      const int x0 = static_cast<int>(std::floor(u));
      const double tx = u - x0;
      const double a = static_cast<double>(col) / kNoiseCells;
      const int i0 = static_cast<int>(a);
      const double fa = a - i0;
      const double wobble = (1 - fb) * ((1 - fa) * noise[idx(nm, i0, j0)] + fa * noise[idx(nm, i0 + 1, j0)]) +
                            fb * ((1 - fa) * noise[idx(nm, i0, j0 + 1)] + fa * noise[idx(nm, i0 + 1, j0 + 1)]);
      field[idx(n, col, row)] =
          static_cast<float>((1 - ty) * ((1 - tx) * coarse(x0, y0) + tx * coarse(x0 + 1, y0)) +
                             ty * ((1 - tx) * coarse(x0, y0 + 1) + tx * coarse(x0 + 1, y0 + 1)) + wobble);
    }
  }
  blur(field, n);
  return field;
}

// The field's values in kBins bins over their range, for thresholds by count.
struct FieldHistogram {
  static constexpr int kBins = 1 << 16;
  float lo = 0.0f;
  float width = 1.0f;
  std::vector<std::size_t> below;  // below[i]: cells under bin i's upper edge

  explicit FieldHistogram(const std::vector<float>& field) {
    const auto [mn, mx] = std::minmax_element(field.begin(), field.end());
    lo = *mn;
    width = std::max((*mx - *mn) / static_cast<float>(kBins), 1e-9f);
    below.assign(kBins, 0);
    for (const float v : field) ++below[static_cast<std::size_t>(bin(v))];
    for (int i = 1; i < kBins; ++i) below[i] += below[i - 1];
  }
  int bin(float v) const { return std::clamp(static_cast<int>((v - lo) / width), 0, kBins - 1); }
  // The lowest bin edge with at least `cells` values under it.
  float threshold_for(std::size_t cells) const {
    const auto it = std::lower_bound(below.begin(), below.end(), cells);
    return lo + width * static_cast<float>(std::min<std::ptrdiff_t>(it - below.begin() + 1, kBins));
  }
  std::size_t cells_under(float theta) const {
    const int i = static_cast<int>((theta - lo) / width) - 1;
    return i < 0 ? 0 : below[static_cast<std::size_t>(std::min(i, kBins - 1))];
  }
};

// The cave at one threshold: rock where the field is at least theta (and
// the outermost ring, the cave's own wall), the largest region of centre
// cells (8-connected) in breadth-first order from its cell nearest the
// middle, and the free cells it covers: its 3 x 3 dilation, the footprints
// centred in it. Everything else is to be filled, pockets and slivers alike.
struct CaveRegion {
  std::vector<std::uint8_t> rock;
  std::vector<std::int32_t> order;
  std::size_t free_cells = 0;
};

CaveRegion largest_region(const std::vector<float>& field, int n, float theta) {
  CaveRegion out;
  // One majority round (rock with 5 of its 3 x 3 rock): the noise leaves
  // specks of rock a cell or two wide where the field is near the threshold.
  out.rock.assign(field.size(), 1);
  {
    std::vector<std::uint8_t> raw(field.size());
    for (std::size_t k = 0; k < field.size(); ++k) raw[k] = field[k] >= theta ? 1 : 0;
    for (int row = 1; row + 1 < n; ++row) {
      for (int col = 1; col + 1 < n; ++col) {
        int rock = 0;
        for (int dr = -1; dr <= 1; ++dr) {
          for (int dc = -1; dc <= 1; ++dc) rock += raw[idx(n, col + dc, row + dr)];
        }
        out.rock[idx(n, col, row)] = rock >= 5 ? 1 : 0;
      }
    }
  }
  const std::vector<std::uint8_t> centre = centre_cells(n, out.rock);
  // Which flood last reached each cell: a byte a cell, not a label, so a
  // cave of 100,000 robots' floor costs a few bytes a cell at its peak.
  constexpr std::uint8_t kUnseen = 0, kFound = 1, kBest = 2, kOrdered = 3;
  std::vector<std::uint8_t> seen(field.size(), kUnseen);
  std::vector<std::int32_t>& queue = out.order;
  queue.reserve(field.size() / 2);
  auto flood = [&](std::size_t seed_cell, std::uint8_t mark) {
    // Breadth first, so `queue` ends up in order of steps from the seed.
    queue.clear();
    queue.push_back(static_cast<std::int32_t>(seed_cell));
    seen[seed_cell] = mark;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const int col = queue[head] % n, row = queue[head] / n;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const std::size_t k = idx(n, col + dc, row + dr);  // centre cells are never on the edge
          if (centre[k] && seen[k] != mark) {
            seen[k] = mark;
            queue.push_back(static_cast<std::int32_t>(k));
          }
        }
      }
    }
  };
  std::size_t best_seed = field.size();
  std::size_t best_size = 0;
  for (std::size_t k = 0; k < field.size(); ++k) {
    if (!centre[k] || seen[k] != kUnseen) continue;
    flood(k, kFound);
    if (queue.size() > best_size) {
      best_size = queue.size();
      best_seed = k;
    }
  }
  queue.clear();
  if (best_seed == field.size()) return out;
  // The region's cell nearest the middle (the lowest index among equals).
  flood(best_seed, kBest);
  std::size_t root = 0;
  double root_d = std::numeric_limits<double>::infinity();
  for (const std::int32_t cell : queue) {
    const auto k = static_cast<std::size_t>(cell);
    const double dc = static_cast<double>(k % n) - 0.5 * n, dr = static_cast<double>(k / n) - 0.5 * n;
    const double d = dc * dc + dr * dr;
    if (d < root_d || (d == root_d && k < root)) {
      root_d = d;
      root = k;
    }
  }
  flood(root, kOrdered);  // the same region, now in breadth-first order from the root
  std::vector<std::uint8_t> covered(field.size(), 0);
  for (const std::int32_t k : queue) {
    const int col = k % n, row = k / n;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        std::uint8_t& c = covered[idx(n, col + dc, row + dr)];
        out.free_cells += c ? 0 : 1;
        c = 1;
      }
    }
  }
  return out;
}

}  // namespace

std::size_t make_cave(int n, std::size_t target_cells, random::Stream& rng, CaveBitmap& out) {
  const std::vector<float> field = cave_field(n, rng);
  const FieldHistogram hist(field);
  const auto aim = [&](double cells) {
    return hist.threshold_for(static_cast<std::size_t>(std::min(cells, static_cast<double>(field.size()))));
  };
  float theta = aim(static_cast<double>(target_cells) * kCaveHeadroom);
  CaveRegion region;
  for (int round = 0; round < kCaveThresholdRounds; ++round) {
    region = CaveRegion{};  // freed before the next is built: one region at a time
    region = largest_region(field, n, theta);
    if (region.free_cells >= target_cells || region.free_cells == 0) break;
    // Ask the threshold for as much more as was lost to pockets and slivers.
    const double kept = static_cast<double>(region.free_cells) / static_cast<double>(hist.cells_under(theta));
    theta = aim(static_cast<double>(target_cells) * kCaveHeadroom / kept);
  }
  if (region.free_cells < target_cells) return region.free_cells;
  std::vector<std::uint8_t> covered(field.size(), 0);
  std::size_t free_cells = 0;
  for (const std::int32_t k : region.order) {
    if (free_cells >= target_cells) break;
    const int col = k % n, row = k / n;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        std::uint8_t& c = covered[idx(n, col + dc, row + dr)];
        free_cells += c ? 0 : 1;
        c = 1;
      }
    }
  }
  for (std::size_t k = 0; k < field.size(); ++k) region.rock[k] = covered[k] ? 0 : 1;
  out.n = n;
  out.centre = centre_cells(n, region.rock);
  out.rock = std::move(region.rock);
  out.free_cells = free_cells;
  return free_cells;
}

}  // namespace formation::world

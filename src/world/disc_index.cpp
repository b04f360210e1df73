#include "world/disc_index.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace formation::world {

using geometry::Vec2;

int DiscIndex::clamp_cell(double v, int n) {
  // Clamped in double first: a far point must not overflow the int cast.
  return static_cast<int>(std::clamp(std::floor(v), 0.0, static_cast<double>(n - 1)));
}

void DiscIndex::rebuild(std::span<const Vec2> centers, double cell_size) {
  assert(cell_size > 0.0);
  entries_.resize(centers.size());
  cell_of_.resize(centers.size());
  if (centers.empty()) return;
  Vec2 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Vec2 hi{-lo.x, -lo.y};
  for (const Vec2& c : centers) {
    lo = {std::min(lo.x, c.x), std::min(lo.y, c.y)};
    hi = {std::max(hi.x, c.x), std::max(hi.y, c.y)};
  }
  // At most about four cells per point (and never fewer than 64 allowed):
  // points spread over a huge area get larger cells rather than a grid
  // that is mostly empty memory.
  const double w = hi.x - lo.x;
  const double h = hi.y - lo.y;
  const double max_cells = std::max(64.0, 4.0 * static_cast<double>(centers.size()));
  cell_ = std::max({cell_size, std::sqrt(w * h / max_cells), w / max_cells, h / max_cells});
  inv_cell_ = 1.0 / cell_;
  origin_ = lo;
  cols_ = static_cast<int>(std::floor(w * inv_cell_)) + 1;
  rows_ = static_cast<int>(std::floor(h * inv_cell_)) + 1;
  const std::size_t n_cells = static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_);
  start_.assign(n_cells + 1, 0);
  // Counting sort: count per cell, prefix sums, then place in id order, so
  // the order within a cell (and so every query's order) is by id.
  for (std::size_t i = 0; i < centers.size(); ++i) {
    const auto cell = static_cast<std::uint32_t>(static_cast<std::size_t>(row(centers[i].y)) * cols_ +
                                                 static_cast<std::size_t>(col(centers[i].x)));
    cell_of_[i] = cell;
    ++start_[cell + 1];
  }
  for (std::size_t c = 1; c <= n_cells; ++c) start_[c] += start_[c - 1];
  for (std::size_t i = 0; i < centers.size(); ++i) {
    // start_[cell] is used as the fill cursor, then restored below.
    entries_[start_[cell_of_[i]]++] = {centers[i], static_cast<std::uint32_t>(i)};
  }
  for (std::size_t c = n_cells; c > 0; --c) start_[c] = start_[c - 1];
  start_[0] = 0;
}

}  // namespace formation::world

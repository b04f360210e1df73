#include "world/separation.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace formation::world {

double LeastSeparation::operator()(std::span<const geometry::Vec2> centers, std::span<const double> radii) {
  assert(centers.size() == radii.size());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double x_lo = kInf, x_hi = -kInf, y_lo = kInf, y_hi = -kInf;
  for (std::size_t i = 0; i < centers.size(); ++i) {
    const geometry::Vec2 c = centers[i];
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(radii[i])) continue;
    x_lo = std::min(x_lo, c.x);
    x_hi = std::max(x_hi, c.x);
    y_lo = std::min(y_lo, c.y);
    y_hi = std::max(y_hi, c.y);
  }
  // Along the axis the discs spread most, so a column prunes like a row.
  const bool along_y = y_hi - y_lo > x_hi - x_lo;
  discs_.clear();
  for (std::size_t i = 0; i < centers.size(); ++i) {
    const geometry::Vec2 c = centers[i];
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(radii[i])) continue;
    const double along = along_y ? c.y : c.x;
    discs_.push_back({along - radii[i], along + radii[i], i});
  }
  std::sort(discs_.begin(), discs_.end(), [](const Disc& a, const Disc& b) { return a.low < b.low; });
  double best = kInf;
  for (std::size_t a = 0; a < discs_.size(); ++a) {
    for (std::size_t b = a + 1; b < discs_.size(); ++b) {
      if (discs_[b].low - discs_[a].high >= best) break;
      // In id order, so the sum rounds as the pair's own arithmetic does.
      const std::size_t i = std::min(discs_[a].id, discs_[b].id), j = std::max(discs_[a].id, discs_[b].id);
      best = std::min(best, distance(centers[i], centers[j]) - radii[i] - radii[j]);
    }
  }
  return best;
}

}  // namespace formation::world

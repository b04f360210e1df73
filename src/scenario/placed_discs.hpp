#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "formation/geometry/vec2.hpp"

namespace formation::scenario::detail {

// Discs placed so far, hashed by cell so a new one is checked against its
// neighbours only: placing N robots costs O(N), not O(N^2).
class PlacedDiscs {
 public:
  // cell [m]: about the diameter of the discs, so a query looks at 3 x 3 cells.
  explicit PlacedDiscs(double cell) : cell_(cell) {}

  void add(geometry::Vec2 c, double radius, std::size_t id) {
    cells_[key(cell_of(c.x), cell_of(c.y))].push_back({c, radius, id});
    max_radius_ = std::max(max_radius_, radius);
  }

  // Calls visit(center, radius, id) for every placed disc that could come
  // within `reach` of c (a superset: the caller measures).
  template <class Visit>
  void for_each_near(geometry::Vec2 c, double reach, Visit&& visit) const {
    const auto cells = static_cast<std::int64_t>(std::ceil((reach + max_radius_) / cell_));
    const std::int64_t cx = cell_of(c.x), cy = cell_of(c.y);
    for (std::int64_t y = cy - cells; y <= cy + cells; ++y) {
      for (std::int64_t x = cx - cells; x <= cx + cells; ++x) {
        const auto it = cells_.find(key(x, y));
        if (it == cells_.end()) continue;
        for (const Entry& e : it->second) visit(e.center, e.radius, e.id);
      }
    }
  }

  // The id of a placed disc the disc (c, radius) would overlap, if any.
  std::optional<std::size_t> overlapping(geometry::Vec2 c, double radius) const {
    std::optional<std::size_t> hit;
    for_each_near(c, radius, [&](geometry::Vec2 center, double r, std::size_t id) {
      if (!hit && distance(center, c) < r + radius) hit = id;
    });
    return hit;
  }

 private:
  struct Entry {
    geometry::Vec2 center;
    double radius;
    std::size_t id;
  };
  // Coordinates are within +-1e6 m (the loader's limit), so cells fit
  // easily in 32 bits.
  std::int64_t cell_of(double v) const { return static_cast<std::int64_t>(std::floor(v / cell_)); }
  static std::int64_t key(std::int64_t x, std::int64_t y) { return (x << 32) ^ (y & 0xffffffff); }

  double cell_;
  double max_radius_ = 0.0;
  std::unordered_map<std::int64_t, std::vector<Entry>> cells_;
};

}  // namespace formation::scenario::detail

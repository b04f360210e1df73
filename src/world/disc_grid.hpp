#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "formation/geometry/shapes.hpp"
#include "formation/geometry/vec2.hpp"

namespace formation::world {

// Discs added one at a time, over a box that should hold them (random
// placement: each new robot or obstacle is checked against those placed
// before it), private to the library; DiscIndex is for a set rebuilt at
// once. A flat grid of cells, each the head of a list threaded through the
// discs, so placing N robots costs O(N). A disc centred outside the box is filed in the nearest
// edge cell, so queries stay correct (only slower).
class DiscGrid {
 public:
  static constexpr double kMaxCells = 1.6e7;

  // cell [m]: about the largest disc's diameter, so a query looks at 3 x 3
  // cells; made larger when the box would need more than max_cells (a few
  // robots far apart need no vast grid).
  DiscGrid(const geometry::Rect& box, double cell, double max_cells = kMaxCells) : origin_(box.min) {
    const double w = box.max.x - box.min.x, h = box.max.y - box.min.y;
    cell_ = std::max({cell, std::sqrt(w * h / std::min(max_cells, kMaxCells)), 1e-9});
    cols_ = std::max(1, static_cast<int>(std::ceil(w / cell_)));
    rows_ = std::max(1, static_cast<int>(std::ceil(h / cell_)));
    head_.assign(static_cast<std::size_t>(cols_) * rows_, -1);
  }

  // Adds a disc; its id is the number added before it.
  void add(geometry::Vec2 c, double radius) {
    const std::size_t k = index(col_of(c.x), row_of(c.y));
    next_.push_back(head_[k]);
    head_[k] = static_cast<std::int32_t>(centres_.size());
    centres_.push_back(c);
    radii_.push_back(radius);
    max_radius_ = std::max(max_radius_, radius);
  }

  std::size_t size() const { return centres_.size(); }

  // Calls visit(center, radius, id) for every disc that could come within
  // `reach` of c (a superset: the caller measures).
  template <class Visit>
  void for_each_near(geometry::Vec2 c, double reach, Visit&& visit) const {
    const double r = reach + max_radius_;
    const int c0 = col_of(c.x - r), c1 = col_of(c.x + r);
    const int r0 = row_of(c.y - r), r1 = row_of(c.y + r);
    for (int row = r0; row <= r1; ++row) {
      for (int col = c0; col <= c1; ++col) {
        for (std::int32_t i = head_[index(col, row)]; i >= 0; i = next_[static_cast<std::size_t>(i)]) {
          const auto id = static_cast<std::size_t>(i);
          visit(centres_[id], radii_[id], id);
        }
      }
    }
  }

  // The first placed (lowest id) of the discs the disc (c, radius) would
  // overlap, if any: nearer than the sum of the radii (touching is not
  // overlapping).
  std::optional<std::size_t> overlapping(geometry::Vec2 c, double radius) const {
    std::optional<std::size_t> first;
    for_each_near(c, radius, [&](geometry::Vec2 center, double r, std::size_t id) {
      if ((!first || id < *first) && distance(center, c) < r + radius) first = id;
    });
    return first;
  }

  bool any_overlapping(geometry::Vec2 c, double radius) const { return overlapping(c, radius).has_value(); }

 private:
  int col_of(double x) const {
    return static_cast<int>(std::clamp(std::floor((x - origin_.x) / cell_), 0.0, cols_ - 1.0));
  }
  int row_of(double y) const {
    return static_cast<int>(std::clamp(std::floor((y - origin_.y) / cell_), 0.0, rows_ - 1.0));
  }
  std::size_t index(int col, int row) const { return static_cast<std::size_t>(row) * cols_ + col; }

  geometry::Vec2 origin_;
  double cell_ = 1.0;
  int cols_ = 1;
  int rows_ = 1;
  double max_radius_ = 0.0;
  std::vector<std::int32_t> head_;
  std::vector<std::int32_t> next_;
  std::vector<geometry::Vec2> centres_;
  std::vector<double> radii_;
};

}  // namespace formation::world

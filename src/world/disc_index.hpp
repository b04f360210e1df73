#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "formation/geometry/vec2.hpp"

namespace formation::world {

/// A uniform grid over a set of points (the centres of moving discs: the
/// robots), rebuilt from scratch in O(N) by a counting sort into cells, so
/// "who is near p" touches only the cells around p. The points are stored
/// sorted by cell, next to their ids, so a query walks contiguous memory.
/// Not thread-safe to rebuild; queries on a built index are read-only.
class DiscIndex {
 public:
  /// One indexed point.
  struct Entry {
    geometry::Vec2 center;
    std::uint32_t id = 0;
  };

  /// Indexes centers[i] under id i, in cells of about cell_size [m] (> 0);
  /// when the points are spread so far apart that this many cells would be
  /// more than a few per point, the cells grow.
  void rebuild(std::span<const geometry::Vec2> centers, double cell_size);

  /// Calls visit(entry) for every point in the cells that overlap the square
  /// [p - reach, p + reach]: every point within `reach` of p, and some more.
  template <class Visit>
  void visit_near(geometry::Vec2 p, double reach, Visit&& visit) const {
    if (entries_.empty()) return;
    const int c0 = col(p.x - reach), c1 = col(p.x + reach);
    const int r0 = row(p.y - reach), r1 = row(p.y + reach);
    for (int r = r0; r <= r1; ++r) {
      const std::size_t base = static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_);
      const std::uint32_t first = start_[base + static_cast<std::size_t>(c0)];
      const std::uint32_t last = start_[base + static_cast<std::size_t>(c1) + 1];
      // The cells of one row are adjacent in entries_: one run per row.
      for (std::uint32_t k = first; k < last; ++k) visit(entries_[k]);
    }
  }

  std::size_t size() const { return entries_.size(); }
  /// Every point, sorted by cell (row-major) and by id within a cell:
  /// going through them in this order visits neighbours one after another.
  std::span<const Entry> entries() const { return entries_; }
  double cell_size() const { return cell_; }

 private:
  int col(double x) const { return clamp_cell((x - origin_.x) * inv_cell_, cols_); }
  int row(double y) const { return clamp_cell((y - origin_.y) * inv_cell_, rows_); }
  static int clamp_cell(double v, int n);

  geometry::Vec2 origin_;
  double cell_ = 1.0;
  double inv_cell_ = 1.0;
  int cols_ = 0;
  int rows_ = 0;
  std::vector<std::uint32_t> start_;  // cols*rows + 1 offsets into entries_, row-major
  std::vector<std::uint32_t> cell_of_;
  std::vector<Entry> entries_;
};

}  // namespace formation::world

#pragma once

// Cell-by-cell traversal of a ray through a uniform grid (Amanatides & Woo)
// and the chessboard distance field, shared by the obstacle index and the
// occupancy bitmap.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "formation/geometry/ray.hpp"

namespace formation::world::detail {

/// Clips the ray's [0, max_range] to box; false when it misses the box.
inline bool clip_to_box(const geometry::Ray& ray, const geometry::Rect& box, double& t0, double& t1) {
  t0 = 0.0;
  t1 = ray.max_range;
  const double o[2] = {ray.origin.x, ray.origin.y};
  const double d[2] = {ray.direction.x, ray.direction.y};
  const double lo[2] = {box.min.x, box.min.y};
  const double hi[2] = {box.max.x, box.max.y};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (o[k] < lo[k] || o[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - o[k]) / d[k];
    double tb = (hi[k] - o[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

/// Walks the cells of a cols x rows grid of cell_w x cell_h cells whose
/// lower-left corner is at origin, in the order the ray enters them.
/// visit(col, row, t_enter, t_exit) returns false to stop.
template <class Visit>
void walk_grid(const geometry::Ray& ray, geometry::Vec2 origin, double cell_w, double cell_h, int cols, int rows,
               Visit&& visit) {
  const geometry::Rect box{origin, {origin.x + cell_w * cols, origin.y + cell_h * rows}};
  double t0 = 0.0;
  double t1 = 0.0;
  if (cols <= 0 || rows <= 0 || !clip_to_box(ray, box, t0, t1)) return;
  const geometry::Vec2 p = ray.at(t0);
  // Clamped in double before the int cast (the entry point is on the box,
  // but rounding may put it a hair outside).
  int cx = static_cast<int>(std::clamp(std::floor((p.x - origin.x) / cell_w), 0.0, static_cast<double>(cols - 1)));
  int cy = static_cast<int>(std::clamp(std::floor((p.y - origin.y) / cell_h), 0.0, static_cast<double>(rows - 1)));
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int step_x = ray.direction.x > 0.0 ? 1 : -1;
  const int step_y = ray.direction.y > 0.0 ? 1 : -1;
  double t_max_x = kInf;
  double t_max_y = kInf;
  double t_delta_x = kInf;
  double t_delta_y = kInf;
  if (ray.direction.x != 0.0) {
    const double edge = origin.x + (cx + (step_x > 0 ? 1 : 0)) * cell_w;
    t_max_x = (edge - ray.origin.x) / ray.direction.x;
    t_delta_x = cell_w / std::abs(ray.direction.x);
  }
  if (ray.direction.y != 0.0) {
    const double edge = origin.y + (cy + (step_y > 0 ? 1 : 0)) * cell_h;
    t_max_y = (edge - ray.origin.y) / ray.direction.y;
    t_delta_y = cell_h / std::abs(ray.direction.y);
  }
  double t_enter = t0;
  while (true) {
    const double t_exit = std::min({t_max_x, t_max_y, t1});
    if (!visit(cx, cy, t_enter, t_exit)) return;
    // A cell entered exactly at max_range is still visited: hits at
    // max_range count (geometry::cast_ray is inclusive there).
    if (std::min(t_max_x, t_max_y) > t1) return;
    if (t_max_x < t_max_y) {
      cx += step_x;
      t_enter = t_max_x;
      t_max_x += t_delta_x;
    } else {
      cy += step_y;
      t_enter = t_max_y;
      t_max_y += t_delta_y;
    }
    if (cx < 0 || cy < 0 || cx >= cols || cy >= rows) return;
  }
}

/// Turns a grid of 0 (a filled cell) and 255 (empty) in place into each
/// cell's chessboard distance to the nearest filled cell, saturating at
/// 255: two raster passes (Rosenfeld and Pfaltz), exact for the
/// 8-neighbourhood. field is row-major, cols x rows.
inline void chessboard_distance(std::vector<std::uint8_t>& field, int cols, int rows) {
  const auto w = static_cast<std::size_t>(cols);
  auto relax = [&](std::size_t i, int c, int r, int dc, int dr) {
    const int nc = c + dc;
    const int nr = r + dr;
    if (nc < 0 || nr < 0 || nc >= cols || nr >= rows) return;
    const int via = field[static_cast<std::size_t>(nr) * w + static_cast<std::size_t>(nc)] + 1;
    if (via < field[i]) field[i] = static_cast<std::uint8_t>(via);
  };
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * w + static_cast<std::size_t>(c);
      relax(i, c, r, -1, 0);
      relax(i, c, r, -1, -1);
      relax(i, c, r, 0, -1);
      relax(i, c, r, 1, -1);
    }
  }
  for (int r = rows - 1; r >= 0; --r) {
    for (int c = cols - 1; c >= 0; --c) {
      const std::size_t i = static_cast<std::size_t>(r) * w + static_cast<std::size_t>(c);
      relax(i, c, r, 1, 0);
      relax(i, c, r, 1, 1);
      relax(i, c, r, 0, 1);
      relax(i, c, r, -1, 1);
    }
  }
}

/// Distance from p to an axis-aligned box, 0 inside.
inline double distance_to_box(const geometry::Rect& r, geometry::Vec2 p) {
  const double dx = std::max({r.min.x - p.x, 0.0, p.x - r.max.x});
  const double dy = std::max({r.min.y - p.y, 0.0, p.y - r.max.y});
  return std::hypot(dx, dy);
}

}  // namespace formation::world::detail

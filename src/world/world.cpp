#include "formation/world/world.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "world/grid_walk.hpp"

namespace formation::world {

using geometry::Circle;
using geometry::Polygon;
using geometry::Ray;
using geometry::Rect;
using geometry::Segment;
using geometry::Vec2;

World::World(std::vector<Polygon> polygons, std::vector<Circle> circles, std::optional<Rect> bounds,
             std::optional<OccupancyMap> map)
    : polygons_(std::move(polygons)), circles_(std::move(circles)), bounds_(bounds), map_(std::move(map)) {
  for (const Polygon& p : polygons_) {
    for (std::size_t i = 0; i < p.size(); ++i) edges_.push_back(p.edge(i));
  }
  if (bounds_) {
    const Rect& b = *bounds_;
    const Vec2 c[4] = {b.min, {b.max.x, b.min.y}, b.max, {b.min.x, b.max.y}};
    for (int i = 0; i < 4; ++i) edges_.push_back({c[i], c[(i + 1) % 4]});
  }
  build_grid();
}

void World::build_grid() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Rect ext{{kInf, kInf}, {-kInf, -kInf}};
  auto grow = [&ext](const Rect& r) {
    ext.min = {std::min(ext.min.x, r.min.x), std::min(ext.min.y, r.min.y)};
    ext.max = {std::max(ext.max.x, r.max.x), std::max(ext.max.y, r.max.y)};
  };
  auto box_of = [](const Segment& s) {
    return Rect{{std::min(s.a.x, s.b.x), std::min(s.a.y, s.b.y)}, {std::max(s.a.x, s.b.x), std::max(s.a.y, s.b.y)}};
  };
  auto box_of_circle = [](const Circle& c) {
    return Rect{{c.center.x - c.radius, c.center.y - c.radius}, {c.center.x + c.radius, c.center.y + c.radius}};
  };
  for (const Segment& e : edges_) grow(box_of(e));
  for (const Circle& c : circles_) grow(box_of_circle(c));
  if (map_) grow({map_->origin(), map_->origin() + map_->size()});
  if (ext.min.x > ext.max.x) ext = {{0.0, 0.0}, {kCellSize, kCellSize}};
  extent_ = ext;
  // kCellSize cells where there are many edges and circles; up to
  // kCoarseCellSize where there are fewer than kCellsPerItem cells per
  // edge and circle (a big arena with only its walls needs no fine grid of
  // empty cells, which would cost more memory than its robots, and cells
  // much coarser would tell the free space from the walls less well);
  // larger ones only where there would be more than kMaxCells.
  const double w = ext.max.x - ext.min.x;
  const double h = ext.max.y - ext.min.y;
  const double cells_wanted = kCellsPerItem * static_cast<double>(edges_.size() + circles_.size()) + 1024.0;
  const double sparse = std::min(kCoarseCellSize, std::sqrt(w) * std::sqrt(h / cells_wanted));
  cell_size_ = std::max({kCellSize, sparse, std::sqrt(w) * std::sqrt(h / kMaxCells), w / kMaxCells, h / kMaxCells});
  if (!std::isfinite(cell_size_)) cell_size_ = std::numeric_limits<double>::max();
  inv_cell_size_ = 1.0 / cell_size_;
  auto cells_along = [this](double len) {
    return static_cast<int>(std::clamp(std::ceil(len / cell_size_), 1.0, static_cast<double>(kMaxCells)));
  };
  grid_cols_ = cells_along(w);
  grid_rows_ = cells_along(h);
  // Pad by one cell so items on the far boundary fall inside the grid.
  grid_cols_ += 1;
  grid_rows_ += 1;

  // Two passes (count, then fill) give one flat array with no per-cell vectors.
  const std::size_t n_cells = static_cast<std::size_t>(grid_cols_) * grid_rows_;
  cells_.assign(n_cells, Cell{});
  auto for_each_item = [&](auto&& emit) {
    for (std::size_t i = 0; i < edges_.size(); ++i) {
      visit_cells_in_box(box_of(edges_[i]), [&](std::size_t cell) { emit(cell, static_cast<std::uint32_t>(i)); });
    }
    for (std::size_t i = 0; i < circles_.size(); ++i) {
      visit_cells_in_box(box_of_circle(circles_[i]),
                         [&](std::size_t cell) { emit(cell, static_cast<std::uint32_t>(edges_.size() + i)); });
    }
  };
  for_each_item([&](std::size_t cell, std::uint32_t) { ++cells_[cell].count; });
  std::uint32_t offset = 0;
  for (Cell& c : cells_) {
    c.first = offset;
    offset += c.count;
    c.count = 0;
  }
  items_.assign(offset, 0);
  for_each_item([&](std::size_t cell, std::uint32_t item) {
    Cell& c = cells_[cell];
    items_[c.first + c.count++] = item;
  });

  // The polygons whose boxes overlap each cell, for "is this point inside one".
  poly_cells_.assign(n_cells, Cell{});
  for (const Polygon& poly : polygons_)
    visit_cells_in_box(poly.bounds(), [&](std::size_t c) { ++poly_cells_[c].count; });
  offset = 0;
  for (Cell& c : poly_cells_) {
    c.first = offset;
    offset += c.count;
    c.count = 0;
  }
  poly_items_.assign(offset, 0);
  for (std::size_t i = 0; i < polygons_.size(); ++i) {
    visit_cells_in_box(polygons_[i].bounds(), [&](std::size_t c) {
      Cell& cell = poly_cells_[c];
      poly_items_[cell.first + cell.count++] = static_cast<std::uint32_t>(i);
    });
  }
  build_clearance();
}

void World::build_clearance() {
  clear_.assign(cells_.size(), 255);
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    if (cells_[i].count > 0 || poly_cells_[i].count > 0) clear_[i] = 0;
  }
  detail::chessboard_distance(clear_, grid_cols_, grid_rows_);
}

double World::items_free_radius(Vec2 p) const {
  // Every cell within k - 1 of p's cell is empty, and p is inside its cell.
  if (!extent_.contains(p)) return 0.0;
  const int k = clear_[cell_index(p)];
  return k >= 1 ? (k - 1) * cell_size_ : 0.0;
}

double World::free_radius(Vec2 p) const {
  if (bounds_ && !bounds_->contains(p)) return 0.0;
  const double items = items_free_radius(p);
  return map_ ? std::min(items, map_->free_radius(p)) : items;
}

template <class Visit>
void World::visit_polygons_containing(Vec2 p, Visit&& visit) const {
  if (polygons_.empty() || !extent_.contains(p)) return;
  const Cell& cell = poly_cells_[cell_index(p)];
  for (std::uint32_t k = 0; k < cell.count; ++k) {
    const Polygon& poly = polygons_[poly_items_[cell.first + k]];
    if (poly.bounds().contains(p) && geometry::contains(poly, p)) visit(poly);
  }
}

std::size_t World::cell_index(Vec2 p) const {
  auto index = [this](double v, double lo, int n) {
    // Clamped in double first: a far point must not overflow the int cast;
    // then non-negative, so truncation is the floor.
    return static_cast<int>(std::clamp((v - lo) * inv_cell_size_, 0.0, static_cast<double>(n - 1)));
  };
  return static_cast<std::size_t>(index(p.y, extent_.min.y, grid_rows_)) * grid_cols_ +
         index(p.x, extent_.min.x, grid_cols_);
}

template <class Visit>
void World::visit_cells_in_box(const Rect& box, Visit&& visit) const {
  // Clamped in double first: a far box must not overflow the int cast.
  // The same cell arithmetic as cell_index, so a point on a cell boundary
  // is looked up where it was filed.
  auto col = [&](double x) {
    return static_cast<int>(std::clamp((x - extent_.min.x) * inv_cell_size_, 0.0, static_cast<double>(grid_cols_ - 1)));
  };
  auto row = [&](double y) {
    return static_cast<int>(std::clamp((y - extent_.min.y) * inv_cell_size_, 0.0, static_cast<double>(grid_rows_ - 1)));
  };
  const int c0 = col(box.min.x), c1 = col(box.max.x), r0 = row(box.min.y), r1 = row(box.max.y);
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) visit(static_cast<std::size_t>(r) * grid_cols_ + c);
  }
}

bool World::inside_solid(Vec2 p, double items_free) const {
  // From inside solid the edges alone would show only its far side (or
  // nothing, beyond the walls); circles and occupied cells answer 0 there,
  // and so must polygons and the outside of the bounds.
  if (bounds_ && !bounds_->contains(p)) return true;
  if (items_free > 0.0) return false;
  bool inside = false;
  visit_polygons_containing(p, [&inside](const Polygon&) { inside = true; });
  return inside;
}

double World::walk_items(const Ray& ray) const {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n_edges = edges_.size();
  detail::walk_grid(
      ray, extent_.min, cell_size_, cell_size_, grid_cols_, grid_rows_, [&](int cx, int cy, double, double t_exit) {
        const Cell& cell = cells_[static_cast<std::size_t>(cy) * grid_cols_ + cx];
        for (std::uint32_t k = 0; k < cell.count; ++k) {
          const std::uint32_t item = items_[cell.first + k];
          const std::optional<double> t = item < n_edges ? geometry::cast_ray(ray, edges_[item])
                                                         : geometry::cast_ray(ray, circles_[item - n_edges]);
          if (t && *t < best) best = *t;
        }
        // A hit before this cell's exit cannot be beaten by later cells.
        return best > t_exit;
      });
  return best;
}

std::optional<RayHit> World::cast_ray(const Ray& ray) const {
  double t = ray.max_range;
  cast_fan(ray.origin, std::span<const Vec2>(&ray.direction, 1), std::span<double>(&t, 1));
  if (t == kNoHit) return std::nullopt;
  return RayHit{t, ray.at(t)};
}

void World::cast_fan(Vec2 origin, std::span<const Vec2> directions, std::span<double> ranges) const {
  assert(directions.size() == ranges.size());
  // What holds for the origin holds for every ray: in open space most rays
  // end before any edge or occupied cell, and skip the walks.
  const double items_free = items_free_radius(origin);
  if (inside_solid(origin, items_free)) {
    std::fill(ranges.begin(), ranges.end(), 0.0);
    return;
  }
  const double map_free = map_ ? map_->free_radius(origin) : std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < directions.size(); ++k) {
    const double limit = ranges[k];
    double best = kNoHit;
    if (items_free < limit) best = walk_items({origin, directions[k], limit});
    const double within = std::min(limit, best);
    if (map_ && map_free < within) {
      if (auto t = map_->cast_ray({origin, directions[k], within}); t && *t < best) best = *t;
    }
    ranges[k] = best <= limit ? best : kNoHit;
  }
}

double World::signed_distance(Vec2 p, double max_dist) const {
  double best = max_dist;
  // Far from everything the fields vouch for, nothing needs looking at.
  if (max_dist <= free_radius(p)) return max_dist;
  const std::size_t n_poly_edges = edges_.size() - (bounds_ ? 4 : 0);
  const std::size_t n_edges = edges_.size();
  const Rect box{{p.x - max_dist, p.y - max_dist}, {p.x + max_dist, p.y + max_dist}};
  // Edges compared by squared distance, one square root at the end.
  double best_edge2 = max_dist * max_dist;
  visit_cells_in_box(box, [&](std::size_t cell_index) {
    const Cell& cell = cells_[cell_index];
    for (std::uint32_t k = 0; k < cell.count; ++k) {
      const std::uint32_t item = items_[cell.first + k];
      if (item < n_poly_edges) {
        best_edge2 = std::min(best_edge2, norm2(p - geometry::closest_point(edges_[item], p)));
      } else if (item >= n_edges) {
        best = std::min(best, geometry::signed_distance(circles_[item - n_edges], p));
      }
    }
  });
  best = std::min(best, std::sqrt(best_edge2));
  // Inside a polygon the distance to its boundary counts as negative.
  visit_polygons_containing(p, [&](const Polygon& poly) { best = std::min(best, geometry::signed_distance(poly, p)); });
  if (bounds_) {
    const Rect& b = *bounds_;
    if (b.contains(p)) {
      best = std::min({best, p.x - b.min.x, b.max.x - p.x, p.y - b.min.y, b.max.y - p.y});
    } else {
      // Outside, the depth is the distance back to the arena, which beyond a
      // corner is to the corner, not to the nearer wall's line.
      best = std::min(best, -detail::distance_to_box(b, p));
    }
  }
  if (map_) best = std::min(best, map_->signed_distance(p, max_dist));
  return best;
}

}  // namespace formation::world

#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "formation/geometry/ray.hpp"
#include "formation/geometry/shapes.hpp"
#include "formation/world/occupancy_map.hpp"

namespace formation::world {

/// Where a ray first meets the static world.
struct RayHit {
  double distance = 0.0;  ///< along the ray [m]
  geometry::Vec2 point;   ///< world frame [m]
};

/// The static world: polygon and circle obstacles, optional arena bounds
/// (walls; everything outside is solid) and an optional occupancy bitmap,
/// with a uniform grid over the edges and circles so ray casts and distance
/// queries touch only nearby geometry. Immutable once built.
class World {
 public:
  /// Side of a grid cell [m]: a ray in clutter meets a few edges per cell.
  static constexpr double kCellSize = 0.5;
  /// The grid never has more cells than this; huge arenas get larger cells.
  static constexpr double kMaxCells = 4.0e6;
  /// Nor, up to cells of kCoarseCellSize, many more cells than this per
  /// edge and circle (plus a thousand).
  static constexpr double kCellsPerItem = 16.0;
  static constexpr double kCoarseCellSize = 1.0;

  World() : World({}, {}, std::nullopt, std::nullopt) {}
  World(std::vector<geometry::Polygon> polygons, std::vector<geometry::Circle> circles,
        std::optional<geometry::Rect> bounds, std::optional<OccupancyMap> map);

  const std::vector<geometry::Polygon>& polygons() const { return polygons_; }
  const std::vector<geometry::Circle>& circles() const { return circles_; }
  const std::optional<geometry::Rect>& bounds() const { return bounds_; }
  const std::optional<OccupancyMap>& map() const { return map_; }
  /// A box holding all the static geometry (the bounds when there are any).
  geometry::Rect extent() const { return extent_; }

  /// The nearest hit of the ray on any static obstacle, wall or occupied
  /// cell, within ray.max_range.
  std::optional<RayHit> cast_ray(const geometry::Ray& ray) const;

  /// What cast_fan writes for a ray that meets nothing within its range.
  static constexpr double kNoHit = std::numeric_limits<double>::infinity();
  /// Casts rays from one origin (a sensor's beam): ray k runs along
  /// directions[k] (unit) up to ranges[k], and ranges[k] becomes the
  /// distance of its nearest hit, or kNoHit; as cast_ray would, with the
  /// checks that depend on the origin alone made once.
  void cast_fan(geometry::Vec2 origin, std::span<const geometry::Vec2> directions, std::span<double> ranges) const;

  /// Signed distance from p to the nearest obstacle or wall [m], negative
  /// inside an obstacle or outside the bounds; capped at max_dist.
  double signed_distance(geometry::Vec2 p, double max_dist) const;

  /// A distance within which nothing static lies around p (no obstacle,
  /// wall or occupied cell): a cheap lower bound of signed_distance, from
  /// per-cell distance fields, for skipping casts that cannot hit [m]; 0
  /// when p is in or next to something, or outside the bounds.
  double free_radius(geometry::Vec2 p) const;

  /// Clearance of a disc: signed_distance(center) - radius, capped [m].
  double clearance(const geometry::Circle& disc, double max_dist) const {
    return signed_distance(disc.center, max_dist + disc.radius) - disc.radius;
  }

 private:
  struct Cell {
    std::uint32_t first = 0;  // into items_
    std::uint32_t count = 0;
  };
  // An item is an edge (index into edges_) or, when >= edges_.size(), a circle.
  void build_grid();
  std::size_t cell_index(geometry::Vec2 p) const;
  // Calls visit(polygon) for every polygon containing p (boundary included).
  template <class Visit>
  void visit_polygons_containing(geometry::Vec2 p, Visit&& visit) const;
  template <class Visit>
  void visit_cells_in_box(const geometry::Rect& box, Visit&& visit) const;

  std::vector<geometry::Polygon> polygons_;
  std::vector<geometry::Circle> circles_;
  std::optional<geometry::Rect> bounds_;
  std::optional<OccupancyMap> map_;
  std::vector<geometry::Segment> edges_;  // polygon edges, then wall edges
  geometry::Rect extent_;
  double cell_size_ = kCellSize;
  double inv_cell_size_ = 1.0 / kCellSize;
  int grid_cols_ = 0;
  int grid_rows_ = 0;
  std::vector<Cell> cells_;
  std::vector<std::uint32_t> items_;
  std::vector<Cell> poly_cells_;
  std::vector<std::uint32_t> poly_items_;
  // Per cell: how many cells away the nearest cell holding an edge, a
  // circle or a polygon is, in the chessboard metric, capped at 255.
  std::vector<std::uint8_t> clear_;
  void build_clearance();
  // As free_radius, for the edges, circles and polygons alone.
  double items_free_radius(geometry::Vec2 p) const;
  // Whether p is outside the bounds or inside a polygon; items_free is
  // items_free_radius(p).
  bool inside_solid(geometry::Vec2 p, double items_free) const;
  // The nearest edge or circle along the ray (kNoHit when none).
  double walk_items(const geometry::Ray& ray) const;
};

}  // namespace formation::world

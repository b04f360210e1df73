#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "formation/geometry/shapes.hpp"
#include "formation/world/world.hpp"

namespace formation::world {

/// A path of a disc's centre through the free space [m]: its points from
/// the start to the end, and its length.
struct Path {
  std::vector<geometry::Vec2> points;
  double length_m = 0.0;
};

/// The free space of a disc's centre: every point at least `inflation`
/// from every obstacle, wall and occupied cell of a world (the world's own
/// signed_distance, so polygons, circles, bounds and bitmaps alike), over a
/// grid of square cells within a region, for certifying that a robot can
/// reach a place and measuring the shortest way there.
///
/// Soundness first: a path it gives is free at every point, not only at its
/// vertices. A cell is *safe* when its whole square is free (its centre is
/// inflation + cell / sqrt 2 clear), so a line through safe cells is free;
/// a segment anywhere else is walked by steps no longer than its clearance
/// allows (see segment_free). What the grid misses is the other way: a
/// passage narrower than about a cell beyond the disc counts as closed.
///
/// It keeps a reference to the world, which must outlive it.
class FreeSpaceGrid {
 public:
  /// Where a segment grazes the free space's edge it is sampled every
  /// kStep metres, and every sample must be kStep / 2 clear beyond the
  /// inflation: the points between two samples are then clear too.
  static constexpr double kStep = 2e-3;
  /// The most cells a grid may have (about 400 MB of search state).
  static constexpr double kMaxCells = 2.0e7;

  /// Builds the grid: cell_m squares over region, one exact clearance query
  /// each. Throws std::invalid_argument for an inflation < 0 or not finite,
  /// a cell <= 0, an empty region or one of more than kMaxCells cells.
  FreeSpaceGrid(const World& world, double inflation_m, double cell_m, const geometry::Rect& region);

  double inflation_m() const { return inflation_; }
  double cell_m() const { return cell_; }
  const geometry::Rect& region() const { return region_; }
  int cols() const { return cols_; }
  int rows() const { return rows_; }

  /// Whether a disc of the inflation centred at p keeps kStep / 2 from
  /// everything: the clearance every point the search keeps has.
  bool point_free(geometry::Vec2 p) const;
  /// Whether every point of the segment from a to b is at least the
  /// inflation from everything (and its samples kStep / 2 more).
  bool segment_free(geometry::Vec2 a, geometry::Vec2 b) const;

  /// The connected region of safe cells p reaches by a free segment to one
  /// of the safe cells near it (within kAttachCells), as an id >= 0; -1
  /// when it reaches none. Two points with the same id are joined by a
  /// free path.
  int component(geometry::Vec2 p) const;
  /// How many components there are: their ids are 0 to this less one.
  int component_count() const { return static_cast<int>(component_size_.size()); }
  /// How many safe cells the component `id` has.
  std::size_t component_cells(int id) const { return component_size_.at(static_cast<std::size_t>(id)); }
  /// The centre of every safe cell of component `id`, row by row.
  std::vector<geometry::Vec2> component_points(int id) const;

  /// The shortest free path from `from` to `to`, or nullopt when the grid
  /// finds none (blocked, or an end not free): any-angle A* over the safe
  /// cells (Lazy Theta*, lines of sight through safe cells), then the path
  /// pulled taut against the exact free space (vertices moved toward the
  /// straight line between their neighbours, bends split where the path
  /// wraps a curve, vertices dropped where their neighbours see each other)
  /// until it stops shortening. Its length is then within a fraction of a
  /// per cent above the exact shortest length in the free space (tests:
  /// round a disc, 0.1 %), and never below it.
  std::optional<Path> shortest_path(geometry::Vec2 from, geometry::Vec2 to) const;

  /// Safe cells an end joins from up to this many cells away in each axis.
  static constexpr int kAttachCells = 3;

 private:
  int index(int col, int row) const { return row * cols_ + col; }
  geometry::Vec2 centre(int k) const;
  // The cell holding p, or -1 outside the grid.
  int cell_of(geometry::Vec2 p) const;
  // Whether the line between two cell centres crosses safe cells only.
  bool grid_sight(int a, int b) const;
  // The safe cells near p that a free segment from p reaches.
  std::vector<int> attach(geometry::Vec2 p) const;
  void label_components();
  // The point of the segment nearest to an obstacle (a sample of it), or a
  // when the whole segment is more than a cell clear.
  geometry::Vec2 nearest_approach(geometry::Vec2 a, geometry::Vec2 b) const;
  // Pulls a free polyline taut in the exact free space (see shortest_path).
  void tighten(std::vector<geometry::Vec2>& points) const;

  const World& world_;
  double inflation_ = 0.0;
  double cell_ = 0.0;
  double reach_ = 0.0;  // clearance queries are capped at inflation + reach
  geometry::Rect region_;
  int cols_ = 0;
  int rows_ = 0;
  std::vector<float> clearance_;  // per cell: its centre's signed distance, capped, rounded down
  std::vector<std::uint8_t> safe_;
  std::vector<std::int32_t> component_;  // per cell: its component, -1 when not safe
  std::vector<std::size_t> component_size_;
};

/// The shortest free path for a disc's centre from `from` to `to` in the
/// world, obstacles inflated by inflation_m, over cells of cell_m: a
/// FreeSpaceGrid over the world's bounds (without bounds: the extent of its
/// geometry and both ends, grown by inflation_m + 1 m). nullopt when there
/// is none.
std::optional<Path> shortest_path(const World& world, geometry::Vec2 from, geometry::Vec2 to, double inflation_m,
                                  double cell_m);

/// The length of a polyline [m].
double polyline_length(const std::vector<geometry::Vec2>& points);

}  // namespace formation::world

#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "formation/control/controller.hpp"
#include "formation/geometry/vec2.hpp"

namespace formation::control {

/// How a LocalMap accumulates what a robot sensed.
struct LocalMapParams {
  double cell_m = 0.05;           ///< side of a square cell [m]; > 0
  double lethal_radius_m = 0.19;  ///< a cell this near an occupied one would put the footprint in contact [m]
  double inflation_m = 0.05;      ///< cells within lethal + this of an occupied one are costly [m]
  double soft_m = 0.3;            ///< cells within lethal + inflation + this cost a little more [m]
  double max_hit_range_m = 1.6;   ///< readings farther than this clear cells but mark none (beam spread) [m]
  /// A hit within this also marks where its beam's two edges end: the echo
  /// may have come from anywhere across the beam, and the edge nearer the
  /// robot's way is the one that matters [m]; 0: the axis only.
  double edge_hit_range_m = 1.0;
};

/// The occupancy of a cell in the robot's memory.
enum class CellCost : std::uint8_t {
  free,      ///< nothing sensed near it (or nothing at all: unknown is free)
  soft,      ///< within soft_m of the inflation: passable, preferred less
  inflated,  ///< within inflation_m of the lethal zone: passable, avoided
  lethal,    ///< the footprint centred here would touch an occupied cell
};

/// A sparse occupancy grid of what one robot has sensed, in the world
/// frame: evidence for a cell rises where a reading ends and falls where a
/// beam passes through it, so moving things (other robots) fade and walls
/// stay. Stored in tiles that exist only where something was sensed, so a
/// robot in the open keeps nothing. Unknown space is free.
///
/// The lethal and inflated costs follow every change of a cell at once;
/// the soft ring, which only a planned path weighs and which is most of
/// the cells an occupied one makes costly, is brought up to date when a
/// query first needs it. A robot among moving neighbours marks and clears
/// cells every step, and between two plans most of those changes undo
/// each other; they then cost nothing. What every query returns is as if
/// each change had spread at once.
class LocalMap {
 public:
  explicit LocalMap(const LocalMapParams& p = {});

  /// Takes one control period's readings from `pose`: each reading clears
  /// the cells along its axis up to the hit and, when it hit within
  /// max_hit_range_m, adds evidence at its end. Readings that end on a
  /// teammate's footprint (communicated) clear but mark nothing.
  void integrate(const geometry::Pose2& pose, std::span<const RangeObservation> ranges,
                 std::span<const geometry::Circle> teammates);

  /// The cell that holds world point p.
  struct Cell {
    std::int32_t x = 0;
    std::int32_t y = 0;
    bool operator==(const Cell&) const = default;
  };
  Cell cell_of(geometry::Vec2 p) const;
  geometry::Vec2 centre_of(Cell c) const;
  double cell_m() const { return p_.cell_m; }

  bool occupied(Cell c) const;
  CellCost cost(Cell c) const;
  /// Whether cost(c) >= level; for level inflated or lethal, without
  /// bringing the soft ring up to date.
  bool costs_at_least(Cell c, CellCost level) const;
  /// Whether no cell on the segment a-b is at least `worst` (the segment
  /// is walked cell by cell).
  bool segment_below(geometry::Vec2 a, geometry::Vec2 b, CellCost worst) const;
  /// Whether nothing was ever marked occupied (and still is).
  bool empty() const { return occupied_count_ == 0; }
  std::size_t occupied_count() const { return occupied_count_; }

  /// The box of cells [min, max] that holds every tile, if any.
  std::optional<std::pair<Cell, Cell>> extent() const;

  /// Marks the cell holding p occupied for good: beams through it do not
  /// clear it (what a robot found it cannot pass, though its beams saw
  /// nothing there). Only clear() forgets it.
  void mark_blocked(geometry::Vec2 p);

  /// Forgets everything.
  void clear();

  /// The nearest occupied cell's centre within `radius_m` of p, if any
  /// (visits the cells of the disc: keep radius small).
  std::optional<geometry::Vec2> nearest_occupied(geometry::Vec2 p, double radius_m) const;

  /// Calls visit(centre) for every occupied cell whose centre is within
  /// `radius_m` of p (visits the cells of the disc: keep radius small).
  template <class Visit>
  void visit_occupied(geometry::Vec2 p, double radius_m, Visit&& visit) const {
    if (occupied_count_ == 0) return;
    const Cell c = cell_of(p);
    const auto reach = static_cast<std::int32_t>(radius_m / p_.cell_m) + 1;
    for (std::int32_t dy = -reach; dy <= reach; ++dy) {
      for (std::int32_t dx = -reach; dx <= reach; ++dx) {
        const Cell n{c.x + dx, c.y + dy};
        if (!occupied(n)) continue;
        const geometry::Vec2 q = centre_of(n);
        if (norm2(q - p) <= radius_m * radius_m) visit(q);
      }
    }
  }

 private:
  static constexpr int kTileBits = 4;  // 16 x 16 cells a tile
  static constexpr int kTileSide = 1 << kTileBits;
  static constexpr int kTileCells = kTileSide * kTileSide;
  struct Tile {
    std::int8_t evidence[kTileCells] = {};
    // Whether the cell's soft ring is counted in the soft layer, and
    // whether the cell is in pending_ (kSoftCounted, kSoftPending).
    std::uint8_t soft_state[kTileCells] = {};
    std::uint16_t lethal[kTileCells] = {};    // occupied cells within the lethal radius
    std::uint16_t inflated[kTileCells] = {};  // ... within lethal + inflation
  };
  struct SoftTile {
    std::uint16_t soft[kTileCells] = {};  // occupied cells within lethal + inflation + soft
  };
  struct Offset {
    std::int32_t dx, dy;
    std::uint8_t level;  // 0 lethal, 1 inflated
  };
  // The tiles of one layer, with the one looked up last (nullptr: none
  // there), as walks along a beam or a row stay in one tile for many cells
  // in turn. A map is one robot's and read by one thread at a time, so the
  // cache may change in a const look-up.
  template <class T>
  struct Tiles {
    std::unordered_map<std::uint64_t, std::unique_ptr<T>> map;
    bool cached = false;
    std::uint64_t last_key = 0;
    T* last = nullptr;
    T* find(std::uint64_t k);
    T& get(std::uint64_t k, bool& made);
    void clear();
  };
  static std::uint64_t key(std::int32_t tx, std::int32_t ty);
  const Tile* tile(Cell c) const;
  Tile& tile_for(Cell c);
  void add_evidence(Cell c, int delta);
  void spread_near(Cell c, int sign);
  void spread_soft(Cell c, int sign) const;
  void bring_soft_up_to_date() const;
  void make_tiles_within_reach(Cell c);

  LocalMapParams p_;
  std::vector<Offset> near_disc_;                                 // the cells an occupied one makes lethal or inflated
  std::vector<std::pair<std::int32_t, std::int32_t>> soft_disc_;  // ... soft
  // How far the discs go either side along each row, from dy = -reach on
  // [cells]: the tiles an occupied cell's costs reach are made with it, so
  // beams clear evidence in the same cells whether or not the soft layer
  // has been filled there yet.
  std::vector<std::int32_t> row_reach_;
  mutable Tiles<Tile> tiles_;
  // The soft layer and the cells whose occupancy changed since it was
  // last brought up to date: a cache of the evidence, so const queries
  // may fill it.
  mutable Tiles<SoftTile> soft_tiles_;
  mutable std::vector<Cell> pending_;
  std::size_t occupied_count_ = 0;
  // The box of every tile made: tiles are never dropped.
  std::int32_t min_tx_ = 0, min_ty_ = 0, max_tx_ = -1, max_ty_ = -1;
};

/// What plan_path weighs a step into a cell of cost `c` by (times the
/// step's length in cells): free 1, soft 1.6, inflated 6, lethal 50.
double step_weight(CellCost c);

/// Whether a reading hit within `range_m`: when a navigator makes its map,
/// so a robot that never comes near anything keeps none.
bool hit_within(std::span<const RangeObservation> ranges, double range_m);

/// Whether the segment from `from` to `to` is below `worst` over the map
/// once past its first `skip_m` (a robot may stand nearer a wall than a
/// cell's half-diagonal, and its own cell must not block its sight).
bool clear_beyond(const LocalMap& map, geometry::Vec2 from, geometry::Vec2 to, double skip_m, CellCost worst);

/// The farthest point of path[from, end) within `lookahead_m` along the
/// path from path[from] that `in_sight` accepts, looked for from the far
/// end back down to (not including) path[floor]; path[floor] when none is.
/// A carrot to head for straight, on a planned path or a recorded trail.
template <class InSight>
geometry::Vec2 farthest_in_sight(std::span<const geometry::Vec2> path, std::size_t from, std::size_t end,
                                 double lookahead_m, std::size_t floor, InSight&& in_sight) {
  std::size_t last = from;
  for (double along = 0.0; last + 1 < end; ++last) {
    along += distance(path[last], path[last + 1]);
    if (along > lookahead_m) break;
  }
  for (std::size_t k = last; k > floor; --k) {
    if (in_sight(path[k])) return path[k];
  }
  return path[floor];
}

/// A path over a LocalMap from `from` to `to` (world points, the first and
/// last of the result), the cheapest by length weighted by cell cost
/// (A* over 8-connected cells, unknown cells free, lethal cells impassable
/// except to leave them when `from` is in one), searching within the map's
/// extent and the two points grown by `margin_m`, and no farther than
/// `window_m` from `from` along either axis; nullopt when none exists there
/// or the search would exceed `max_cells` cells. With `to` beyond the
/// window, the path ends where the cheapest way leaves the window, then at
/// `to` (what lies beyond is counted free).
std::optional<std::vector<geometry::Vec2>> plan_path(const LocalMap& map, geometry::Vec2 from, geometry::Vec2 to,
                                                     double margin_m, std::size_t max_cells,
                                                     double window_m = std::numeric_limits<double>::infinity());

}  // namespace formation::control

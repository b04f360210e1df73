#pragma once

// The world families' geometry (docs/worlds.md, "Families"): a trap, a wall
// with a gap, rooms, a maze, a cluttered field and a cave, each laid out
// from one draw of its parameters and a random stream, coordinates in whole
// millimetres. Where the travellers start and whether they can reach the
// goal is the scenario's (scenario/world_families.hpp), which draws the
// parameters, places the team and certifies every instance.

#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "formation/geometry/shapes.hpp"
#include "formation/world/occupancy_map.hpp"
#include "random/stream.hpp"

namespace formation::world {

/// One draw of a family's parameters, by name, in the family's order.
struct FamilyDraw {
  std::vector<std::pair<std::string, double>> values;
  /// The value of `name`; a family asking for one it was not drawn is a
  /// fault of ours (std::logic_error).
  double operator[](std::string_view name) const;
  int whole(std::string_view name) const { return static_cast<int>(std::lround((*this)[name])); }
};

/// The travellers as a world must make room for them: behind the start
/// point along the heading and to either side of it, and each one's
/// footprint, which doors and corridors must pass [m].
struct StartRoom {
  double depth_m = 0.0;
  double half_width_m = 0.0;
  double radius_m = 0.0;
};

/// What a family lays out: the world, where the travellers start and which
/// way they face, and where they go.
struct FamilyLayout {
  std::vector<geometry::Polygon> polygons;
  std::vector<geometry::Circle> circles;
  geometry::Rect bounds;
  std::optional<OccupancyMap> map;
  geometry::Vec2 start;
  double heading = 0.0;  ///< [rad]
  geometry::Vec2 goal;
  /// The cave's ends are chosen from its largest free region, once its
  /// free space is known (for the travellers' footprint), not here.
  bool ends_in_largest_region = false;
  std::string shape;  ///< what the draw made beyond its parameters ("turns LRL")
};

/// An instance of `family` (trap, gap, rooms, maze, clutter or cave) from
/// the draw d and rng; nullopt when the draw does not come out (a maze
/// folding onto itself, a cover the field cannot take).
std::optional<FamilyLayout> lay_out_family(std::string_view family, const FamilyDraw& d, random::Stream& rng,
                                           const StartRoom& room);

}  // namespace formation::world

#pragma once

// The clutter world's obstacles: random convex polygons kept apart, drawn
// by random sequential placement (docs/worlds.md). Private to the library;
// the scenario layer sizes the arena and places the robots.

#include <vector>

#include "formation/geometry/shapes.hpp"
#include "formation/geometry/vec2.hpp"
#include "random/stream.hpp"
#include "world/disc_grid.hpp"

namespace formation::world {

/// Between any two obstacles, and between an obstacle and a wall [m]: more
/// than a footprint's diameter, so the grown obstacles are disjoint convex
/// sets and the free space of a footprint's centre is one connected region.
inline constexpr double kClutterGap = 0.40;
/// An obstacle's circumscribed diameter [m].
inline constexpr double kClutterMinAcross = 0.3;
inline constexpr double kClutterMaxAcross = 1.5;

/// The obstacles of a clutter world, indexed by their circumscribed circles.
struct Clutter {
  explicit Clutter(const geometry::Rect& box) : index(box, kClutterMaxAcross + kClutterGap) {}

  std::vector<geometry::Polygon> polygons;
  DiscGrid index;  ///< the polygons' circumscribed circles, by polygon

  /// Whether poly (inside the circle (c, r)) keeps kClutterGap from every obstacle.
  bool clear(const geometry::Polygon& poly, geometry::Vec2 c, double r) const;
  /// The distance from p to the nearest obstacle less the gap, at most cap [m].
  double room(geometry::Vec2 p, double cap) const;
  /// p moved out of the obstacle it is deepest in (or nearest to, within
  /// clear_m), to clear_m from the obstacle's nearest point; a few rounds,
  /// for a neighbour it is then too close to. Between two close obstacles
  /// it may not get clear of both, and the caller searches on from there.
  geometry::Vec2 push_out(geometry::Vec2 p, double clear_m) const;
  /// Whether a disc (p, r) keeps `gap` from every obstacle.
  bool disc_clear(geometry::Vec2 p, double r, double gap) const;
};

/// Random sequential placement of obstacles in the square [-half, half]^2
/// until they cover `cover_m2`. Each draw measures the room around its
/// centre (to the nearest obstacle, less the gap, and to the walls); a
/// polygon larger than that is tried as drawn, then shrunk to the room.
/// The last one is cut to the area still missing. Returns the area
/// covered: short of cover_m2 only when many draws in a row found no room
/// (a small arena, where the band along the walls is a large part). At the
/// standard world's 16 % cover about one draw in fifteen still places an
/// obstacle; the rate then falls fast as the arena jams (17.5 % took three
/// times the draws of 16 %). Vertices are whole millimetres.
double fill_clutter(Clutter& cl, double half, double cover_m2, random::Stream& rng);

}  // namespace formation::world

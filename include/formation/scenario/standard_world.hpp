#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "formation/geometry/vec2.hpp"
#include "formation/scenario/scenario.hpp"

namespace formation::scenario {

/// Told how building a world and placing robots goes: the stage ("placing
/// robots"), and how many of how many are done (total 0: a stage with no
/// count). Called often (for every robot placed): it must be cheap.
using PlacementProgress = std::function<void(std::string_view stage, std::size_t done, std::size_t total)>;

/// The standard worlds by name (docs/worlds.md describes each).
inline constexpr std::array<std::string_view, 3> kStandardWorlds = {"open", "cave", "clutter"};

/// Whether `name` is one of kStandardWorlds.
bool is_standard_world(std::string_view name);

/// What standard_world builds.
struct StandardWorldOptions {
  /// open | cave | clutter.
  std::string world = "open";
  /// Robots to place; >= 1.
  std::size_t robots = 1;
  /// Seeds the world and the placement; the same seed gives the same scenario.
  std::uint64_t seed = 1;
  /// Free area per robot [m^2]; >= kMinAreaPerRobot. The arena is sized so
  /// that its free area is robots * area_per_robot_m2.
  double area_per_robot_m2 = 2.5;
  /// A goal common to every robot (a free point of the world); nullopt: each
  /// robot gets its own, its start mirrored through the arena's centre.
  std::optional<geometry::Vec2> goal;
  /// Told of the progress, when set.
  PlacementProgress progress;
};

/// The densest standard world [m^2 of free area per robot]: four footprints'
/// worth, well short of where random placement jams.
inline constexpr double kMinAreaPerRobot = 0.5;

/// What place_robots places in an existing world.
struct PlacementOptions {
  /// Robots to place; >= 1.
  std::size_t robots = 1;
  /// Seeds the placement.
  std::uint64_t seed = 1;
  /// A common goal; nullopt: the scenario's goal, or when it has none each
  /// robot its own, its start mirrored through the centre of the region.
  std::optional<geometry::Vec2> goal;
  /// Told of the progress, when set.
  PlacementProgress progress;
};

/// A world that cannot take the robots asked for, or a goal that is not a
/// free point of the world: bad input, not a bug.
class PlacementError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Builds a complete scenario in memory: one of the standard worlds sized
/// for o.robots X80s at o.area_per_robot_m2 of free area each, the robots
/// placed uniformly over the free space (footprints clear of each other and
/// of every obstacle) with random yaws, and goals; self_organizing (neighbours sensed) with
/// its default parameters, dt 0.1 s, max_time 300 s, stop all_arrived; named
/// "bench/<world>-<robots>". Deterministic in o. Every position is a whole
/// number of millimetres and every yaw of tenths of a degree, so to_yaml
/// writes it exactly. Throws std::invalid_argument for options out of range,
/// PlacementError when o.goal is not a free point.
Scenario standard_world(const StandardWorldOptions& o);

/// Replaces the robots of a scenario by o.robots new X80s (with the range
/// noise of its first robot) and sets the goals; the world, the goal, the
/// sim settings, the controller and the formation are kept, the seed
/// becomes o.seed. Without a formation the robots are placed uniformly over
/// the free space of the world (within its bounds, else the extent of its
/// obstacles and map), each with the common goal (o.goal, else the
/// scenario's) or, when there is none, its own: its start mirrored through
/// the centre of the region. With a formation the leader keeps its place,
/// name and goal (o.goal instead when given), and the o.robots - 1
/// followers, named follower1, ..., start in their slots of the shape
/// behind it, facing its way, with the common goal if there is one.
/// Throws PlacementError when the robots do not fit (a slot off the free
/// space, a custom shape with too few slots) or the goal is not a free
/// point, std::invalid_argument when o.robots is 0 (or 1 for a formation).
void place_robots(Scenario& s, const PlacementOptions& o);

}  // namespace formation::scenario

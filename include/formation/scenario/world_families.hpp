#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "formation/scenario/scenario.hpp"
#include "formation/world/path_search.hpp"

namespace formation::scenario {

/// One difficulty parameter of a world family: its name as `formation new`
/// and sweep files spell it, its unit, what it means, and the range an
/// instance draws it from (uniformly, from the instance's seed) unless the
/// user fixes it or narrows the range.
struct FamilyParam {
  std::string_view name;
  std::string_view unit;
  std::string_view doc;
  double default_min = 0.0;
  double default_max = 0.0;
  /// The widest range a user may ask for (outside: bad input).
  double limit_min = 0.0;
  double limit_max = 0.0;
  /// A whole number (a count, a choice): drawn uniformly among the whole
  /// numbers of its range, whose ends must be whole.
  bool integer = false;
};

/// A world family: a generator of randomized worlds of one kind (a trap, a
/// wall with a gap, ...), every instance certified solvable.
struct WorldFamily {
  std::string_view name;
  std::string_view doc;
  std::span<const FamilyParam> params;
};

/// The families `formation new --world NAME` builds (docs/worlds.md).
std::span<const WorldFamily> world_families();

/// The family called `name`, or nullptr.
const WorldFamily* find_world_family(std::string_view name);

/// A closed range a parameter is drawn from; min == max fixes it.
struct ParamRange {
  double min = 0.0;
  double max = 0.0;
};

/// Who travels through a family's world.
enum class Travellers {
  single,   ///< one robot, velocity_potential
  swarm,    ///< `robots` self_organizing robots sharing one goal
  v,        ///< a V formation of `robots` (leader_follower)
  platoon,  ///< a platoon of `robots` (leader_follower)
};

/// What generate_world builds.
struct FamilyOptions {
  std::string family;      ///< a name of world_families()
  std::uint64_t seed = 1;  ///< the same options and seed give the same scenario
  /// Ranges for some of the family's parameters (by name); the others keep
  /// their default ranges.
  std::map<std::string, ParamRange, std::less<>> params;
  Travellers travellers = Travellers::single;
  std::size_t robots = 1;  ///< 1 for single; >= 1 for a swarm, >= 2 for a formation; <= kMaxFamilyRobots
};

/// The most robots generate_world places: every one is given a certified
/// shortest path of its own.
inline constexpr std::size_t kMaxFamilyRobots = 100;

/// The name of a kind of travellers ("single", "swarm", "v", "platoon"),
/// and the kind of a name (nullopt when unknown).
std::string_view to_string(Travellers t);
std::optional<Travellers> travellers_from(std::string_view name);

/// How an instance came about.
struct GenerationReport {
  /// Instances drawn until one was certified (1: the first was): the
  /// others had a robot that could not reach its goal, a team that did not
  /// fit at the start, or geometry that did not come out (a maze folding
  /// onto itself).
  std::size_t draws = 0;
  /// The parameters the instance drew, by name, in the family's order.
  std::vector<std::pair<std::string, double>> values;
  /// Each robot's certified path, by robot: free for its footprint and the
  /// margin at every point, of length its shortest_path_m (to 1e-4 m).
  std::vector<world::Path> paths;
};

/// Builds an instance of a world family: the obstacles, start poses and a
/// goal, each robot certified to reach its goal (a grid search over the free
/// space with the footprint inflated by a margin) and given the length of
/// that shortest path (RobotSpec::shortest_path_m, the scenario key
/// `robots[].shortest_path`). Deterministic in o. Throws
/// std::invalid_argument for options out of range (an unknown family or
/// parameter, a range outside the parameter's limits or the wrong way
/// round, a bad number of robots), PlacementError (standard_world.hpp) when
/// kMaxFamilyDraws draws in a row give no certified instance (ranges that
/// cannot work together, a team too wide for the corridors).
Scenario generate_world(const FamilyOptions& o, GenerationReport* report = nullptr);

/// Draws generate_world makes before it gives up.
inline constexpr std::size_t kMaxFamilyDraws = 200;

/// The robots' footprint is certified to clear every obstacle by this much
/// along its path [m], and the search runs on cells of kFamilyCell [m].
inline constexpr double kFamilyMargin = 0.02;
inline constexpr double kFamilyCell = 0.05;

}  // namespace formation::scenario

#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "formation/control/apf.hpp"
#include "formation/control/leader_follower.hpp"
#include "formation/control/self_organizing.hpp"
#include "formation/control/velocity_potential.hpp"
#include "formation/formation/team.hpp"
#include "formation/geometry/pose2.hpp"
#include "formation/sim/simulation.hpp"
#include "formation/world/world.hpp"

namespace formation::scenario {

/// The most a scenario may ask for. Larger input is refused with its
/// place in the file, before the time or memory it would cost is spent
/// (docs/scenario-format.md, "Limits"); `formation new` writes nothing
/// beyond them. A map image's pixels are limited by world::OccupancyMap.
struct Limits {
  double max_coordinate_m = 1e6;  ///< |x| and |y| of every point, pose and corner [m]
  double max_yaw_deg = 1e4;       ///< |yaw| of a pose or a group [deg]
  /// Robots in all, groups expanded: a group of a million takes the
  /// sanitized debug build 0.9 GB and 41 s to load and place.
  std::size_t max_robots = 1'000'000;
  std::size_t max_polygon_vertices = 100'000;  ///< of one polygon
  std::size_t max_total_vertices = 4'000'000;  ///< of all polygons: about what a file of max_file_bytes holds
  /// A scenario file's size: yaml-cpp holds some 75 bytes per byte read,
  /// so this is about 5 GB and a minute or two of parsing; room for
  /// 700,000 robots listed one by one (`formation new` writes 89 bytes each).
  std::uintmax_t max_file_bytes = 64u << 20;
  double min_map_cell_m = 1e-6;  ///< a map cell's width and height [m]
};
inline constexpr Limits kLimits{};

/// The longest `robots[].shortest_path` a file may give [m]: a path
/// across the largest world, many times over.
inline constexpr double kMaxShortestPathM = 1e9;

/// One problem found in the input, where it is.
struct Diagnostic {
  std::string file;  ///< the scenario file, or "--set KEY=VALUE" for an override
  int line = 0;      ///< 1-based; 0 when unknown
  int column = 0;    ///< 1-based; 0 when unknown
  std::string message;
};

/// "FILE:LINE:COLUMN: error: MESSAGE" (or "warning" for a warning); a
/// problem of the whole file, or of a --set, is put at 1:1.
std::string format(const Diagnostic& d, std::string_view severity = "error");

/// Every problem of a scenario that could not be loaded.
class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// A `--set KEY=VALUE` override: a dotted path and a YAML value.
struct Override {
  std::string key;
  std::string value;
  /// How errors name it; empty: "--set KEY=VALUE".
  std::string label;

  /// The name errors in this override are reported under.
  std::string where() const { return label.empty() ? "--set " + key + "=" + value : label; }
};
/// Splits "KEY=VALUE"; nullopt when there is no '=' or the key is empty.
std::optional<Override> parse_override(const std::string& text);

/// The controller section, with every type's parameters (defaults where unset).
/// The controllers a scenario runs (`controller.type`).
enum class ControllerType { velocity_potential, apf, leader_follower, self_organizing };

/// Its name in a scenario ("velocity_potential", ...).
std::string_view to_string(ControllerType t);
/// The type of that name; nullopt for a name that is none.
std::optional<ControllerType> parse_controller_type(std::string_view name);

struct ControllerSpec {
  ControllerType type = ControllerType::velocity_potential;
  /// The navigator's: the robots' with velocity_potential, the leader's
  /// (and the followers' avoidance) with leader_follower.
  control::VelocityPotentialParams velocity_potential;
  control::ApfParams apf;
  /// `controller.follower`: the followers' law and safety (leader_follower).
  control::LeaderFollowerParams follower;
  /// `controller.neighbours` and `controller.communication_radius` (self_organizing).
  control::SelfOrganizingParams self_organizing;
};

/// A controller of `type` with its defaults, where they depend on the type:
/// a self_organizing swarm's members navigate with the thesis variant
/// (docs/controllers.md). The loader starts a file's controller from it, and
/// the writer leaves out what equals it.
ControllerSpec controller_defaults(ControllerType type);

/// The formation section (leader-follower), validated.
struct FormationSpec {
  std::string leader;  ///< robot name, or an id as text; empty: the first robot
  formation::FormationParams params;
  std::optional<control::Command> leader_motion;  ///< prescribed v [m/s], omega [rad/s]
};

/// One robot, groups already expanded and placed.
struct RobotSpec {
  std::string name;
  std::string model = "x80";
  geometry::Pose2 pose;           ///< yaw in radians
  std::optional<sim::Goal> goal;  ///< its own goal, or the scenario's
  double range_noise_sd_m = 0.0;  ///< Gaussian noise on every range reading [m]
  /// The length of the shortest way from the start to the goal that the
  /// robot's footprint (and a margin) fits along [m], when known (a
  /// generated world certifies it); metrics.json's path_ratio is measured
  /// against it.
  std::optional<double> shortest_path_m;
};

/// A validated scenario: plain data, SI units, radians.
struct Scenario {
  std::string name;
  std::string description;
  std::filesystem::path file;
  std::uint64_t seed = 1;
  sim::SimConfig sim;
  std::vector<geometry::Polygon> polygons;  ///< polygon and rect obstacles
  std::vector<geometry::Circle> circles;
  std::optional<geometry::Rect> bounds;
  std::optional<world::OccupancyMap> map;
  std::optional<sim::Goal> goal;
  std::vector<RobotSpec> robots;
  ControllerSpec controller;
  std::optional<FormationSpec> formation;
  /// Things that are not errors but a user should hear of (a parameter of
  /// another controller type, ignored), formatted like errors.
  std::vector<Diagnostic> warnings;
  /// The YAML document as run: the file with its overrides applied (and a
  /// map image's path made absolute), for a self-contained run directory.
  std::string effective_yaml;

  /// The static world the scenario describes.
  world::World make_world() const;
};

/// Loads and validates a scenario file, applying overrides first. Throws
/// ScenarioError listing every problem found (unreadable file, not a
/// regular file, larger than kLimits, YAML syntax, unknown key, wrong type,
/// impossible value, unplaceable robot). `limits` are kLimits but for a
/// caller with a smaller budget (a fuzzer).
Scenario load(const std::filesystem::path& file, const std::vector<Override>& overrides = {},
              const Limits& limits = kLimits);

/// The same from the text of a scenario file; `file` names it in errors,
/// and a map image's path is relative to its folder.
Scenario load_text(std::string text, const std::filesystem::path& file, const std::vector<Override>& overrides = {},
                   const Limits& limits = kLimits);

/// The robots a scenario describes, in id order, each with its model,
/// role, pose, goal and controller: what make_simulation gives the
/// simulation, for a caller that puts controllers of its own in.
std::vector<sim::RobotSetup> make_robots(const Scenario& scenario);
/// The scenario's run-wide settings as the simulation takes them (the
/// formation, a swarm's communication radius).
sim::SimConfig make_config(const Scenario& scenario);

/// Builds the simulation a scenario describes: world, robots, controllers.
std::unique_ptr<sim::Simulation> make_simulation(const Scenario& scenario);
/// The same with real robots: the plant senses and moves them.
std::unique_ptr<sim::Simulation> make_simulation(const Scenario& scenario, std::unique_ptr<plant::Plant> plant);

/// Where the bundled scenarios live: $FORMATION_SCENARIOS if set, else
/// found from the executable's own place (a build in the source tree, or
/// PREFIX/share/formation/scenarios for an installed one), else ./scenarios.
std::filesystem::path bundled_dir();

/// Resolves a scenario argument: an existing file as it is, else a bundled
/// name such as "thesis/ch8-concave", else anything else at that path (a
/// directory, a FIFO: load refuses it, saying what it is). nullopt when
/// nothing is there.
std::optional<std::filesystem::path> resolve(const std::string& arg);
/// The same with the bundled scenarios in `dir` (a program that finds them
/// its own way, such as the Python module).
std::optional<std::filesystem::path> resolve(const std::string& arg, const std::filesystem::path& dir);

/// A bundled scenario: its name (path under bundled_dir() without .yaml) and description.
struct BundledScenario {
  std::string name;
  std::string description;
  std::filesystem::path file;
};
/// Every bundled scenario, sorted by name.
std::vector<BundledScenario> list_bundled();
/// Every scenario under `dir`, sorted by name.
std::vector<BundledScenario> list_bundled(const std::filesystem::path& dir);

}  // namespace formation::scenario

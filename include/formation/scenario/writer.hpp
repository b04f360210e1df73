#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "formation/scenario/scenario.hpp"
#include "formation/world/occupancy_map.hpp"

namespace formation::scenario {

/// How to_yaml writes a scenario.
struct YamlOptions {
  /// world.map.image as written: the map's PNG, relative to the scenario
  /// file; must be set when the scenario has a map.
  std::string map_image;
  /// Comment lines at the top of the file, each without its '#'.
  std::vector<std::string> comments;
};

/// The scenario as a scenario file (docs/scenario-format.md) that load() reads back to
/// the same scenario: every number in its shortest exact decimal, robots
/// listed one a line by pose [x m, y m, yaw deg] with their own goals,
/// controller parameters only where they differ from the defaults, a
/// formation (leader_follower) with every key of its section, the name
/// only when not empty (else the file's stem names it). A yaw or a
/// formation angle reads back exactly when it is a whole number of
/// millionths of a degree. Throws std::invalid_argument for a map without
/// options.map_image.
std::string to_yaml(const Scenario& s, const YamlOptions& options = {});

}  // namespace formation::scenario

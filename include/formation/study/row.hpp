#pragma once

// One finished run of a sweep: its inputs and what it measured, as a line
// of runs.jsonl and a row of runs.csv (docs/sweeps.md, "Rows").

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "formation/scenario/scenario.hpp"
#include "formation/sim/simulation.hpp"
#include "formation/study/spec.hpp"

namespace formation::study {

/// What a run measured.
struct Outcome {
  std::string stop_reason;  ///< "all_arrived", "first_arrived", "leader_arrived", "team_arrived", "max_time"
  std::size_t robots = 0;
  std::size_t with_goal = 0;           ///< robots with a goal
  std::size_t arrived = 0;             ///< of those, at their goal
  bool all_arrived = false;            ///< every robot with a goal arrived (and there is one)
  std::optional<bool> leader_arrived;  ///< a formation's leader, when it has a goal
  /// A formation with a leader's goal: the leader arrived and every follower
  /// was in its slot (metrics.json formation.team_arrived).
  std::optional<bool> team_arrived;
  /// What a sweep counts as success: team_arrived for a formation with a
  /// leader's goal, else all_arrived.
  bool success() const { return team_arrived.value_or(all_arrived); }
  double sim_time_s = 0.0;
  std::int64_t steps = 0;
  double wall_time_s = 0.0;  ///< loading the scenario, building and running it [s]
  /// On success, the last arrival (a formation: the team's arrival) [s].
  std::optional<double> time_to_arrive_s;
  double path_median_m = 0.0;  ///< of the robots' path lengths [m]
  double path_max_m = 0.0;
  /// A single robot's path over its certified shortest path
  /// (`robots[].shortest_path`, which family worlds carry), when there is one.
  std::optional<double> path_ratio;
  std::int64_t obstacle_collisions = 0;
  std::int64_t robot_collisions = 0;
  std::optional<double> min_clearance_m;
  std::optional<double> min_separation_m;
};

/// A finished run.
struct Row {
  std::size_t index = 0;
  std::string key;
  std::string group;
  std::string world;  ///< the world's label
  /// The parameters a family's instance drew, by name; empty for a scenario file.
  std::vector<std::pair<std::string, double>> world_params;
  std::uint64_t seed = 1;
  std::string controller;
  std::vector<std::pair<std::string, std::string>> grid;
  std::optional<std::size_t> draw;
  std::vector<std::pair<std::string, std::string>> drawn;
  /// Every setting in the order applied, as `--set KEY=VALUE`, the seed apart.
  std::vector<std::pair<std::string, std::string>> overrides;
  Outcome outcome;
};

/// What a finished simulation measured (wall time apart).
Outcome measure(const scenario::Scenario& scn, const sim::Simulation& sim);

/// The row of a run with its outcome.
Row make_row(const SweepSpec& spec, const RunPlan& run, const LoadedRun& loaded, Outcome outcome);

/// The row as one line of JSON, without the newline.
std::string to_json_line(const Row& row);
/// A line of runs.jsonl back to its row; nullopt when it is not one (a
/// line torn by a kill, or not JSON of a row).
std::optional<Row> parse_json_line(std::string_view line);

/// The value of `key` among a row's grid or drawn settings; empty when it
/// has none (a column of another group's key).
std::string value_of(const std::vector<std::pair<std::string, std::string>>& settings, const std::string& key);

/// runs.csv's header for the spec's grid and draw keys, and a row of it
/// (both with the newline). Columns: index, key, group, world, world_params
/// (NAME=VALUE joined by ';'), seed,
/// controller, a grid.KEY per grid key, draw, a draw.KEY per drawn key,
/// overrides (KEY=VALUE joined by ';'), then the outcome's fields.
std::string csv_header(const std::vector<std::string>& grid_keys, const std::vector<std::string>& draw_keys);
std::string csv_line(const Row& row, const std::vector<std::string>& grid_keys,
                     const std::vector<std::string>& draw_keys);

}  // namespace formation::study

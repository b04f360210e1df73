#pragma once

#include <cstdint>
#include <optional>
#include <vector>

namespace formation::sim {

/// What the simulation measured of one robot.
struct RobotMetrics {
  bool arrived = false;
  std::optional<double> arrival_time_s;  ///< first time within tolerance [s]
  double path_length_m = 0.0;            ///< sum of step chords [m]
  std::int64_t obstacle_collisions = 0;  ///< contacts with obstacles or walls that began
  std::int64_t robot_collisions = 0;     ///< contacts with other robots that began
};

/// How well the followers held their slots: a follower's error is its
/// distance to its slot now (from its reference robot's pose), sampled
/// every step from the formation's settle time on.
struct FormationMetrics {
  double sum_squared_error_m2 = 0.0;
  std::int64_t samples = 0;
  double max_error_m = 0.0;    ///< over followers and steps since the settle time
  double final_error_m = 0.0;  ///< the largest follower error at the last step
  /// The first time the leader had arrived and every follower was within
  /// the leader's goal tolerance of its slot [s]; nullopt: not yet.
  std::optional<double> team_arrival_time_s;
  /// Root mean square over followers and steps since the settle time; 0 before any.
  double rms_error_m() const;
};

/// What the simulation measured of a run, updated after every step.
struct RunMetrics {
  std::vector<RobotMetrics> robots;
  std::size_t arrived_count = 0;
  std::int64_t obstacle_collisions = 0;
  std::int64_t robot_collisions = 0;
  /// Least footprint-to-obstacle-or-wall distance over the run [m];
  /// nullopt where the world has nothing to measure against.
  std::optional<double> min_obstacle_clearance_m;
  /// Least centre distance minus both radii over all pairs [m]; nullopt with one robot.
  std::optional<double> min_robot_separation_m;
  /// Set when a formation runs.
  std::optional<FormationMetrics> formation;
};

}  // namespace formation::sim

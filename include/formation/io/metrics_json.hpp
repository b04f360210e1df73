#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "formation/io/file_error.hpp"
#include "formation/sim/simulation.hpp"

namespace formation::io {

/// What the simulation does not know of a robot.
struct RobotRunInfo {
  /// On real robots, where the robot was reached ("192.168.0.201:10001",
  /// "/dev/ttyUSB0"); empty in simulation.
  std::string address;
  /// The length of its shortest way to the goal (the scenario's
  /// robots[].shortest_path), when known [m].
  std::optional<double> shortest_path_m;
};

/// Where, when and by what a run was made: metrics.json's provenance.
struct RunInfo {
  std::string version;          ///< of the program, e.g. "0.1.0"
  std::string commit;           ///< of the source built, or "unknown"
  std::string backend = "sim";  ///< sim | x80
  int threads = 1;              ///< that sensed and decided
  std::string host;             ///< the machine's hostname
  std::string start_time;       ///< UTC, ISO-8601: "2024-05-01T12:34:56Z"
  std::string run_id;           ///< 16 hex digits, also in the scenario.yaml copy
  /// trajectory.csv's size and CRC-32 (as zlib's); none with --no-trajectory.
  std::optional<std::uint64_t> trajectory_bytes;
  std::uint32_t trajectory_crc32 = 0;
  double wall_time_s = 0.0;  ///< the run's wall-clock time [s]
  /// By robot id; one per robot of the simulation.
  std::vector<RobotRunInfo> robots;
};

/// The text of metrics.json for the run as it stands (with "complete":
/// true, and "stop_reason": "running" while it runs). Precondition:
/// info.robots.size() == sim.robot_count().
std::string metrics_json_text(const sim::Simulation& sim, const std::string& scenario_name, const RunInfo& info);

/// Writes metrics.json for a finished (or stopped) run, with "complete":
/// true: call it after every other file of the run is written. The file is
/// written atomically (AtomicFile): whole under path, or not there; a
/// failure is thrown as FileError naming the path. Precondition:
/// info.robots.size() == sim.robot_count().
void write_metrics_json(const sim::Simulation& sim, const std::string& scenario_name, const RunInfo& info,
                        const std::string& path);

}  // namespace formation::io

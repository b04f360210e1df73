#pragma once

// A run from its scenario to its files: the loop the command line, the
// tests and programs built on the library share. It steps the simulation
// until it is done or asked to stop, records it, and writes the run
// directory: scenario.yaml, trajectory.csv, the pictures asked for and,
// last, metrics.json with "complete": true.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "formation/io/file_error.hpp"
#include "formation/io/metrics_json.hpp"
#include "formation/run/outputs.hpp"
#include "formation/run/progress.hpp"
#include "formation/scenario/scenario.hpp"
#include "formation/sim/simulation.hpp"

namespace formation::run {

/// Runs of up to this many robots record every step by default.
inline constexpr std::size_t kFullTrajectoryRobots = 1000;

/// The steps between trajectory.csv's rows unless asked: every step up to
/// kFullTrajectoryRobots robots, so many more that a step keeps about as
/// many rows as that many robots would above.
int default_record_every(std::size_t robots);

/// What a run writes, and what it is told by whoever runs it.
struct RunSettings {
  /// The run directory: made when absent; what an earlier run wrote there
  /// is removed before anything of this one is written. Empty: the run
  /// writes nothing and records nothing (a sweep's runs, a test's).
  std::filesystem::path out;
  /// The file the scenario was read from, if any: the copy written as
  /// out/scenario.yaml never replaces it (when out is its folder).
  std::filesystem::path scenario_file;
  bool trajectory = true;  ///< write trajectory.csv
  /// trajectory.csv's rows every this many steps; 0: default_record_every.
  int record_every = 0;
  OutputOptions outputs;  ///< the pictures, plots and replay besides
  /// metrics.json's provenance: of the program, and where it ran.
  std::string version = "unknown";
  std::string commit = "unknown";
  std::string backend = "sim";  ///< sim | x80
  /// By robot id, where each real robot was reached; empty in simulation.
  std::vector<std::string> addresses;
  /// Asked before every step; true ends the run there (RunEnd::interrupted),
  /// its outputs written up to then. Empty: the run goes to its end.
  std::function<bool()> stop_requested;
  /// Shows the steps and the drawing of the outputs; null: nothing shown.
  Progress* progress = nullptr;
};

/// How a run ended.
enum class RunEnd {
  done,         ///< its stop rule or max_time
  interrupted,  ///< stop_requested said so; the robots were stopped
  link_lost,    ///< a real robot's link failed; every robot was stopped
};

/// What a run did and wrote.
struct RunResult {
  RunEnd end = RunEnd::done;
  std::string link_error;    ///< with RunEnd::link_lost: what the link reported
  double wall_time_s = 0.0;  ///< the steps' wall-clock time [s]
  std::string run_id;        ///< in every file of the run
  /// The files written: metrics.json first, then trajectory.csv and the
  /// pictures, as paths under RunSettings::out.
  std::vector<std::string> written;
  /// Remarks of the writers (ffmpeg missing, say), for the user.
  std::vector<std::string> notes;
};

/// One run: the directory is prepared when the Runner is made, before the
/// simulation is (so a run that cannot write its files does not reach its
/// robots), and run() then steps the simulation and writes the rest.
class Runner {
 public:
  /// Makes settings.out ready for a run of `scn` and writes its
  /// scenario.yaml (nothing without a directory). Throws io::FileError.
  Runner(const scenario::Scenario& scn, RunSettings settings);

  /// Steps `sim`, made from the same scenario, until it is done or
  /// settings.stop_requested() is true, recording it, then writes the
  /// run's files, metrics.json last. A lost robot link (plant::LinkLost)
  /// ends the run as RunEnd::link_lost with what was measured until then.
  /// Throws io::FileError when a file cannot be written (real robots
  /// stopped first), std::invalid_argument for outputs that would be
  /// absurdly many pictures. Call once.
  RunResult run(sim::Simulation& sim);

  const std::string& run_id() const { return run_id_; }

 private:
  const scenario::Scenario& scn_;
  RunSettings settings_;
  std::string run_id_;
  std::string start_time_;
  bool ran_ = false;
};

/// metrics.json's provenance for `sim`, made from `scn`, as a run with
/// `settings` writes it: the program, the host, now as the start time, the
/// robots' addresses and shortest ways (no run id, no trajectory).
io::RunInfo run_info(const scenario::Scenario& scn, const sim::Simulation& sim, const RunSettings& settings,
                     double wall_time_s);

/// Runs `scn` in simulation into settings.out: a Runner over
/// scenario::make_simulation(scn). Throws io::FileError (and what making the
/// simulation throws).
RunResult run_scenario(const scenario::Scenario& scn, RunSettings settings);

}  // namespace formation::run

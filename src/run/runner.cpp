#include "formation/run/runner.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <ctime>
#include <optional>
#include <system_error>
#include <utility>

#include "formation/io/atomic_file.hpp"
#include "formation/io/metrics_json.hpp"
#include "formation/plant/plant.hpp"
#include "formation/sim/recording.hpp"
#include "io/run_id.hpp"
#include "io/trajectory_writer.hpp"

namespace formation::run {

namespace fs = std::filesystem;

namespace {

// Frames kept for final.* alone; animations, plots and replays keep up to
// Recorder::kMaxEntries.
constexpr std::size_t kStillEntries = 400'000;

// Now in UTC, ISO-8601 to the second: "2024-05-01T12:34:56Z".
std::string utc_now_iso8601() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

}  // namespace

int default_record_every(std::size_t robots) {
  return static_cast<int>(std::max<std::size_t>(1, (robots + kFullTrajectoryRobots - 1) / kFullTrajectoryRobots));
}

Runner::Runner(const scenario::Scenario& scn, RunSettings settings)
    : scn_(scn), settings_(std::move(settings)), run_id_(io::make_run_id()), start_time_(utc_now_iso8601()) {
  const fs::path& out = settings_.out;
  if (out.empty()) return;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw io::FileError(fmt::format("cannot create output directory '{}': {}", out.string(), ec.message()));
  // No mixing of runs: an earlier run's files go before this one writes any.
  remove_earlier_run(out);
  // The run directory is self-contained: `formation render` redraws it.
  // (Never over the scenario file itself, when out is its folder.)
  std::error_code same_ec;
  if (settings_.scenario_file.empty() || !fs::equivalent(settings_.scenario_file, out / "scenario.yaml", same_ec)) {
    io::write_file_atomically(out / "scenario.yaml", io::run_id_line(run_id_) + scn_.effective_yaml);
  }
}

RunResult Runner::run(sim::Simulation& sim) {
  assert(!ran_);
  ran_ = true;
  const fs::path& out = settings_.out;
  RunResult result;
  result.run_id = run_id_;
  const bool writes = !out.empty();
  std::optional<io::TrajectoryWriter> traj;
  if (writes && settings_.trajectory) {
    const int every = settings_.record_every > 0 ? settings_.record_every : default_record_every(sim.robot_count());
    traj.emplace(out / "trajectory.csv", io::TrajectoryOptions{.record_every = every});
  }
  // Frames for the pictures, thinned as the run goes when it grows large;
  // final.* alone needs far fewer than animations, plots and replays.
  const OutputOptions& o = settings_.outputs;
  const bool animated = o.snapshots_every_s > 0.0 || o.video || o.gif || o.plots || o.replay;
  std::optional<sim::Recorder> recorder;
  if (writes) recorder.emplace(sim, animated ? sim::Recorder::kMaxEntries : kStillEntries);

  Progress* progress = settings_.progress;
  const std::size_t with_goal = sim.goal_count();
  if (progress) progress->stage("simulating", "steps");
  const auto start = std::chrono::steady_clock::now();
  try {
    while (!sim.done()) {
      if (settings_.stop_requested && settings_.stop_requested()) {
        result.end = RunEnd::interrupted;
        sim.interrupt();
        break;
      }
      try {
        sim.step();
      } catch (const plant::LinkLost& e) {
        // The robots are stopped; what was measured until then is written.
        result.end = RunEnd::link_lost;
        result.link_error = e.what();
        sim.interrupt(true);
        break;
      }
      // A full disk ends the run now (a FileError), not at max_time.
      if (traj) traj->after_step(sim);
      if (recorder) recorder->after_step(sim);
      if (progress) {
        progress->update([&] {
          const double max_time = sim.config().max_time_s;
          return ProgressState{sim.time(), max_time, sim.tick(),
                               fmt::format("t {:.1f}/{:g} s, arrived {}/{}", sim.time(), max_time,
                                           sim.metrics().arrived_count, with_goal),
                               true};
        });
      }
    }
  } catch (...) {
    // A file that cannot be written (a full disk) ends the run here: real
    // robots are stopped, and that confirmed, before the error goes on.
    sim.interrupt();
    throw;
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!writes) return result;
  recorder->finish(sim);
  if (traj) traj->finish(sim);
  io::RunInfo info = run_info(scn_, sim, settings_, result.wall_time_s);
  info.start_time = start_time_;
  info.run_id = run_id_;
  if (traj) {
    info.trajectory_bytes = traj->bytes();
    info.trajectory_crc32 = traj->crc32();
  }
  result.written = {(out / "metrics.json").string()};
  if (traj) result.written.push_back((out / "trajectory.csv").string());
  write_outputs(sim.world(), recorder->recording(), scn_.name, out, o, result.written, result.notes, progress);
  // Last: "complete": true in it says every other file is written.
  io::write_metrics_json(sim, scn_.name, info, (out / "metrics.json").string());
  return result;
}

io::RunInfo run_info(const scenario::Scenario& scn, const sim::Simulation& sim, const RunSettings& settings,
                     double wall_time_s) {
  io::RunInfo info;
  info.version = settings.version;
  info.commit = settings.commit;
  info.backend = settings.backend;
  info.threads = sim.config().threads;
  info.host = host_name();
  info.start_time = utc_now_iso8601();
  info.wall_time_s = wall_time_s;
  for (std::size_t id = 0; id < sim.robot_count(); ++id) {
    const std::optional<double> shortest = id < scn.robots.size() ? scn.robots[id].shortest_path_m : std::nullopt;
    info.robots.push_back({id < settings.addresses.size() ? settings.addresses[id] : "", shortest});
  }
  return info;
}

RunResult run_scenario(const scenario::Scenario& scn, RunSettings settings) {
  Runner runner(scn, std::move(settings));
  const auto sim = scenario::make_simulation(scn);
  return runner.run(*sim);
}

}  // namespace formation::run

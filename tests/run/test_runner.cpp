#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "formation/plant/plant.hpp"
#include "formation/robot/kinematics.hpp"
#include "formation/run/runner.hpp"
#include "formation/scenario/scenario.hpp"
#include "io/run_id.hpp"
#include "support/files.hpp"

namespace formation::run {
namespace {

namespace fs = std::filesystem;
using ::formation::testing::fresh_dir;
using ::formation::testing::read_file;

// A V of three X80s through the thesis' first formation run: 156 steps.
scenario::Scenario v_of_three() {
  return scenario::load(fs::path(FORMATION_SOURCE_DIR) / "scenarios/thesis/ch9-x80-v.yaml");
}

nlohmann::json metrics_of(const fs::path& dir) { return nlohmann::json::parse(read_file(dir / "metrics.json")); }

bool same_poses(const sim::Simulation& a, const sim::Simulation& b) {
  if (a.robot_count() != b.robot_count()) return false;
  for (std::size_t id = 0; id < a.robot_count(); ++id) {
    const geometry::Pose2& p = a.poses()[id];
    const geometry::Pose2& q = b.poses()[id];
    if (std::memcmp(&p, &q, sizeof p) != 0) return false;
  }
  return true;
}

TEST(Runner, RunsAsTheSimulationSteppedByHandAndWritesTheWholeDirectory) {
  const scenario::Scenario scn = v_of_three();
  const fs::path dir = fresh_dir("runner_whole");
  RunSettings settings;
  settings.out = dir;
  settings.version = "9.9.9";
  Runner runner(scn, settings);
  // scenario.yaml is written as the Runner is made, before any simulation.
  const std::string copy = read_file(dir / "scenario.yaml");
  ASSERT_FALSE(copy.empty());
  EXPECT_EQ(io::parse_run_id_line(copy.substr(0, copy.find('\n'))), runner.run_id());

  const auto sim = scenario::make_simulation(scn);
  const RunResult result = runner.run(*sim);
  const auto by_hand = scenario::make_simulation(scn);
  while (!by_hand->done()) by_hand->step();
  EXPECT_EQ(result.end, RunEnd::done);
  EXPECT_EQ(sim->tick(), by_hand->tick());
  EXPECT_TRUE(same_poses(*sim, *by_hand));
  EXPECT_EQ(sim->stop_reason(), by_hand->stop_reason());

  ASSERT_GE(result.written.size(), 3u);
  EXPECT_EQ(result.written[0], (dir / "metrics.json").string());
  EXPECT_EQ(result.written[1], (dir / "trajectory.csv").string());
  EXPECT_EQ(result.written[2], (dir / "final.png").string());
  for (const std::string& f : result.written) EXPECT_TRUE(fs::exists(f)) << f;
  const nlohmann::json m = metrics_of(dir);
  EXPECT_EQ(m["complete"], true);
  EXPECT_EQ(m["run_id"], runner.run_id());
  EXPECT_EQ(m["stop_reason"], "leader_arrived");
  EXPECT_EQ(m["version"], "9.9.9");
  // A row per robot per step, the final poses too, and a header.
  const std::string traj = read_file(dir / "trajectory.csv");
  EXPECT_EQ(static_cast<std::size_t>(std::count(traj.begin(), traj.end(), '\n')),
            1 + scn.robots.size() * (static_cast<std::size_t>(sim->tick()) + 1));
}

TEST(Runner, AStopRequestEndsTheRunAtThatStepWithEveryOutputWritten) {
  const scenario::Scenario scn = v_of_three();
  const fs::path dir = fresh_dir("runner_stop");
  int asked = 0;
  RunSettings settings;
  settings.out = dir;
  settings.stop_requested = [&asked] { return ++asked > 40; };
  const auto sim = scenario::make_simulation(scn);
  Runner runner(scn, settings);
  const RunResult result = runner.run(*sim);
  EXPECT_EQ(result.end, RunEnd::interrupted);
  EXPECT_EQ(sim->tick(), 40);
  EXPECT_EQ(sim->stop_reason(), sim::StopReason::interrupted);
  const nlohmann::json m = metrics_of(dir);
  EXPECT_EQ(m["complete"], true);
  EXPECT_EQ(m["stop_reason"], "interrupted");
  EXPECT_TRUE(fs::exists(dir / "trajectory.csv"));
  EXPECT_TRUE(fs::exists(dir / "final.png"));
}

TEST(Runner, WritesOnlyWhatItIsAskedForAndClearsAnEarlierRunFirst) {
  const scenario::Scenario scn = v_of_three();
  const fs::path dir = fresh_dir("runner_asked");
  RunSettings settings;
  settings.out = dir;
  ASSERT_EQ(run_scenario(scn, settings).end, RunEnd::done);
  ASSERT_TRUE(fs::exists(dir / "trajectory.csv"));
  settings.trajectory = false;
  settings.outputs.final_picture = false;
  const RunResult second = run_scenario(scn, settings);
  EXPECT_EQ(second.written, std::vector<std::string>{(dir / "metrics.json").string()});
  // The first run's trajectory and picture are gone, not left beside the
  // second run's metrics.
  EXPECT_FALSE(fs::exists(dir / "trajectory.csv"));
  EXPECT_FALSE(fs::exists(dir / "final.png"));
  EXPECT_EQ(metrics_of(dir)["run_id"], second.run_id);
}

// Robots that fail on their third step with an error that is not the
// link's (as a full disk fails the trajectory's writer): the run stops
// them before the error goes on to the caller.
TEST(Runner, AnErrorInTheMiddleOfARunStopsTheRobotsBeforeItIsReported) {
  struct Failing final : plant::Plant {
    int acts = 0;
    int stops = 0;
    void sense(std::size_t, std::span<robot::RangeReading> out, int) override {
      for (robot::RangeReading& r : out) r = {1.0, false};
    }
    void act(std::span<const robot::Twist> commands, double dt, const plant::Motion& motion) override {
      if (++acts == 3) throw io::FileError("cannot write 'somewhere': No space left on device");
      for (std::size_t id = 0; id < commands.size(); ++id) {
        motion.poses[id] = robot::integrate_arc(motion.poses[id], commands[id], dt);
        motion.executed[id] = commands[id];
      }
    }
    void stop() noexcept override { ++stops; }
  };
  const scenario::Scenario scn = v_of_three();
  auto owned = std::make_unique<Failing>();
  Failing& plant = *owned;
  const auto sim = scenario::make_simulation(scn, std::move(owned));
  RunSettings settings;
  settings.out = fresh_dir("runner_failing");
  Runner runner(scn, settings);
  EXPECT_THROW(runner.run(*sim), io::FileError);
  EXPECT_EQ(plant.acts, 3);
  EXPECT_GE(plant.stops, 1) << "the robots were left moving";
  EXPECT_EQ(sim->stop_reason(), sim::StopReason::interrupted);
  EXPECT_FALSE(fs::exists(settings.out / "metrics.json")) << "no run that looks complete";
}

TEST(Runner, ADirectoryThatCannotBeMadeIsAFileErrorNamingIt) {
  const scenario::Scenario scn = v_of_three();
  const fs::path dir = fresh_dir("runner_blocked");
  // A file where the directory's parent should be.
  { std::ofstream(dir / "file") << "x"; }
  RunSettings settings;
  settings.out = dir / "file" / "run";
  try {
    Runner runner(scn, settings);
    FAIL() << "no error";
  } catch (const io::FileError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "file" / "run").string()), std::string::npos) << e.what();
  }
}

TEST(Runner, TrajectoryRowsAreThinnedOnlyAboveAThousandRobots) {
  EXPECT_EQ(default_record_every(1), 1);
  EXPECT_EQ(default_record_every(kFullTrajectoryRobots), 1);
  EXPECT_EQ(default_record_every(kFullTrajectoryRobots + 1), 2);
  EXPECT_EQ(default_record_every(100'000), 100);
}

}  // namespace
}  // namespace formation::run

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "formation/control/leader_follower.hpp"
#include "formation/io/metrics_json.hpp"
#include "support/constant_controller.hpp"
#include "support/thrown.hpp"

namespace formation::io {
namespace {

namespace fs = std::filesystem;

// Two robots stepping once in an open world, its metrics.json read back.
nlohmann::json written(const RunInfo& info) {
  std::vector<sim::RobotSetup> robots;
  for (const char* name : {"a", "b"}) {
    sim::RobotSetup r;
    r.name = name;
    r.pose = {{name[0] == 'a' ? 0.0 : 2.0, 0.0}, 0.0};
    // One with limits of its own (a prescribed motion's |v|, |omega|), one
    // without (the drive's are reported).
    if (name[0] == 'a') {
      r.controller = std::make_unique<control::PrescribedMotion>(0.4, -0.5);
    } else {
      r.controller = std::make_unique<::formation::testing::Constant>(0.2, 0.1);
    }
    robots.push_back(std::move(r));
  }
  sim::SimConfig cfg;
  cfg.stop = sim::StopCondition::max_time;
  cfg.max_time_s = 1.0;
  sim::Simulation sim(world::World{}, std::move(robots), cfg);
  sim.step();
  const fs::path path = fs::path(::testing::TempDir()) / "formation_test_metrics.json";
  write_metrics_json(sim, "test/two", info, path.string());
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

RunInfo info_for_two() {
  RunInfo info;
  info.version = "9.8.7";
  info.commit = "0123456789ab-dirty";
  info.threads = 3;
  info.host = "bench-host";
  info.start_time = "2024-05-01T12:34:56Z";
  info.wall_time_s = 0.5;
  info.run_id = "0123456789abcdef";
  info.robots = {{""}, {""}};
  return info;
}

TEST(MetricsJson, RecordsProvenanceAndTheControllersLimitsBesideTheDrives) {
  const nlohmann::json m = written(info_for_two());
  EXPECT_EQ(m["version"], "9.8.7");
  EXPECT_EQ(m["commit"], "0123456789ab-dirty");
  EXPECT_EQ(m["backend"], "sim");
  EXPECT_EQ(m["threads"], 3);
  EXPECT_EQ(m["host"], "bench-host");
  EXPECT_EQ(m["start_time"], "2024-05-01T12:34:56Z");
  EXPECT_EQ(m["wall_time"], 0.5);
  EXPECT_EQ(m["run_id"], "0123456789abcdef");
  EXPECT_EQ(m["complete"], true);
  EXPECT_FALSE(m.contains("addresses"));
  ASSERT_EQ(m["robots"].size(), 2u);
  EXPECT_EQ(m["robots"][0]["v_max"], 0.4);
  EXPECT_EQ(m["robots"][0]["omega_max"], 0.5);
  const robot::RobotModel x80 = robot::x80();
  EXPECT_EQ(m["robots"][1]["v_max"], x80.v_max_mps);
  EXPECT_EQ(m["robots"][1]["omega_max"], x80.omega_max_radps);
  for (const auto& r : m["robots"]) {
    EXPECT_EQ(r["drive_v_max"], x80.v_max_mps);
    EXPECT_EQ(r["drive_omega_max"], x80.omega_max_radps);
    EXPECT_FALSE(r.contains("address"));
  }
}

TEST(MetricsJson, RealRobotsRecordWhereEachWasReached) {
  RunInfo info = info_for_two();
  info.backend = "x80";
  info.robots[0].address = "127.0.0.1:10001";
  info.robots[1].address = "/dev/ttyUSB0";
  const nlohmann::json m = written(info);
  EXPECT_EQ(m["backend"], "x80");
  EXPECT_EQ(m["robots"][0]["address"], "127.0.0.1:10001");
  EXPECT_EQ(m["robots"][1]["address"], "/dev/ttyUSB0");
  EXPECT_EQ(m["addresses"], nlohmann::json::array({"127.0.0.1:10001", "/dev/ttyUSB0"}));
}

TEST(MetricsJson, ThePathIsMeasuredAgainstTheShortestWayWhenKnown) {
  RunInfo info = info_for_two();
  info.robots[0].shortest_path_m = 0.02;
  const nlohmann::json m = written(info);
  const nlohmann::json& a = m["robots"][0];
  EXPECT_EQ(a["shortest_path"], 0.02);
  ASSERT_TRUE(a["path_ratio"].is_number());
  EXPECT_DOUBLE_EQ(a["path_ratio"].get<double>(), a["path_length"].get<double>() / 0.02);
  EXPECT_GT(a["path_length"].get<double>(), 0.0);
  // Unknown: both null, and every other key as before.
  EXPECT_TRUE(m["robots"][1]["shortest_path"].is_null());
  EXPECT_TRUE(m["robots"][1]["path_ratio"].is_null());
  // A shortest way of 0 (it starts at its goal): no ratio.
  info.robots[1].shortest_path_m = 0.0;
  const nlohmann::json z = written(info);
  EXPECT_EQ(z["robots"][1]["shortest_path"], 0.0);
  EXPECT_TRUE(z["robots"][1]["path_ratio"].is_null());
}

TEST(MetricsJson, AWriteErrorIsReportedAndLeavesNoFile) {
  std::vector<sim::RobotSetup> robots(1);
  robots[0].name = "a";
  robots[0].controller = std::make_unique<::formation::testing::Constant>(0.2, 0.1);
  sim::Simulation sim(world::World{}, std::move(robots), sim::SimConfig{});
  RunInfo info = info_for_two();
  info.robots.resize(1);
  const fs::path path = fs::path(::testing::TempDir()) / "formation_no_such_dir" / "metrics.json";
  const std::string err =
      ::formation::testing::thrown<FileError>([&] { write_metrics_json(sim, "test/one", info, path.string()); });
  EXPECT_NE(err.find(path.string()), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(path));
}

}  // namespace
}  // namespace formation::io

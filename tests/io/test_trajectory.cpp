#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/run_id.hpp"
#include "io/trajectory_reader.hpp"
#include "io/trajectory_writer.hpp"
#include "support/constant_controller.hpp"
#include "support/files.hpp"
#include "support/thrown.hpp"

namespace formation::io {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) { return ::formation::testing::fresh_dir("trajectory_" + name); }
using ::formation::testing::read_file;
using ::formation::testing::thrown;

std::size_t count_lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// Two robots driving at constant twists for a few steps.
sim::Simulation two_robots() {
  std::vector<sim::RobotSetup> robots;
  for (const char* name : {"a", "b"}) {
    sim::RobotSetup r;
    r.name = name;
    r.pose = {{name[0] == 'a' ? 0.0 : 2.0, 0.0}, 0.0};
    r.controller = std::make_unique<::formation::testing::Constant>(0.2, 0.1);
    robots.push_back(std::move(r));
  }
  sim::SimConfig cfg;
  cfg.stop = sim::StopCondition::max_time;
  cfg.max_time_s = 1.0;
  cfg.dt_s = 0.1;
  return sim::Simulation(world::World{}, std::move(robots), cfg);
}

// Whole rows at every flush: what a run killed at any moment leaves.
TEST(TrajectoryWriter, StreamsWholeRowsToThePartialFileAndRenamesItAtTheEnd) {
  const fs::path dir = fresh_dir("stream");
  const fs::path path = dir / "trajectory.csv";
  sim::Simulation sim = two_robots();
  TrajectoryWriter writer(path, {.record_every = 1, .flush_every = {}});
  while (!sim.done()) {
    sim.step();
    writer.after_step(sim);
    const std::string partial = read_file(partial_path(path));
    ASSERT_FALSE(partial.empty());
    EXPECT_EQ(partial.back(), '\n') << "ends at a row's end";
    EXPECT_EQ(count_lines(partial), 1 + 2 * static_cast<std::size_t>(sim.tick())) << "header, every row";
    EXPECT_FALSE(fs::exists(path)) << "not under its name before the run ends";
  }
  writer.finish(sim);
  EXPECT_FALSE(fs::exists(partial_path(path)));
  const std::string text = read_file(path);
  EXPECT_TRUE(text.starts_with("t,robot,x,y,theta,v,omega\n")) << "the header first, as the contract has it";
  // What metrics.json names it by: the size and CRC-32 of what was written.
  EXPECT_EQ(writer.bytes(), text.size());
  EXPECT_EQ(writer.crc32(), crc32(text));

  sim::Simulation again = two_robots();
  sim::Recorder recorder(again);
  sim::Recording rec = recorder.take();
  read_trajectory(path.string(), rec);
  EXPECT_EQ(rec.frame_count(), 11u);
}

TEST(TrajectoryWriter, AFullDiskIsAnErrorAndLeavesNoTrajectory) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  const fs::path dir = fresh_dir("full");
  const fs::path path = dir / "trajectory.csv";
  fs::create_symlink("/dev/full", dir / "rows");
  sim::Simulation sim = two_robots();
  {
    TrajectoryWriter writer(path, {.partial = dir / "rows", .flush_every = {}});
    sim.step();
    const std::string err = thrown<FileError>([&] { writer.after_step(sim); });
    EXPECT_NE(err.find("No space left on device"), std::string::npos) << err;
    EXPECT_EQ(thrown<FileError>([&] { writer.finish(sim); }), err);
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::exists("/dev/full"));
}

TEST(TrajectoryReader, NamesTheLineOfABadHeaderAfterTheRunId) {
  const fs::path path = fresh_dir("header") / "trajectory.csv";
  std::ofstream(path) << "# run_id: 00000000000000ab\nt,robot,x,y,yaw\n";
  sim::Simulation sim = two_robots();
  sim::Recorder recorder(sim);
  sim::Recording rec = recorder.take();
  const std::string err = thrown<FileError>([&] { read_trajectory(path.string(), rec); });
  EXPECT_NE(err.find("trajectory.csv:2: expected the header"), std::string::npos) << err;
}

// A directory whose files carry two run ids, or whose metrics.json does not
// say the run is complete, is named as such.
TEST(RunId, Crc32IsZlibs) {
  // The check value of CRC-32 (IEEE): "123456789" -> 0xCBF43926, as zlib.crc32.
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);
  EXPECT_EQ(crc32("56789", crc32("1234")), 0xCBF43926u) << "continued over pieces";
  EXPECT_EQ(crc32(""), 0u);
  EXPECT_EQ(crc32_text(0xCBF43926u), "0xcbf43926");
}

// What check_one_complete_run says of a directory it must refuse.
std::string incomplete(const fs::path& dir) {
  return thrown<FileError>([&] { check_one_complete_run(dir); });
}

TEST(RunId, ACompleteRunIsOneRunAndAnythingElseIsNamed) {
  const fs::path dir = fresh_dir("one_run");
  const std::string id = make_run_id();
  EXPECT_EQ(id.size(), 16u);
  EXPECT_NE(id, make_run_id());
  const auto write = [&](const char* name, const std::string& text) { std::ofstream(dir / name) << text; };
  const std::string trajectory = "t,robot,x,y,theta,v,omega\n0,0,0,0,0,0,0\n";
  const auto metrics = [&](bool complete, const std::string& rows) {
    return nlohmann::json{{"run_id", id},
                          {"complete", complete},
                          {"trajectory_bytes", rows.size()},
                          {"trajectory_crc32", crc32_text(crc32(rows))}}
        .dump();
  };
  write("scenario.yaml", run_id_line(id) + "name: x\n");
  write("trajectory.csv", trajectory);
  EXPECT_NE(incomplete(dir).find("there is no"), std::string::npos);
  write("metrics.json", metrics(false, trajectory));
  EXPECT_NE(incomplete(dir).find("does not say \"complete\": true"), std::string::npos);
  write("metrics.json", metrics(true, trajectory));
  EXPECT_NO_THROW(check_one_complete_run(dir));

  // Another run's trajectory: one digit differs.
  write("trajectory.csv", "t,robot,x,y,theta,v,omega\n0,0,1,0,0,0,0\n");
  std::string err = incomplete(dir);
  EXPECT_NE(err.find("mixes runs"), std::string::npos) << err;
  EXPECT_NE(err.find((dir / "trajectory.csv").string() + " is not the trajectory " + (dir / "metrics.json").string() +
                     " of run " + id),
            std::string::npos)
      << err;
  // A run with --no-trajectory names none; one lying there is another run's.
  write("metrics.json", nlohmann::json{{"run_id", id}, {"complete", true}}.dump());
  err = incomplete(dir);
  EXPECT_NE(err.find("names no trajectory"), std::string::npos) << err;
  fs::remove(dir / "trajectory.csv");
  EXPECT_NO_THROW(check_one_complete_run(dir));
  write("metrics.json", metrics(true, trajectory));
  err = incomplete(dir);
  EXPECT_NE(err.find("names a trajectory but"), std::string::npos) << err;

  write("trajectory.csv", trajectory);
  write("scenario.yaml", run_id_line("00000000deadbeef") + "name: x\n");
  err = incomplete(dir);
  EXPECT_NE(err.find((dir / "scenario.yaml").string() + " of run 00000000deadbeef"), std::string::npos) << err;
  // A scenario file run with --out its own folder carries no id of its own.
  write("scenario.yaml", "name: x\n");
  EXPECT_NO_THROW(check_one_complete_run(dir));
}

}  // namespace
}  // namespace formation::io

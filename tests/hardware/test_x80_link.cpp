// The host's X80 driver against the emulator over loopback UDP: set-up,
// feedback, odometry, driving, the watchdog, and a lossy link.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>

#include "emulator/x80_board.hpp"
#include "formation/emulator/x80_emulator.hpp"
#include "formation/hardware/x80_robot.hpp"
#include "support/running_emulator.hpp"
#include "support/thrown.hpp"

namespace formation::hardware {
namespace {

using namespace std::chrono_literals;
using geometry::Pose2;
// The emulated robots these tests drive the driver against.
using namespace ::formation::emulator;

// A 10 m square room.
std::shared_ptr<const world::World> room() {
  return std::make_shared<const world::World>(std::vector<geometry::Polygon>{}, std::vector<geometry::Circle>{},
                                              geometry::Rect{{-5.0, -5.0}, {5.0, 5.0}}, std::nullopt);
}

using Running = ::formation::testing::RunningEmulator;

EmulatorConfig one_robot(const Pose2& start, FaultOptions faults = {}) {
  EmulatorConfig c;
  c.port = 0;
  c.world = room();
  c.robots = {{"x80", start}};
  c.faults = faults;
  return c;
}

// Polls until ready or the deadline.
bool wait_ready(X80Robot& robot, std::chrono::milliseconds within) {
  const auto end = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < end) {
    robot.poll(10ms);
    if (robot.ready()) return true;
  }
  return false;
}

void drive_for(X80Robot& robot, double v, double omega, std::chrono::milliseconds how_long) {
  const auto end = std::chrono::steady_clock::now() + how_long;
  while (std::chrono::steady_clock::now() < end) {
    robot.drive(v, omega);
    robot.poll(20ms);
  }
}

TEST(X80Link, ReadsTheSensorsAndFollowsTheRobotByOdometry) {
  // Facing the east wall from 1.5 m.
  const Pose2 start{{3.5, 0.0}, 0.0};
  Running emu(one_robot(start));
  X80Robot robot(open_udp("127.0.0.1", emu->port(0)), start);
  robot.start();
  ASSERT_TRUE(wait_ready(robot, 2000ms));
  // The front sonar, 0.19 m ahead of the centre: 1.31 m to the wall.
  EXPECT_TRUE(robot.readings()[1].hit);
  EXPECT_NEAR(robot.readings()[1].range_m, 1.31, 0.011);
  // The back one sees the west wall 8.32 m off: nothing within 2.55 m.
  EXPECT_FALSE(robot.readings()[4].hit);
  // Infrared sensors reach 0.8 m: nothing.
  for (std::size_t k = 6; k < 13; ++k) EXPECT_FALSE(robot.readings()[k].hit) << k;
  EXPECT_EQ(robot.pose().position.x, 3.5);

  // Forward at 0.2 m/s for about a second, then stop.
  drive_for(robot, 0.2, 0.0, 1000ms);
  robot.stop();
  for (int i = 0; i < 20; ++i) robot.poll(10ms);
  const Emulator::Snapshot truth = emu->snapshot(0);
  EXPECT_EQ(truth.wheels.left_mps, 0.0);
  EXPECT_EQ(truth.wheels.right_mps, 0.0);
  const double moved = truth.pose.position.x - 3.5;
  EXPECT_GT(moved, 0.1);
  EXPECT_LT(moved, 0.4);
  // Odometry from the counted ticks: within a tick or two of the truth.
  EXPECT_NEAR(robot.pose().position.x, truth.pose.position.x, 0.003);
  EXPECT_NEAR(robot.pose().position.y, truth.pose.position.y, 0.003);
  EXPECT_NEAR(robot.readings()[1].range_m, 1.31 - moved, 0.02);
  EXPECT_EQ(robot.link_stats().bad_crc, 0u);
  EXPECT_FALSE(robot.lost());
}

TEST(X80Link, TurnsBothWaysAsCommanded) {
  const Pose2 start{{0.0, 0.0}, 0.0};
  Running emu(one_robot(start));
  X80Robot robot(open_udp("127.0.0.1", emu->port(0)), start);
  robot.start();
  ASSERT_TRUE(wait_ready(robot, 2000ms));
  drive_for(robot, 0.0, 1.0, 500ms);
  robot.stop();
  for (int i = 0; i < 20; ++i) robot.poll(10ms);
  const double left_turn = emu->snapshot(0).pose.theta;
  EXPECT_GT(left_turn, 0.3);
  EXPECT_NEAR(robot.pose().theta, left_turn, 0.02);
  drive_for(robot, 0.0, -1.0, 500ms);
  robot.stop();
  for (int i = 0; i < 20; ++i) robot.poll(10ms);
  EXPECT_LT(emu->snapshot(0).pose.theta, left_turn - 0.3);
  EXPECT_NEAR(robot.pose().theta, emu->snapshot(0).pose.theta, 0.02);
}

TEST(X80Link, TheBoardsWatchdogStopsARobotWhoseHostFellSilent) {
  const Pose2 start{{0.0, 0.0}, 0.0};
  EmulatorConfig c = one_robot(start);
  c.board.watchdog_s = 0.3;
  Running emu(std::move(c));
  // A bare link: wheels set going, then nothing more, as from a host that died.
  auto link = open_udp("127.0.0.1", emu->port(0));
  for (const x80::Frame& f : x80::drive(0.3, 0.0)) link->send(x80::encode_frame(f));
  std::this_thread::sleep_for(100ms);
  EXPECT_GT(emu->snapshot(0).wheels.left_mps, 0.2);
  std::this_thread::sleep_for(400ms);
  const Emulator::Snapshot s = emu->snapshot(0);
  EXPECT_EQ(s.wheels.left_mps, 0.0);
  EXPECT_EQ(s.wheels.right_mps, 0.0);
  EXPECT_EQ(s.board.watchdog_trips, 1u);
}

TEST(X80Link, DrivesThroughTenPercentLossAndSomeCorruption) {
  const Pose2 start{{-2.0, 0.0}, 0.0};
  FaultOptions faults;
  faults.loss = 0.1;
  faults.corrupt = 0.02;
  faults.duplicate = 0.02;
  faults.reorder = 0.02;
  faults.seed = 11;
  Running emu(one_robot(start, faults));
  X80Robot robot(open_udp("127.0.0.1", emu->port(0)), start);
  robot.start();
  // Set-up messages may be lost: the feedback request is repeated until it takes.
  const auto end = std::chrono::steady_clock::now() + 3000ms;
  while (!robot.ready() && std::chrono::steady_clock::now() < end) {
    robot.start();
    for (int i = 0; i < 10 && !robot.ready(); ++i) robot.poll(10ms);
  }
  ASSERT_TRUE(robot.ready());
  drive_for(robot, 0.3, 0.0, 1000ms);
  robot.stop();
  for (int i = 0; i < 30; ++i) {
    robot.stop();
    robot.poll(10ms);
  }
  const Emulator::Snapshot truth = emu->snapshot(0);
  EXPECT_EQ(truth.wheels.left_mps, 0.0);
  EXPECT_GT(truth.pose.position.x + 2.0, 0.15);
  // The encoders' counts are absolute: a lost packet costs no travel.
  EXPECT_NEAR(robot.pose().position.x, truth.pose.position.x, 0.005);
  EXPECT_GT(truth.link.bad_crc + truth.link.bad_end + truth.link.truncated, 0u);
}

// A board on the far side of a pseudo-terminal: the serial link's test.
class PtyBoard {
 public:
  explicit PtyBoard(const Pose2& start) : board_(room(), start) {
    master_ = FileDescriptor(::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC));
    if (!master_.valid() || ::grantpt(master_.get()) != 0 || ::unlockpt(master_.get()) != 0)
      throw LinkError("no pseudo-terminal");
    slave_ = ::ptsname(master_.get());
    thread_ = std::thread([this] { serve(); });
  }
  ~PtyBoard() {
    stop_ = true;
    thread_.join();
  }
  const std::string& device() const { return slave_; }
  Pose2 pose() {
    const std::lock_guard lock(mutex_);
    return board_.pose();
  }

 private:
  void serve() {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<x80::Frame> out;
    while (!stop_) {
      pollfd p{master_.get(), POLLIN, 0};
      if (::poll(&p, 1, 2) > 0) {
        std::array<std::uint8_t, 512> buf{};
        const ssize_t n = ::read(master_.get(), buf.data(), buf.size());
        if (n > 0) decoder_.push(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)));
      }
      const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const std::lock_guard lock(mutex_);
      out.clear();
      while (auto f = decoder_.next()) board_.receive(*f, now, out);
      board_.advance(now, out);
      for (const x80::Frame& f : out) {
        const auto bytes = x80::encode_frame(f);
        if (::write(master_.get(), bytes.data(), bytes.size()) < 0) return;
      }
    }
  }

  X80Board board_;
  FileDescriptor master_;
  std::string slave_;
  x80::StreamDecoder decoder_;
  std::mutex mutex_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(X80Link, DrivesOverASerialLine) {
  const Pose2 start{{0.0, 0.0}, 0.0};
  PtyBoard board(start);
  X80Robot robot(open_serial(board.device()), start);
  robot.start();
  ASSERT_TRUE(wait_ready(robot, 2000ms));
  drive_for(robot, 0.2, 0.0, 600ms);
  robot.stop();
  for (int i = 0; i < 20; ++i) robot.poll(10ms);
  const Pose2 truth = board.pose();
  EXPECT_GT(truth.position.x, 0.05);
  EXPECT_NEAR(robot.pose().position.x, truth.position.x, 0.003);
  EXPECT_EQ(robot.link_stats().bad_crc, 0u);
}

TEST(LinkAddress, ParsesHostPortsAndDevices) {
  auto a = parse_link_address("192.168.0.205:10002");
  EXPECT_EQ(a.kind, LinkAddress::Kind::udp);
  EXPECT_EQ(a.host, "192.168.0.205");
  EXPECT_EQ(a.port, 10002);
  a = parse_link_address("robot1");
  EXPECT_EQ(a.port, kX80DefaultPort);
  a = parse_link_address("/dev/ttyUSB0");
  EXPECT_EQ(a.kind, LinkAddress::Kind::serial);
  const auto refusal = [](const std::string& text) {
    return ::formation::testing::thrown<AddressError>([&] { parse_link_address(text); });
  };
  EXPECT_NE(refusal("host:0").find("bad port"), std::string::npos);
  EXPECT_NE(refusal("host:70000").find("bad port"), std::string::npos);
  EXPECT_NE(refusal(":10001").find("no host"), std::string::npos);
  EXPECT_NE(refusal("").find("empty"), std::string::npos);
}

}  // namespace
}  // namespace formation::hardware

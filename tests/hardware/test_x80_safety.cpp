// What keeps a real robot safe: a robot's path must be a serial device,
// a link that never runs dry cannot hold the host, feedback that cannot be
// true is a fault, a stop is confirmed from the encoders, and the emulator
// answers one host only.

#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <thread>

#include "formation/emulator/x80_emulator.hpp"
#include "formation/hardware/teleop.hpp"
#include "formation/hardware/x80_plant.hpp"
#include "formation/hardware/x80_robot.hpp"
#include "support/files.hpp"
#include "support/running_emulator.hpp"

namespace formation::hardware {
namespace {

using namespace std::chrono_literals;
using geometry::Pose2;
// The emulated robots these tests drive the driver against.
using namespace ::formation::emulator;
namespace fs = std::filesystem;

// A link the test writes the robot's side of: datagrams queued by hand,
// frames sent kept.
class ScriptedLink final : public Transport {
 public:
  void send(std::span<const std::uint8_t> bytes) override { sent.emplace_back(bytes.begin(), bytes.end()); }
  bool receive(x80::StreamDecoder& into, std::chrono::milliseconds) override {
    if (queued.empty()) return false;
    into.push(queued.front(), true);
    queued.pop_front();
    return true;
  }
  const std::string& describe() const override { return name_; }

  std::deque<std::vector<std::uint8_t>> queued;
  std::vector<std::vector<std::uint8_t>> sent;

 private:
  std::string name_ = "scripted";
};

x80::MotorFeedback motor(std::uint16_t left, std::uint16_t right, std::uint16_t speed = 0) {
  x80::MotorFeedback m;
  m.encoder_pulse = {left, right};
  m.encoder_speed = {speed, speed};
  return m;
}

// A robot on a scripted link, made ready by one packet of each stream.
struct Scripted {
  explicit Scripted(X80RobotOptions options = {}, std::uint16_t count = 1000) {
    auto owned = std::make_unique<ScriptedLink>();
    link = owned.get();
    robot = std::make_unique<X80Robot>(std::move(owned), Pose2{{0.0, 0.0}, 0.0}, options);
    robot->start();
    feed(motor(count, count));
    feed(x80::SensorFeedback{});
    feed(x80::CustomFeedback{});
  }
  template <class Packet>
  void feed(const Packet& p) {
    link->queued.push_back(x80::encode_frame(x80::encode_feedback(p)));
    robot->poll(0ms);
  }
  ScriptedLink* link = nullptr;
  std::unique_ptr<X80Robot> robot;
};

TEST(FeedbackChecks, AnEncoderStepNoWheelCouldMakeIsAFaultAndIsNotTaken) {
  Scripted s;
  ASSERT_TRUE(s.robot->ready());
  EXPECT_FALSE(s.robot->fault());
  // 4000 ticks (8.5 m of a 0.17 m wheel) at once: a replay from long ago.
  s.feed(motor(5000, 1000));
  ASSERT_TRUE(s.robot->fault());
  EXPECT_NE(s.robot->fault()->find("encoder 1 stepped 4000 ticks"), std::string::npos) << *s.robot->fault();
  EXPECT_EQ(s.robot->pose().position.x, 0.0);
}

TEST(FeedbackChecks, StepsAWheelCanMakeAreTakenAcrossTheWrap) {
  Scripted s({}, 32716);
  std::this_thread::sleep_for(100ms);
  // 100 ticks in 0.1 s is 0.67 m/s, within the X80's 1 m/s; the left
  // counter wraps past 32766 to 49, the right one counts down.
  s.feed(motor(49, 32616, 1000));
  EXPECT_FALSE(s.robot->fault()) << *s.robot->fault();
  EXPECT_NEAR(s.robot->pose().position.x, 100 * x80::kMetresPerTick, 1e-9);
}

TEST(FeedbackChecks, TheSamePacketAgainAndAgainWhileTheWheelsTurnIsAReplay) {
  Scripted s;
  // A wheel at 400 ticks/s moves 20 ticks between two packets 50 ms apart.
  for (int i = 0; i < 6 && !s.robot->fault(); ++i) {
    std::this_thread::sleep_for(50ms);
    s.feed(motor(1000, 1000, 400));
  }
  ASSERT_TRUE(s.robot->fault());
  EXPECT_NE(s.robot->fault()->find("same motor packet came 4 times"), std::string::npos) << *s.robot->fault();
}

TEST(FeedbackChecks, AStandingRobotAndAOnceDuplicatedPacketAreNoFault) {
  Scripted s;
  for (int i = 0; i < 10; ++i) {
    std::this_thread::sleep_for(20ms);
    s.feed(motor(1000, 1000));  // standing: the same packet, rightly
  }
  std::this_thread::sleep_for(50ms);
  s.feed(motor(1020, 980, 400));
  s.feed(motor(1020, 980, 400));  // a link that duplicates
  std::this_thread::sleep_for(50ms);
  s.feed(motor(1040, 960, 400));
  EXPECT_FALSE(s.robot->fault()) << *s.robot->fault();
}

TEST(FeedbackChecks, EncodersThatStandWhileTheWheelsAreToldToTurnAreAFault) {
  X80RobotOptions o;
  o.frozen_timeout_s = 0.3;
  Scripted s(o);
  s.robot->drive(0.3, 0.0);
  for (int i = 0; i < 20 && !s.robot->fault(); ++i) {
    std::this_thread::sleep_for(50ms);
    s.feed(motor(1000, 1000));
    s.robot->drive(0.3, 0.0);
  }
  ASSERT_TRUE(s.robot->fault());
  EXPECT_NE(s.robot->fault()->find("have not moved"), std::string::npos) << *s.robot->fault();
}

TEST(FeedbackChecks, AStreamThatFallsSilentWhileTheOthersTalkIsALinkLost) {
  X80RobotOptions o;
  o.link_timeout_s = 0.2;
  Scripted s(o);
  for (int i = 0; i < 8; ++i) {
    std::this_thread::sleep_for(50ms);
    s.feed(motor(1000, 1000));
    s.feed(x80::SensorFeedback{});
  }
  EXPECT_TRUE(s.robot->lost());
  EXPECT_STREQ(s.robot->stalest_stream(), "custom (infrared)");
}

TEST(StopConfirmation, ComesFromAStillPacketAfterTheStopAndIsUndoneByDriving) {
  Scripted s;
  s.robot->drive(0.3, 0.0);
  s.robot->stop();
  EXPECT_FALSE(s.robot->stop_confirmed());
  s.feed(motor(1010, 990, 0));  // sent before the board stopped: the counts moved
  EXPECT_FALSE(s.robot->stop_confirmed());
  s.feed(motor(1010, 990, 0));
  EXPECT_TRUE(s.robot->stop_confirmed());
  s.robot->drive(0.3, 0.0);
  EXPECT_FALSE(s.robot->stop_confirmed());
}

TEST(StopConfirmation, ARobotThatKeepsMovingIsNamedAfterTheTries) {
  Scripted s;
  s.robot->drive(0.3, 0.0);
  std::vector<X80Robot*> robots{s.robot.get()};
  std::vector<std::string> names{"solo"};
  // No feedback comes back: no stop is confirmed.
  s.link->sent.clear();
  const std::string why = stop_and_confirm(robots, names);
  EXPECT_NE(why.find("solo did not report standing still"), std::string::npos) << why;
  std::size_t stops = 0;
  for (const auto& bytes : s.link->sent) {
    const auto f = x80::decode_frame(bytes);
    if (f && f->id == static_cast<std::uint8_t>(x80::MessageId::suspend_resume)) ++stops;
  }
  EXPECT_EQ(stops, static_cast<std::size_t>(kStopTries));
}

// --- the serial path ----------------------------------------------------

std::string address_error(const std::string& path) {
  try {
    open_serial(path);
  } catch (const AddressError& e) {
    return e.what();
  }
  return "";
}

TEST(SerialPath, AnythingButATerminalIsRefusedAndNotWritten) {
  const fs::path dir = ::formation::testing::fresh_dir("serial_path");
  const fs::path file = dir / "scenario.yaml";
  std::ofstream(file) << "name: precious\n";
  EXPECT_NE(address_error(file).find("is a regular file, not a serial device"), std::string::npos);
  EXPECT_EQ(fs::file_size(file), 15u);
  const fs::path fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(address_error(fifo).find("is a FIFO"), std::string::npos);
  EXPECT_NE(address_error(dir).find("is a directory"), std::string::npos);
  EXPECT_NE(address_error("/dev/zero").find("not a terminal"), std::string::npos);
  EXPECT_NE(address_error("/dev/null").find("not a terminal"), std::string::npos);
  EXPECT_NE(address_error((dir / "missing").string()).find("No such file"), std::string::npos);
}

TEST(SerialPath, APseudoTerminalIsOneAndAFloodOnItDoesNotHoldTheHost) {
  FileDescriptor master(::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC | O_NONBLOCK));
  ASSERT_TRUE(master.valid());
  ASSERT_EQ(::grantpt(master.get()), 0);
  ASSERT_EQ(::unlockpt(master.get()), 0);
  const std::string slave = ::ptsname(master.get());
  std::atomic<bool> stop{false};
  // Garbage as fast as the terminal takes it, for as long as the test runs.
  std::thread flood([&] {
    std::vector<std::uint8_t> junk(4096, 0x5e);
    while (!stop) {
      if (::write(master.get(), junk.data(), junk.size()) < 0) std::this_thread::sleep_for(1ms);
    }
  });
  {
    X80Robot robot(open_serial(slave), Pose2{{0.0, 0.0}, 0.0});
    robot.start();
    // Each poll returns though bytes never stop coming.
    for (int i = 0; i < 50; ++i) robot.poll(1ms);
    EXPECT_FALSE(robot.ready());
    EXPECT_GT(robot.link_stats().dropped_bytes, 0u);
  }
  stop = true;
  flood.join();
}

// --- the emulator answers its host only ---------------------------------

std::shared_ptr<const world::World> open_floor() {
  return std::make_shared<const world::World>(std::vector<geometry::Polygon>{}, std::vector<geometry::Circle>{},
                                              std::nullopt, std::nullopt);
}

using Running = ::formation::testing::RunningEmulator;

// A bare UDP socket on loopback: the hijacker.
class Peer {
 public:
  explicit Peer(std::uint16_t port) : fd_(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_.get(), reinterpret_cast<sockaddr*>(&to), sizeof to) != 0) throw std::runtime_error("connect");
  }
  void send(const x80::Frame& f) {
    const auto bytes = x80::encode_frame(f);
    (void)::send(fd_.get(), bytes.data(), bytes.size(), 0);
  }
  // Datagrams received within the time.
  int replies(std::chrono::milliseconds within) {
    int n = 0;
    const auto end = std::chrono::steady_clock::now() + within;
    std::array<std::uint8_t, 2048> buf{};
    while (std::chrono::steady_clock::now() < end) {
      if (::recv(fd_.get(), buf.data(), buf.size(), MSG_DONTWAIT) > 0) ++n;
      std::this_thread::sleep_for(2ms);
    }
    return n;
  }

 private:
  FileDescriptor fd_;
};

TEST(EmulatorPeer, AHijackingLocalPeerGetsNoRepliesWhileTheHostTalks) {
  EmulatorConfig c;
  c.port = 0;
  c.world = open_floor();
  c.robots = {{"x80", {{0.0, 0.0}, 0.0}}};
  c.peer_timeout_s = 0.3;
  Running emu(std::move(c));
  X80Robot host(open_udp("127.0.0.1", emu->port(0)), Pose2{{0.0, 0.0}, 0.0});
  host.start();
  const auto end = std::chrono::steady_clock::now() + 2000ms;
  while (!host.ready() && std::chrono::steady_clock::now() < end) host.poll(10ms);
  ASSERT_TRUE(host.ready());

  Peer thief(emu->port(0));
  thief.send(x80::request_feedback(x80::Feedback::all, true));
  thief.send(x80::keep_alive());
  thief.send(x80::drive(1.0, 0.0)[0]);
  // The host keeps its robot: polled, it keeps getting feedback; the thief gets nothing.
  std::atomic<bool> polling{true};
  std::thread keep([&] {
    while (polling) host.poll(5ms);
  });
  const int stolen = thief.replies(400ms);
  polling = false;
  keep.join();
  EXPECT_EQ(stolen, 0);
  EXPECT_FALSE(host.lost());
  EXPECT_GE(emu->snapshot(0).foreign, 3u);
  EXPECT_EQ(emu->snapshot(0).wheels.left_mps, 0.0) << "the thief's drive command was not taken";

  // Once the host has been silent for the peer timeout, another may take over.
  std::this_thread::sleep_for(500ms);
  thief.send(x80::keep_alive());
  EXPECT_GT(thief.replies(200ms), 0);
}

}  // namespace
}  // namespace formation::hardware

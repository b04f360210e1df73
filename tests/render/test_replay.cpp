#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "formation/render/replay.hpp"
#include "formation/robot/robot_model.hpp"
#include "sensing/range_sensing.hpp"
#include "support/thrown.hpp"

namespace formation::render {
namespace {

using geometry::Pose2;
using geometry::Rect;
using geometry::Vec2;

std::string temp_path(const std::string& name) { return (std::filesystem::path(::testing::TempDir()) / name).string(); }

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A 20 m x 20 m arena with a hexagon in the middle and a circle.
world::World hexagon_world() {
  std::vector<Vec2> hex;
  for (int k = 0; k < 6; ++k) hex.push_back(1.5 * geometry::unit(k * geometry::kPi / 3.0));
  std::vector<geometry::Polygon> polygons;
  polygons.push_back(*geometry::try_make_polygon(hex));
  std::vector<geometry::Circle> circles{{{7.0, 7.0}, 0.5}};
  return world::World(std::move(polygons), std::move(circles), Rect{{-10.0, -10.0}, {10.0, 10.0}}, std::nullopt);
}

// n X80s on rings round the hexagon, each driving its circle at 0.4 m/s,
// for `frames` frames of dt 0.1 s; the first is the leader, two follow.
sim::Recording circling(std::size_t n, std::size_t frames) {
  sim::Recording rec;
  rec.dt_s = 0.1;
  for (std::size_t id = 0; id < n; ++id) {
    const sim::Role role = id == 0 ? sim::Role::leader : id < 3 ? sim::Role::follower : sim::Role::navigator;
    rec.robots.push_back({"robot" + std::to_string(id + 1), role, robot::x80(), sim::Goal{{8.0, 8.0}, 0.2}});
  }
  constexpr double kV = 0.4;
  for (std::size_t f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) * rec.dt_s;
    rec.times.push_back(t);
    for (std::size_t id = 0; id < n; ++id) {
      const double radius = 3.0 + 1.2 * static_cast<double>(id % 4);
      const double omega = kV / radius;
      const double phase = geometry::kTwoPi * static_cast<double>(id) / static_cast<double>(n) + omega * t;
      rec.poses.push_back({radius * geometry::unit(phase), geometry::wrap_angle(phase + geometry::kPi / 2.0)});
      rec.twists.push_back(f + 1 < frames ? robot::Twist{kV, omega} : robot::Twist{});
    }
  }
  return rec;
}

// The integer after `"key":` inside the object that follows `"section":`.
std::optional<long long> json_int(const std::string& page, const std::string& section, const std::string& key) {
  const std::size_t s = page.find("\"" + section + "\":{");
  if (s == std::string::npos) return std::nullopt;
  const std::size_t k = page.find("\"" + key + "\":", s);
  if (k == std::string::npos) return std::nullopt;
  return std::stoll(page.substr(k + key.size() + 3, 24));
}

// The string value after `"key":"` following `"section":{`.
std::string json_str(const std::string& page, const std::string& section, const std::string& key) {
  const std::size_t s = page.find("\"" + section + "\":{");
  if (s == std::string::npos) return {};
  const std::size_t k = page.find("\"" + key + "\":\"", s);
  if (k == std::string::npos) return {};
  const std::size_t from = k + key.size() + 4;
  return page.substr(from, page.find('"', from) - from);
}

std::vector<std::uint8_t> unbase64(const std::string& in) {
  std::vector<std::uint8_t> out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (const char c : in) {
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    if (c >= '0' && c <= '9') v = c - '0' + 52;
    if (c == '+') v = 62;
    if (c == '/') v = 63;
    if (v < 0) continue;
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xff));
    }
  }
  return out;
}

// Reads the page's varint streams as the player does.
struct Reader {
  std::vector<std::uint8_t> b;
  std::size_t p = 0;
  std::uint64_t u() {
    std::uint64_t v = 0;
    int shift = 0;
    std::uint8_t x = 0;
    do {
      x = b.at(p++);
      v |= static_cast<std::uint64_t>(x & 0x7f) << shift;
      shift += 7;
    } while (x & 0x80);
    return v;
  }
  std::int64_t s() {
    const std::uint64_t v = u();
    return (v & 1) != 0 ? -static_cast<std::int64_t>(v >> 1) - 1 : static_cast<std::int64_t>(v >> 1);
  }
};

TEST(render_replay, WritesOneSelfContainedPage) {
  const world::World world = hexagon_world();
  const sim::Recording rec = circling(5, 301);
  const std::string path = temp_path("replay_small.html");
  ASSERT_NO_THROW(write_replay(world, rec, path, {.max_bytes = 2'000'000, .title = "hexagon <test> & co"}));
  ASSERT_TRUE(std::filesystem::exists(path));
  const std::string page = read_file(path);
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(page.find("http://"), std::string::npos);
  EXPECT_EQ(page.find("https://"), std::string::npos);
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_EQ(page.find("url("), std::string::npos);
  EXPECT_EQ(page.find("{{"), std::string::npos) << "a template marker was left in";
  // The title is escaped both in the HTML and in the data.
  EXPECT_NE(page.find("<title>hexagon &lt;test&gt; &amp; co</title>"), std::string::npos);
  EXPECT_EQ(page.find("<test>"), std::string::npos);
  // Exactly two scripts: the data and the player.
  std::size_t scripts = 0;
  for (std::size_t at = page.find("<script"); at != std::string::npos; at = page.find("<script", at + 1)) ++scripts;
  EXPECT_EQ(scripts, 2u);
  EXPECT_NE(page.find("window.replay"), std::string::npos);

  EXPECT_EQ(json_int(page, "frames", "count"), 301);
  EXPECT_EQ(json_int(page, "frames", "sourceCount"), 301);
  EXPECT_EQ(json_int(page, "frames", "stride"), 1);
  EXPECT_EQ(json_int(page, "robots", "count"), 5);
  EXPECT_EQ(page.find("\"beams\":null"), std::string::npos);
  EXPECT_NE(page.find("\"roleNames\":[\"leader\",\"follower\",\"navigator\"]"), std::string::npos);
  // Five robots share one goal and one model: each is written once.
  EXPECT_NE(page.find("\"goals\":[[8,8,0.2]]"), std::string::npos);
  EXPECT_EQ(page.find("\"radius\":0.19", page.find("\"radius\":0.19") + 1), std::string::npos);
}

TEST(render_replay, PosesAndTwistsDecodeToTheRecording) {
  const world::World world = hexagon_world();
  sim::Recording rec = circling(4, 200);
  // A jump (a teleport, as after a reset) and headings across +-pi.
  rec.poses[100 * 4 + 1] = {{-9.5, 9.5}, geometry::kPi};
  rec.poses[101 * 4 + 1] = {{-9.4, 9.4}, -geometry::kPi + 0.01};
  const std::string path = temp_path("replay_decode.html");
  ASSERT_NO_THROW(write_replay(world, rec, path));
  const std::string page = read_file(path);
  ASSERT_EQ(json_int(page, "frames", "posScale"), 1000);
  ASSERT_EQ(json_int(page, "frames", "thetaScale"), 10000);

  constexpr double kPosTolM = 0.5e-3 + 1e-9;
  constexpr double kThetaTolRad = 0.5e-4 + 1e-9;
  constexpr double kTwistTol = 0.5e-3 + 1e-9;
  Reader poses{unbase64(json_str(page, "frames", "poses"))};
  Reader twists{unbase64(json_str(page, "frames", "twists"))};
  Reader times{unbase64(json_str(page, "frames", "times"))};
  const std::int64_t half = std::llround(geometry::kPi * 1e4);
  std::vector<std::int64_t> st(4 * 6, 0);
  std::vector<std::int64_t> tw(4 * 2, 0);
  std::int64_t t_us = 0;
  for (std::size_t f = 0; f < rec.frame_count(); ++f) {
    t_us += times.s();
    EXPECT_NEAR(static_cast<double>(t_us) * 1e-6, rec.times[f], 1e-6);
    for (std::size_t id = 0; id < 4; ++id) {
      std::int64_t* s = &st[id * 6];
      s[1] += poses.s();
      s[0] += s[1];
      s[3] += poses.s();
      s[2] += s[3];
      s[5] += poses.s();
      std::int64_t q = s[4] + s[5];
      if (q > half) q -= 2 * half;
      if (q < -half) q += 2 * half;
      s[4] = q;
      const Pose2& want = rec.poses[f * 4 + id];
      EXPECT_NEAR(static_cast<double>(s[0]) * 1e-3, want.position.x, kPosTolM) << "frame " << f << " robot " << id;
      EXPECT_NEAR(static_cast<double>(s[2]) * 1e-3, want.position.y, kPosTolM) << "frame " << f << " robot " << id;
      EXPECT_NEAR(std::abs(geometry::angle_diff(static_cast<double>(q) * 1e-4, want.theta)), 0.0, kThetaTolRad)
          << "frame " << f << " robot " << id;
      tw[id * 2] += twists.s();
      tw[id * 2 + 1] += twists.s();
      EXPECT_NEAR(static_cast<double>(tw[id * 2]) * 1e-3, rec.twists[f * 4 + id].v, kTwistTol);
      EXPECT_NEAR(static_cast<double>(tw[id * 2 + 1]) * 1e-3, rec.twists[f * 4 + id].omega, kTwistTol);
    }
  }
  EXPECT_EQ(poses.p, poses.b.size());
  EXPECT_EQ(twists.p, twists.b.size());
}

// Decodes the beams stream: per frame, every robot's sensor bytes.
std::vector<std::vector<std::uint8_t>> decode_beams(const std::string& page, std::size_t frames,
                                                    const std::vector<std::size_t>& sensors_per_robot) {
  Reader r{unbase64(json_str(page, "frames", "beams"))};
  std::size_t total = 0;
  for (const std::size_t s : sensors_per_robot) total += s;
  std::vector<std::uint8_t> last(total, 255);
  std::vector<std::vector<std::uint8_t>> out;
  for (std::size_t f = 0; f < frames; ++f) {
    std::size_t first = 0;
    for (const std::size_t count : sensors_per_robot) {
      for (std::size_t chunk = 0; chunk < count; chunk += 63) {
        std::uint64_t mask = r.u();
        for (std::size_t s = chunk; s < std::min(count, chunk + 63); ++s, mask >>= 1) {
          if ((mask & 1) != 0) last[first + s] = r.b.at(r.p++);
        }
      }
      first += count;
    }
    out.push_back(last);
  }
  EXPECT_EQ(r.p, r.b.size());
  return out;
}

TEST(render_replay, BeamsAreNoiseFreeReadingsOneBytePerSensor) {
  // A 6 m x 4 m arena; robot 0 at (5, 2) faces the east wall.
  const world::World world({}, {}, Rect{{0.0, 0.0}, {6.0, 4.0}}, std::nullopt);
  sim::Recording rec;
  robot::RobotModel noisy = robot::x80();
  for (robot::RangeSensorSpec& s : noisy.sensors) s.noise_sd_m = 0.5;  // must not show
  rec.robots.push_back({"seer", sim::Role::navigator, noisy, std::nullopt});
  rec.robots.push_back({"blocker", sim::Role::navigator, robot::x80(), std::nullopt});
  rec.times = {0.0, 0.1};
  // Frame 0: the other robot far behind; frame 1: 0.32 m in front of the sonar.
  rec.poses = {{{5.0, 2.0}, 0.0}, {{1.0, 3.0}, 0.0}, {{5.0, 2.0}, 0.0}, {{5.7, 2.0}, 0.0}};
  rec.twists.resize(4);
  const std::string path = temp_path("replay_beams.html");
  ASSERT_NO_THROW(write_replay(world, rec, path));
  const std::string page = read_file(path);
  const std::size_t n_sensors = robot::x80().sensors.size();
  const auto beams = decode_beams(page, 2, {n_sensors, n_sensors});
  ASSERT_EQ(beams.size(), 2u);
  // The front sonar at (0.19, 0) reads the wall 0.81 m ahead: 0.81 / 2.55 * 255 = 81.
  EXPECT_EQ(beams[0][1], 81);
  // The rear sonar at (-0.18, 0) sees nothing within 2.55 m (the west wall is 4.82 m away).
  EXPECT_EQ(beams[0][4], 255);
  // Then the blocker's disc, whose edge is at 5.51 m: 0.32 m, byte 32.
  EXPECT_EQ(beams[1][1], 32);
  // The blocker's rear sonar (-0.18, 0) sees the seer's front edge at 5.19: 0.33 m.
  EXPECT_EQ(beams[1][n_sensors + 4], 33);
}

TEST(render_replay, BeamsCastAgainForACrowdAreThoseOfABruteForceCast) {
  // 60 robots, more than are checked one by one: the page's readings, cast
  // through the neighbour grid, are those of a cast over every robot.
  const world::World world({}, {}, Rect{{0.0, 0.0}, {12.0, 12.0}}, std::nullopt);
  sim::Recording rec;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> at(0.5, 11.5);
  std::uniform_real_distribution<double> heading(-3.1, 3.1);
  const std::size_t n = 60;
  for (std::size_t i = 0; i < n; ++i) rec.robots.push_back({"r", sim::Role::member, robot::x80(), std::nullopt});
  rec.times = {0.0};
  for (std::size_t i = 0; i < n; ++i) rec.poses.push_back({{at(rng), at(rng)}, heading(rng)});
  rec.twists.resize(n);
  const std::string path = temp_path("replay_crowd_beams.html");
  ASSERT_NO_THROW(write_replay(world, rec, path));
  const std::size_t n_sensors = robot::x80().sensors.size();
  const auto beams = decode_beams(read_file(path), 1, std::vector<std::size_t>(n, n_sensors));
  ASSERT_EQ(beams.size(), 1u);
  std::vector<geometry::Circle> discs;
  for (const auto& p : rec.poses) discs.push_back({p.position, robot::x80().radius_m});
  std::vector<robot::RangeReading> cast(n_sensors);
  random::Stream unused;
  int hits = 0;
  for (std::size_t id = 0; id < n; ++id) {
    sensing::read_sensors(world, {discs, id}, rec.poses[id], robot::x80(), unused, cast);
    for (std::size_t k = 0; k < n_sensors; ++k) {
      ASSERT_EQ(beams[0][id * n_sensors + k], sim::quantise(cast[k], robot::x80().sensors[k].max_range_m))
          << "robot " << id << " sensor " << k;
      hits += cast[k].hit;
    }
  }
  EXPECT_GT(hits, 100);
}

TEST(render_replay, RecordedReadingsGoIntoThePageAsTheyWere) {
  // The same two frames, now with the readings the robots reported: the
  // page carries those bytes, not readings cast again.
  const world::World world({}, {}, Rect{{0.0, 0.0}, {6.0, 4.0}}, std::nullopt);
  sim::Recording rec;
  rec.robots.push_back({"seer", sim::Role::navigator, robot::x80(), std::nullopt});
  rec.robots.push_back({"blocker", sim::Role::navigator, robot::x80(), std::nullopt});
  rec.times = {0.0, 0.1};
  rec.poses = {{{5.0, 2.0}, 0.0}, {{1.0, 3.0}, 0.0}, {{5.0, 2.0}, 0.0}, {{5.7, 2.0}, 0.0}};
  rec.twists.resize(4);
  const std::size_t n_sensors = robot::x80().sensors.size();
  rec.reading_offsets = {0, n_sensors, 2 * n_sensors};
  for (std::size_t k = 0; k < 2 * 2 * n_sensors; ++k) rec.readings.push_back(static_cast<std::uint8_t>(k % 200));
  const std::string path = temp_path("replay_recorded_beams.html");
  ASSERT_NO_THROW(write_replay(world, rec, path));
  const auto beams = decode_beams(read_file(path), 2, {n_sensors, n_sensors});
  ASSERT_EQ(beams.size(), 2u);
  for (std::size_t f = 0; f < 2; ++f) {
    for (std::size_t k = 0; k < 2 * n_sensors; ++k) EXPECT_EQ(beams[f][k], rec.readings[f * 2 * n_sensors + k]);
  }
}

TEST(render_replay, TwentyRobotsOverThreeThousandFramesFitWithoutDecimation) {
  const world::World world = hexagon_world();
  const sim::Recording rec = circling(20, 3000);
  const std::string path = temp_path("replay_20x3000.html");
  const ReplayOptions opt;
  ASSERT_NO_THROW(write_replay(world, rec, path, opt));
  const auto size = std::filesystem::file_size(path);
  EXPECT_LE(size, opt.max_bytes);
  const std::string page = read_file(path);
  EXPECT_EQ(json_int(page, "frames", "count"), 3000);
  EXPECT_EQ(json_int(page, "frames", "stride"), 1);
  EXPECT_EQ(page.find("\"beams\":null"), std::string::npos) << "beams were dropped";
  EXPECT_NE(page.find("\"notes\":[]"), std::string::npos);
  std::cout << "[ replay  ] 20 robots x 3000 frames: " << size << " bytes\n";
}

TEST(render_replay, DecimatesFramesToStayUnderMaxBytes) {
  const world::World world = hexagon_world();
  const sim::Recording rec = circling(20, 3000);
  const std::string path = temp_path("replay_decimated.html");
  const ReplayOptions opt{.max_bytes = 300'000, .title = "small"};
  ASSERT_NO_THROW(write_replay(world, rec, path, opt));
  EXPECT_LE(std::filesystem::file_size(path), opt.max_bytes);
  const std::string page = read_file(path);
  const auto stride = json_int(page, "frames", "stride");
  const auto count = json_int(page, "frames", "count");
  ASSERT_TRUE(stride && count);
  EXPECT_GT(*stride, 1);
  // Frames 0, s, 2s, ... and the last one.
  const long long expected = (3000 - 1) / *stride + 1 + ((3000 - 1) % *stride != 0 ? 1 : 0);
  EXPECT_EQ(*count, expected);
  EXPECT_EQ(json_int(page, "frames", "sourceCount"), 3000);
  // The file uses most of what it may: decimation is not overdone.
  EXPECT_GE(std::filesystem::file_size(path), opt.max_bytes / 2);
  // The page says what was left out.
  EXPECT_NE(page.find("frame kept: " + std::to_string(*count) + " of 3000 frames"), std::string::npos);
  // The last frame kept is the recording's last.
  Reader times{unbase64(json_str(page, "frames", "times"))};
  std::int64_t t_us = 0;
  for (long long f = 0; f < *count; ++f) t_us += times.s();
  EXPECT_NEAR(static_cast<double>(t_us) * 1e-6, rec.times.back(), 1e-6);
}

TEST(render_replay, BigSwarmsLoseTheirBeamsAndStillFit) {
  const world::World world({}, {}, Rect{{-60.0, -60.0}, {60.0, 60.0}}, std::nullopt);
  sim::Recording rec;
  constexpr std::size_t kRobots = kReplayMaxBeamRobots + 500;
  for (std::size_t id = 0; id < kRobots; ++id) {
    rec.robots.push_back({"robot" + std::to_string(id + 1), sim::Role::navigator, robot::x80(), std::nullopt});
  }
  for (std::size_t f = 0; f < 40; ++f) {
    rec.times.push_back(0.1 * static_cast<double>(f));
    for (std::size_t id = 0; id < kRobots; ++id) {
      const double x = -50.0 + static_cast<double>(id % 50) * 2.0 + 0.04 * static_cast<double>(f);
      const double y = -50.0 + static_cast<double>(id / 50) * 2.0;
      rec.poses.push_back({{x, y}, 0.0});
      rec.twists.push_back({0.4, 0.0});
    }
  }
  const std::string path = temp_path("replay_swarm.html");
  ASSERT_NO_THROW(write_replay(world, rec, path));
  EXPECT_LE(std::filesystem::file_size(path), ReplayOptions{}.max_bytes);
  const std::string page = read_file(path);
  EXPECT_NE(page.find("\"beams\":null"), std::string::npos);
  EXPECT_NE(page.find("beams left out: 2500 robots"), std::string::npos);
  // Default names are not spelled out.
  EXPECT_NE(page.find("\"names\":null"), std::string::npos);
  EXPECT_GE(json_int(page, "frames", "count").value_or(0), 2);
}

TEST(render_replay, OccupancyMapsAreRunLengthCoded) {
  std::vector<std::uint8_t> cells(40 * 20, 0);
  for (int c = 10; c < 30; ++c) cells[static_cast<std::size_t>(5 * 40 + c)] = 1;  // a wall along row 5
  world::OccupancyMap map(40, 20, cells, {0.0, 0.0}, {8.0, 4.0});
  const world::World world({}, {}, std::nullopt, map);
  const sim::Recording rec = circling(1, 10);
  const std::string path = temp_path("replay_map.html");
  ASSERT_NO_THROW(write_replay(world, rec, path));
  const std::string page = read_file(path);
  EXPECT_EQ(json_int(page, "map", "cols"), 40);
  EXPECT_EQ(json_int(page, "map", "rows"), 20);
  Reader rle{unbase64(json_str(page, "map", "rle"))};
  // Free up to row 5 column 10, 20 occupied, then free to the end.
  EXPECT_EQ(rle.u(), 5u * 40u + 10u);
  EXPECT_EQ(rle.u(), 20u);
  EXPECT_EQ(rle.u(), 40u * 20u - 5u * 40u - 30u);
  EXPECT_EQ(rle.p, rle.b.size());
}

TEST(render_replay, ReportsWhatItCannotDo) {
  const world::World world = hexagon_world();
  const sim::Recording rec = circling(5, 100);
  const std::string too_small = ::formation::testing::thrown<io::FileError>(
      [&] { write_replay(world, rec, temp_path("replay_tiny.html"), {.max_bytes = 1000}); });
  EXPECT_NE(too_small.find("does not fit in 1000 bytes"), std::string::npos) << too_small;
  const std::string bad_dir = temp_path("no_such_dir/replay.html");
  const std::string unwritable =
      ::formation::testing::thrown<io::FileError>([&] { write_replay(world, rec, bad_dir); });
  EXPECT_NE(unwritable.find(bad_dir), std::string::npos) << unwritable;
  sim::Recording broken = rec;
  broken.poses.pop_back();
  EXPECT_NE(::formation::testing::thrown<std::invalid_argument>([&] {
              write_replay(world, broken, temp_path("replay_broken.html"));
            }).find("poses for"),
            std::string::npos);
}

TEST(render_replay, EmptyRecordingStillMakesAPage) {
  const world::World world = hexagon_world();
  sim::Recording rec;
  const std::string path = temp_path("replay_empty.html");
  ASSERT_NO_THROW(write_replay(world, rec, path));
  const std::string page = read_file(path);
  EXPECT_EQ(json_int(page, "frames", "count"), 0);
  EXPECT_EQ(json_int(page, "robots", "count"), 0);
}

}  // namespace
}  // namespace formation::render

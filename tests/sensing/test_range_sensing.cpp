#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "formation/geometry/angle.hpp"
#include "formation/geometry/shapes.hpp"
#include "formation/robot/robot_model.hpp"
#include "formation/world/world.hpp"
#include "random/stream.hpp"
#include "sensing/range_sensing.hpp"

namespace formation::sensing {
namespace {

using geometry::Circle;
using geometry::deg_to_rad;
using geometry::kPi;
using geometry::Pose2;
using geometry::Vec2;

constexpr double kTol = 1e-9;
constexpr std::size_t kFrontSonar = 1;                                    // at (0.19, 0), looking ahead
constexpr std::size_t kFrontLeftCentreIr = robot::kX80FirstInfrared + 1;  // (0.17, 0.04, 10 deg)
constexpr std::size_t kLeftIr = robot::kX80FirstInfrared + 6;             // (0, 0.12, 90 deg), inside the disc
constexpr std::size_t kNoSelf = static_cast<std::size_t>(-1);

// A wall 0.5 m thick and 6 m wide, square to the robot's heading, whose near
// face is `distance` ahead of the robot's centre.
world::World wall_ahead(const Pose2& robot, double distance) {
  std::vector<Vec2> v;
  for (Vec2 local :
       {Vec2{distance, -3.0}, Vec2{distance + 0.5, -3.0}, Vec2{distance + 0.5, 3.0}, Vec2{distance, 3.0}}) {
    v.push_back(robot.to_world(local));
  }
  auto wall = geometry::try_make_polygon(std::move(v));
  EXPECT_TRUE(wall.has_value());
  return world::World({*wall}, {}, std::nullopt, std::nullopt);
}

RangeReading read(const world::World& w, const Pose2& pose, std::size_t sensor, RobotDiscs robots = {}) {
  random::Stream noise(1, 0, static_cast<std::uint64_t>(random::Purpose::range_noise));
  return read_sensor(w, robots, pose, robot::x80().sensors[sensor], noise);
}

Pose2 random_pose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> coord(-20.0, 20.0);
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  return {{coord(rng), coord(rng)}, heading(rng)};
}

TEST(ReadSensor, FrontSonarReadsWallDistanceLessItsOffset) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> distance(0.4, 2.6);
  for (int i = 0; i < 300; ++i) {
    const Pose2 pose = random_pose(rng);
    const double d = distance(rng);
    const RangeReading r = read(wall_ahead(pose, d), pose, kFrontSonar);
    ASSERT_TRUE(r.hit) << "case " << i;
    // The middle ray meets the wall square on; the outer rays later.
    ASSERT_NEAR(r.range_m, d - 0.19, kTol) << "case " << i << " d " << d;
  }
}

TEST(ReadSensor, TwoRayInfraredTakesTheNearerBeamEdge) {
  // Rays at 10 +- 2.5 deg; the one at 7.5 deg meets a square wall first.
  const Pose2 pose{{1.0, 2.0}, 0.4};
  const double d = 0.6;
  const RangeReading r = read(wall_ahead(pose, d), pose, kFrontLeftCentreIr);
  ASSERT_TRUE(r.hit);
  EXPECT_NEAR(r.range_m, (d - 0.17) / std::cos(deg_to_rad(7.5)), kTol);
}

TEST(ReadSensor, RaysSpreadToTheEdgesOfTheBeam) {
  // A thin post on the beam's edge (5 deg off the axis) is seen; one 7 deg
  // off is not: between the rays, and beyond the edge.
  const Pose2 pose{{0.0, 0.0}, 0.0};
  const Vec2 sonar{0.19, 0.0};
  for (double side : {1.0, -1.0}) {
    const world::World edge({}, {{sonar + geometry::unit(side * deg_to_rad(5.0)) * 1.5, 0.02}}, std::nullopt,
                            std::nullopt);
    const RangeReading seen = read(edge, pose, kFrontSonar);
    EXPECT_TRUE(seen.hit);
    EXPECT_NEAR(seen.range_m, 1.48, kTol);
    const world::World beyond({}, {{sonar + geometry::unit(side * deg_to_rad(7.0)) * 1.5, 0.02}}, std::nullopt,
                              std::nullopt);
    const RangeReading unseen = read(beyond, pose, kFrontSonar);
    EXPECT_FALSE(unseen.hit);
    EXPECT_NEAR(unseen.range_m, 2.55, kTol);
  }
}

TEST(ReadSensor, NothingInRangeReadsMaxRange) {
  const world::World empty;
  const robot::RobotModel m = robot::x80();
  const Pose2 pose{{3.0, -1.0}, 1.0};
  for (std::size_t i = 0; i < m.sensors.size(); ++i) {
    const RangeReading r = read(empty, pose, i);
    EXPECT_FALSE(r.hit) << "sensor " << i;
    EXPECT_NEAR(r.range_m, m.sensors[i].max_range_m, kTol) << "sensor " << i;
  }
  // A wall just beyond the sonar's 2.55 m.
  const RangeReading far = read(wall_ahead(pose, 0.19 + 2.55 + 0.01), pose, kFrontSonar);
  EXPECT_FALSE(far.hit);
  EXPECT_NEAR(far.range_m, 2.55, kTol);
  // Just within it.
  const RangeReading near = read(wall_ahead(pose, 0.19 + 2.55 - 0.01), pose, kFrontSonar);
  EXPECT_TRUE(near.hit);
  EXPECT_NEAR(near.range_m, 2.54, kTol);
}

TEST(ReadSensor, BelowMinRangeReadsMinRange) {
  const Pose2 pose{{-2.0, 5.0}, -2.0};
  for (double gap : {0.0, 0.01, 0.05, 0.0799}) {
    const RangeReading r = read(wall_ahead(pose, 0.19 + gap), pose, kFrontSonar);
    EXPECT_TRUE(r.hit) << "gap " << gap;
    EXPECT_NEAR(r.range_m, 0.08, kTol) << "gap " << gap;
  }
  const RangeReading just_above = read(wall_ahead(pose, 0.19 + 0.09), pose, kFrontSonar);
  EXPECT_NEAR(just_above.range_m, 0.09, kTol);
}

TEST(ReadSensor, OtherRobotsAreSeenButNotOneself) {
  const Pose2 pose{{0.0, 0.0}, 0.0};
  const std::vector<Circle> discs{{{0.0, 0.0}, 0.19}, {{1.5, 0.0}, 0.19}};
  const world::World empty;
  // The other robot's near side is 1.5 - 0.19 - 0.19 m from the front sonar.
  const RangeReading ahead = read(empty, pose, kFrontSonar, {discs, 0});
  EXPECT_TRUE(ahead.hit);
  EXPECT_NEAR(ahead.range_m, 1.12, kTol);
  // The left infrared sits inside the robot's own disc: skipped, it sees nothing;
  // were its own disc not skipped, it would read its minimum.
  const RangeReading own = read(empty, pose, kLeftIr, {discs, 0});
  EXPECT_FALSE(own.hit);
  EXPECT_NEAR(own.range_m, 0.80, kTol);
  const RangeReading unskipped = read(empty, pose, kLeftIr, {discs, kNoSelf});
  EXPECT_TRUE(unskipped.hit);
  EXPECT_NEAR(unskipped.range_m, 0.10, kTol);
  // A robot is seen exactly as a circular obstacle in its place would be.
  const world::World post({}, {discs[1]}, std::nullopt, std::nullopt);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  const robot::RobotModel m = robot::x80();
  for (int k = 0; k < 50; ++k) {
    const Pose2 p{{0.0, 0.0}, heading(rng)};
    for (std::size_t i = 0; i < m.sensors.size(); ++i) {
      const RangeReading as_robot = read(empty, p, i, {discs, 0});
      const RangeReading as_post = read(post, p, i, {std::span<const Circle>(discs.data(), 1), 0});
      ASSERT_EQ(as_robot.hit, as_post.hit) << "heading " << p.theta << " sensor " << i;
      ASSERT_NEAR(as_robot.range_m, as_post.range_m, kTol) << "heading " << p.theta << " sensor " << i;
    }
  }
}

TEST(CastRay, NearestOfWorldAndRobots) {
  const world::World w({}, {{{3.0, 0.0}, 0.5}}, std::nullopt, std::nullopt);
  const std::vector<Circle> discs{{{0.0, 0.0}, 0.19}, {{1.5, 0.0}, 0.19}, {{6.0, 0.0}, 0.19}};
  const geometry::Ray ray{{0.19, 0.0}, {1.0, 0.0}, 10.0};
  const auto with_robot = cast_ray(w, {discs, 0}, ray);
  ASSERT_TRUE(with_robot.has_value());
  EXPECT_NEAR(*with_robot, 1.5 - 0.19 - 0.19, kTol);
  // Without the middle robot, the obstacle is nearer than the far robot.
  const std::vector<Circle> far_only{{{0.0, 0.0}, 0.19}, {{6.0, 0.0}, 0.19}};
  const auto obstacle = cast_ray(w, {far_only, 0}, ray);
  ASSERT_TRUE(obstacle.has_value());
  EXPECT_NEAR(*obstacle, 2.5 - 0.19, kTol);
  // Range limits robots too.
  EXPECT_FALSE(cast_ray(world::World{}, {discs, 0}, {ray.origin, ray.direction, 1.0}).has_value());
}

TEST(ReadSensors, FillsEverySensorAndCountsRays) {
  const robot::RobotModel m = robot::x80();
  const Pose2 pose{{0.5, 0.5}, 0.3};
  const world::World w = wall_ahead(pose, 1.0);
  std::vector<RangeReading> out(m.sensors.size(), RangeReading{-1.0, false});
  random::Stream noise(3, 4, 1);
  const std::size_t rays = read_sensors(w, {}, pose, m, noise, out);
  EXPECT_EQ(rays, 6u * 3u + 7u * 2u);
  for (std::size_t i = 0; i < m.sensors.size(); ++i) {
    const RangeReading one = read(w, pose, i);
    EXPECT_EQ(out[i].hit, one.hit) << "sensor " << i;
    EXPECT_NEAR(out[i].range_m, one.range_m, kTol) << "sensor " << i;
  }
  EXPECT_TRUE(out[kFrontSonar].hit);
  EXPECT_FALSE(out[4].hit);  // the rear sonar looks away from the wall
}

robot::RangeSensorSpec noisy_front_sonar(double sd_m) {
  robot::RangeSensorSpec s = robot::x80().sensors[kFrontSonar];
  s.noise_sd_m = sd_m;
  return s;
}

TEST(ReadSensorNoise, ZeroSdIsExact) {
  const Pose2 pose{{0.0, 0.0}, 0.0};
  const world::World w = wall_ahead(pose, 1.19);
  const robot::RangeSensorSpec s = noisy_front_sonar(0.0);
  random::Stream noise(9, 9, 9);
  for (int i = 0; i < 100; ++i) {
    const RangeReading r = read_sensor(w, {}, pose, s, noise);
    ASSERT_TRUE(r.hit);
    ASSERT_NEAR(r.range_m, 1.0, kTol);
  }
}

TEST(ReadSensorNoise, MeanAndSdMatchOverManyDraws) {
  const Pose2 pose{{0.0, 0.0}, 0.0};
  const world::World w = wall_ahead(pose, 1.19);
  constexpr double kSd = 0.02;
  constexpr int kDraws = 20000;
  const robot::RangeSensorSpec s = noisy_front_sonar(kSd);
  random::Stream noise(2024, 3, static_cast<std::uint64_t>(random::Purpose::range_noise));
  double sum = 0.0;
  double sum2 = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const RangeReading r = read_sensor(w, {}, pose, s, noise);
    ASSERT_TRUE(r.hit);
    sum += r.range_m;
    sum2 += r.range_m * r.range_m;
  }
  const double mean = sum / kDraws;
  const double sd = std::sqrt(sum2 / kDraws - mean * mean);
  // Five standard errors of the mean; the sample sd within 5 %.
  EXPECT_NEAR(mean, 1.0, 5.0 * kSd / std::sqrt(kDraws));
  EXPECT_NEAR(sd, kSd, 0.05 * kSd);
}

TEST(ReadSensorNoise, SameSeedSameSequence) {
  const Pose2 pose{{0.0, 0.0}, 0.0};
  const world::World w = wall_ahead(pose, 1.19);
  const robot::RangeSensorSpec s = noisy_front_sonar(0.05);
  random::Stream a(77, 5, 1);
  random::Stream b(77, 5, 1);
  random::Stream other_seed(78, 5, 1);
  random::Stream other_robot(77, 6, 1);
  int differ_seed = 0;
  int differ_robot = 0;
  for (int i = 0; i < 1000; ++i) {
    const double ra = read_sensor(w, {}, pose, s, a).range_m;
    const double rb = read_sensor(w, {}, pose, s, b).range_m;
    ASSERT_DOUBLE_EQ(ra, rb) << "draw " << i;
    if (std::abs(read_sensor(w, {}, pose, s, other_seed).range_m - ra) > kTol) ++differ_seed;
    if (std::abs(read_sensor(w, {}, pose, s, other_robot).range_m - ra) > kTol) ++differ_robot;
  }
  EXPECT_GT(differ_seed, 990);
  EXPECT_GT(differ_robot, 990);
}

TEST(ReadSensorNoise, MissesAreNotNoisyAndHitsStayInRange) {
  const Pose2 pose{{0.0, 0.0}, 0.0};
  const robot::RangeSensorSpec s = noisy_front_sonar(0.5);
  random::Stream noise(5, 5, 5);
  const world::World empty;
  const world::World close = wall_ahead(pose, 0.19 + 0.1);
  const world::World far = wall_ahead(pose, 0.19 + 2.5);
  int at_min = 0;
  int at_max = 0;
  for (int i = 0; i < 2000; ++i) {
    const RangeReading miss = read_sensor(empty, {}, pose, s, noise);
    ASSERT_FALSE(miss.hit);
    ASSERT_NEAR(miss.range_m, 2.55, kTol);
    for (const world::World* w : {&close, &far}) {
      const RangeReading r = read_sensor(*w, {}, pose, s, noise);
      ASSERT_TRUE(r.hit);
      ASSERT_GE(r.range_m, 0.08);
      ASSERT_LE(r.range_m, 2.55);
      if (r.range_m == 0.08) ++at_min;
      if (r.range_m == 2.55) ++at_max;
    }
  }
  // Large noise near either end is clamped there often.
  EXPECT_GT(at_min, 500);
  EXPECT_GT(at_max, 500);
}

}  // namespace
}  // namespace formation::sensing

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "formation/control/self_organizing.hpp"
#include "formation/geometry/angle.hpp"

namespace formation::control {
namespace {

using geometry::Circle;
using geometry::deg_to_rad;
using geometry::Pose2;
using geometry::Vec2;

// An X80-like robot with a front sonar and a left IR, both reading nothing.
Observation robot_at(Pose2 pose, Vec2 goal) {
  Observation obs;
  obs.pose = pose;
  obs.goal = goal;
  obs.radius_m = 0.19;
  obs.ranges.push_back({{0.19, 0.0}, 0.0, 2.55, 2.55, false, deg_to_rad(10.0), 0.08});
  obs.ranges.push_back({{0.0, 0.12}, deg_to_rad(90.0), 0.8, 0.8, false, deg_to_rad(5.0), 0.1});
  return obs;
}

TEST(NeighbourReading, IsTheFootprintGapAlongTheBearingFromTheRim) {
  const Pose2 pose{{1.0, 2.0}, deg_to_rad(30.0)};
  // A neighbour 1 m away at 45 degrees left of the nose.
  const Vec2 at = pose.to_world(1.0 * geometry::unit(deg_to_rad(45.0)));
  const RangeObservation r = neighbour_reading(pose, 0.19, Circle{at, 0.25}, 2.0);
  EXPECT_TRUE(r.hit);
  EXPECT_NEAR(r.bearing_rad, deg_to_rad(45.0), 1e-12);
  EXPECT_NEAR(r.range_m, 1.0 - 0.19 - 0.25, 1e-12);
  EXPECT_NEAR(norm(r.mount), 0.19, 1e-12);
  EXPECT_NEAR(geometry::angle_of(r.mount), deg_to_rad(45.0), 1e-12);
  // Touching reads 0; beyond the radius is no reading.
  EXPECT_EQ(neighbour_reading(pose, 0.19, Circle{pose.to_world({0.3, 0.0}), 0.19}, 2.0).range_m, 0.0);
  EXPECT_FALSE(neighbour_reading(pose, 0.19, Circle{pose.to_world({3.0, 0.0}), 0.19}, 2.0).hit);
}

TEST(SelfOrganizing, SensedIsTheVelocityPotentialOnTheReadings) {
  VelocityPotentialParams vp;
  SelfOrganizing swarm(vp, {NeighbourSource::sensed, 2.0});
  // A navigator told that any reading may be of a neighbour.
  VelocityPotential nav(vp, true);
  Observation obs = robot_at({{0, 0}, 0.2}, {5, 1});
  obs.ranges[0].hit = true;
  obs.ranges[0].range_m = 0.5;
  // Teammates are not looked at when sensing only.
  obs.teammates.push_back({{0.3, 0.9}, 0.19});
  for (int k = 0; k < 5; ++k) {
    const Command a = swarm.decide(obs);
    const Command b = nav.decide(obs);
    EXPECT_EQ(a.v, b.v);
    EXPECT_EQ(a.omega, b.omega);
  }
}

TEST(SelfOrganizing, ACommunicatedNeighbourAheadTheSensorsMissTurnsAndSlowsTheRobot) {
  VelocityPotentialParams vp;
  const Observation alone = robot_at({{0, 0}, 0.0}, {5, 0});
  Observation told = alone;
  // A neighbour slightly left of the nose, 0.3 m from the rim: no beam sees it.
  told.teammates.push_back({{0.19 + 0.3 + 0.19, 0.05}, 0.19});
  SelfOrganizing swarm(vp, {NeighbourSource::communicated, 2.0});
  const Command free_run = swarm.decide(alone);
  SelfOrganizing swarm2(vp, {NeighbourSource::communicated, 2.0});
  const Command avoid = swarm2.decide(told);
  EXPECT_NEAR(free_run.omega, 0.0, 1e-12);
  EXPECT_LT(avoid.v, free_run.v);  // it brakes for what is ahead
  EXPECT_LT(avoid.omega, -1e-3);   // and turns right, keeping the neighbour on its left
}

TEST(SelfOrganizing, OnlyTheNearestNeighboursCountAndFarOnesNot) {
  VelocityPotentialParams vp;
  vp.sum_readings = true;
  Observation many = robot_at({{0, 0}, 0.0}, {5, 0});
  Observation nearest = many;
  // 40 neighbours in a ring 1.5 m off, and one close on the right.
  for (int k = 0; k < 40; ++k) many.teammates.push_back({1.5 * geometry::unit(k * geometry::kTwoPi / 40), 0.19});
  many.teammates.push_back({{0.5, -0.5}, 0.19});
  // The nearest kMaxNeighbours of them give the same command on their own.
  std::vector<std::pair<double, Circle>> by_gap;
  for (const Circle& c : many.teammates) by_gap.push_back({norm(c.center), c});
  std::stable_sort(by_gap.begin(), by_gap.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t k = 0; k < SelfOrganizing::kMaxNeighbours; ++k) nearest.teammates.push_back(by_gap[k].second);
  SelfOrganizing a(vp, {NeighbourSource::communicated, 2.0});
  SelfOrganizing b(vp, {NeighbourSource::communicated, 2.0});
  const Command ca = a.decide(many);
  const Command cb = b.decide(nearest);
  EXPECT_NEAR(ca.v, cb.v, 1e-12);
  EXPECT_NEAR(ca.omega, cb.omega, 1e-12);
  // Beyond the communication radius a neighbour is nothing.
  Observation far = robot_at({{0, 0}, 0.0}, {5, 0});
  far.teammates.push_back({{2.8, 0.0}, 0.19});
  SelfOrganizing c(vp, {NeighbourSource::communicated, 2.0});
  EXPECT_NEAR(c.decide(far).omega, 0.0, 1e-12);
}

}  // namespace
}  // namespace formation::control

#include <gtest/gtest.h>

#include <cmath>

#include "formation/control/velocity_potential.hpp"
#include "formation/geometry/angle.hpp"

namespace formation::control {
namespace {

using geometry::deg_to_rad;
using geometry::Vec2;

constexpr double kTol = 1e-9;

// The thesis' navigator: these tests check its equations.
VelocityPotentialParams thesis() {
  VelocityPotentialParams p;
  p.variant = NavigatorVariant::thesis;
  return p;
}

// An X80-like observation with nothing in range on any of its 13 sensors.
Observation open_field(geometry::Pose2 pose, Vec2 goal) {
  Observation obs;
  obs.pose = pose;
  obs.goal = goal;
  const double bearings_deg[] = {45, 0, -45, -135, 180, 135, 40, 10, -10, -40, -90, 180, 90};
  for (double b : bearings_deg) obs.ranges.push_back({{0.0, 0.0}, deg_to_rad(b), 2.55, 2.55, false});
  return obs;
}

TEST(VelocityPotential, FacingTheGoalFarAwayDrivesStraightAtTheAttractiveSpeed) {
  VelocityPotentialParams p = thesis();
  VelocityPotential vp(p);
  const Command c = vp.decide(open_field({{0, 0}, 0.0}, {10, 0}));
  // eq. 4.59: |v_a| = k_a (1 - exp(-rho_G / rho_GR)) v_max.
  EXPECT_NEAR(c.v, p.k_a * (1.0 - std::exp(-10.0)) * p.v_max, kTol);
  EXPECT_NEAR(c.omega, 0.0, kTol);
}

TEST(VelocityPotential, SlowsDownInsideTheGoalRadiusAsEq456Says) {
  VelocityPotentialParams p = thesis();
  for (double rho : {0.05, 0.2, 0.5, 1.0, 2.0}) {
    VelocityPotential vp(p);
    const Command c = vp.decide(open_field({{0, 0}, 0.0}, {rho, 0}));
    EXPECT_NEAR(c.v, p.k_a * p.v_max * (1.0 - std::exp(-rho / p.goal_radius)), kTol) << "rho_G " << rho;
  }
  VelocityPotential vp(p);
  const double near = vp.decide(open_field({{0, 0}, 0.0}, {0.2, 0})).v;
  const double far = vp.decide(open_field({{0, 0}, 0.0}, {3.0, 0})).v;
  EXPECT_LT(near, 0.25 * far);
}

TEST(VelocityPotential, TurnsTowardAGoalOnEitherSideWithAtan2) {
  VelocityPotential vp(thesis());
  // Goal behind-left and behind-right: atan(dy/dx) would point the wrong way.
  const Command left = vp.decide(open_field({{0, 0}, 0.0}, {-3, 1}));
  VelocityPotential vp2;
  const Command right = vp2.decide(open_field({{0, 0}, 0.0}, {-3, -1}));
  EXPECT_GT(left.omega, 0.0);
  EXPECT_LT(right.omega, 0.0);
}

TEST(VelocityPotential, AGoalStraightBehindIsTurnedToOnTheSpotNotDrivenAwayFrom) {
  VelocityPotentialParams p = thesis();
  VelocityPotential vp(p);
  const Command c = vp.decide(open_field({{0, 0}, 0.0}, {-3, 1e-9}));
  EXPECT_NEAR(c.v, 0.0, 1e-6);
  EXPECT_NEAR(std::abs(c.omega), p.omega_max, kTol);
}

TEST(VelocityPotential, TheThesisKeepsItsSpeedWhateverTheHeading) {
  VelocityPotentialParams p = thesis();
  p.align_speed = false;
  VelocityPotential vp(p);
  const Command c = vp.decide(open_field({{0, 0}, 0.0}, {-3, 0.5}));
  EXPECT_NEAR(c.v, p.k_a * p.v_max * (1.0 - std::exp(-std::hypot(3.0, 0.5))), kTol);
}

TEST(VelocityPotential, TurnRateIsTheWrappedHeadingErrorOverTurnTimeClamped) {
  VelocityPotentialParams p = thesis();
  p.omega_max = 10.0;
  VelocityPotential vp(p);
  const double theta = deg_to_rad(170.0);
  const Vec2 goal{10 * std::cos(deg_to_rad(-170.0)), 10 * std::sin(deg_to_rad(-170.0))};
  const Command c = vp.decide(open_field({{0, 0}, theta}, goal));
  // The error is +20 deg through the wrap at pi, not -340 deg (eq. 4.60).
  const double f = 1.0 - std::exp(-10.0 / p.goal_radius);
  EXPECT_NEAR(c.omega, p.k_a * f * deg_to_rad(20.0) / p.turn_time, 1e-9);
}

TEST(VelocityPotential, AnObstacleOnTheLeftTurnsTheRobotRightToKeepItOnTheLeft) {
  VelocityPotentialParams p = thesis();
  VelocityPotential vp(p);
  Observation obs = open_field({{0, 0}, 0.0}, {10, 0});
  obs.ranges[0].range_m = 0.5;  // the +45 deg sonar
  obs.ranges[0].hit = true;
  const Command c = vp.decide(obs);
  EXPECT_LT(c.omega, 0.0);
  // The resultant by hand, eq. 4.59-4.70, nearest reading only.
  const double f_o = std::exp(-0.5 / p.obstacle_radius);
  const double theta_n = deg_to_rad(45.0) - geometry::kPi;
  const double theta_t = theta_n + geometry::kPi / 2.0;
  const Vec2 r = Vec2{p.k_a * (1.0 - std::exp(-10.0)) * p.v_max, 0.0} +
                 f_o * (p.k_n * (1.0 / 0.5) * geometry::unit(theta_n) + p.k_t * (1.0 / 0.5) * geometry::unit(theta_t));
  const double err = std::atan2(r.y, r.x);
  EXPECT_NEAR(c.omega, std::max(-p.omega_max, p.k_o * f_o * err / p.turn_time), 1e-9);
}

TEST(VelocityPotential, AnObstacleOnTheRightTurnsTheRobotLeft) {
  VelocityPotential vp(thesis());
  Observation obs = open_field({{0, 0}, 0.0}, {10, 0});
  obs.ranges[9].range_m = 0.4;  // the -40 deg infrared
  obs.ranges[9].hit = true;
  EXPECT_GT(vp.decide(obs).omega, 0.0);
}

TEST(VelocityPotential, ReadingsBeyondTheObstacleRadiusOrBehindAreIgnored) {
  VelocityPotentialParams p = thesis();
  VelocityPotential vp(p);
  Observation obs = open_field({{0, 0}, 0.0}, {10, 0});
  obs.ranges[1].range_m = p.obstacle_radius + 0.01;  // front sonar, out of the radius
  obs.ranges[1].hit = true;
  obs.ranges[4].range_m = 0.2;  // rear sonar at 180 deg, outside view_half_angle_deg
  obs.ranges[4].hit = true;
  const Command with = vp.decide(obs);
  VelocityPotential clean(p);
  const Command without = clean.decide(open_field({{0, 0}, 0.0}, {10, 0}));
  EXPECT_NEAR(with.v, without.v, kTol);
  EXPECT_NEAR(with.omega, without.omega, kTol);
}

TEST(VelocityPotential, PicksTheNearestReadingNotTheLastUnderTheLimit) {
  Observation obs = open_field({{0, 0}, 0.0}, {10, 0});
  obs.ranges[0] = {{0, 0}, deg_to_rad(45), 0.3, 2.55, true};
  obs.ranges[2] = {{0, 0}, deg_to_rad(-45), 0.6, 2.55, true};
  EXPECT_EQ(nearest_obstacle(obs, 1.0, geometry::kPi), 0);
}

TEST(VelocityPotential, AWallDeadAheadStopsTheRobotShortOfIt) {
  VelocityPotentialParams p = thesis();
  VelocityPotential vp(p);
  Observation obs = open_field({{0, 0}, 0.0}, {10, 0});
  obs.ranges[1] = {{0.19, 0}, 0.0, p.brake_distance * 0.5, 2.55, true};
  EXPECT_NEAR(vp.decide(obs).v, 0.0, kTol);
}

TEST(VelocityPotential, NoGoalNoMotion) {
  VelocityPotential vp(thesis());
  Observation obs = open_field({{0, 0}, 0.0}, {1, 1});
  obs.goal.reset();
  const Command c = vp.decide(obs);
  EXPECT_EQ(c.v, 0.0);
  EXPECT_EQ(c.omega, 0.0);
}

}  // namespace
}  // namespace formation::control

namespace formation::control {
namespace {

TEST(VelocityPotentialOptions, SumReadingsAddsAVortexPerReadingSoOpposedWallsBalance) {
  VelocityPotentialParams p = thesis();
  p.sum_readings = true;
  p.brake_distance = 0.0;
  Observation obs = open_field({{0, 0}, 0.0}, {10, 0});
  obs.ranges[10] = {{0, -0.12}, deg_to_rad(-90), 0.3, 0.8, true};  // right wall
  obs.ranges[12] = {{0, 0.12}, deg_to_rad(90), 0.3, 0.8, true};    // left wall, as near
  VelocityPotential summed(p);
  const Command c = summed.decide(obs);
  // The normals cancel and both tangents point ahead: straight on, at speed.
  EXPECT_NEAR(c.omega, 0.0, 1e-9);
  EXPECT_NEAR(c.v, p.v_max, 1e-9);
  p.sum_readings = false;
  VelocityPotential nearest(p);
  EXPECT_GT(std::abs(nearest.decide(obs).omega), 0.1);  // one wall alone turns it
}

TEST(VelocityPotentialOptions, IgnoringTheGoalNearAnObstacleFollowsTheVortexAlone) {
  VelocityPotentialParams p = thesis();
  p.ignore_goal_near_obstacle = true;
  p.omega_max = 100.0;
  Observation obs = open_field({{0, 0}, 0.0}, {10, 0});
  obs.ranges[12] = {{0, 0.12}, deg_to_rad(90), 0.5, 0.8, true};  // wall on the left
  VelocityPotential vp(p);
  // Normal at -90 deg plus tangent at 0 deg: the resultant points at -45 deg.
  const double f_o = std::exp(-0.5 / p.obstacle_radius);
  EXPECT_NEAR(vp.decide(obs).omega, p.k_o * f_o * deg_to_rad(-45.0) / p.turn_time, 1e-9);
}

}  // namespace
}  // namespace formation::control

namespace formation::control {
namespace {

// The memory variant, stepped by hand from one pose (a robot that does not
// move however it is commanded: stalled against what its beams miss).
Observation at_time(Observation obs, int step) {
  obs.time_s = step * obs.dt_s;
  return obs;
}

TEST(VelocityPotentialMemory, AReadingAtItsSensorsFloorKeepsTheRobotFromCreepingOn) {
  // A shoulder sonar (the X80's, at the rim) reads something near: the cone
  // brake stops the robot. Its way looks clear, so after a while it creeps
  // on (a passage barely wider than itself) - unless the reading is at the
  // sensor's floor, where what it saw may be nearer, up to the mounting.
  Observation obs = open_field({{0, 0}, 0.0}, {10, 0});
  RangeObservation& shoulder = obs.ranges[0];  // 45 deg
  shoulder.mount = {0.14, 0.14};
  shoulder.range_m = 0.08;
  shoulder.hit = true;
  auto last_speed = [&](double min_range_m) {
    shoulder.min_range_m = min_range_m;
    VelocityPotential vp;
    double v = 0.0;
    for (int step = 0; step < 40; ++step) v = vp.decide(at_time(obs, step)).v;
    return v;
  };
  EXPECT_EQ(last_speed(0.08), 0.0);
  EXPECT_GT(last_speed(0.0), 0.0);
}

TEST(VelocityPotentialMemory, HeldInOnePlaceItMarksTheWayShutAndTurnsToAnother) {
  // Walls seen on both sides, nothing ahead, the goal straight on: it means
  // to drive straight. It does not get anywhere (the test's pose never
  // changes), so after a while it must give that way up.
  Observation obs = open_field({{0, 0}, 0.0}, {6, 0});
  obs.ranges[10] = {{0, 0}, deg_to_rad(-90), 0.23, 0.8, true};
  obs.ranges[12] = {{0, 0}, deg_to_rad(90), 0.23, 0.8, true};
  VelocityPotential vp;
  int step = 0;
  for (; step * obs.dt_s < 9.0; ++step) {
    const Command c = vp.decide(at_time(obs, step));
    ASSERT_GT(c.v, 0.1) << "at step " << step;
    ASSERT_LT(std::abs(c.omega), 0.05) << "at step " << step;
  }
  double most_turn = 0.0;
  for (; step * obs.dt_s < 13.0; ++step) most_turn = std::max(most_turn, std::abs(vp.decide(at_time(obs, step)).omega));
  EXPECT_GT(most_turn, 0.1);
}

TEST(VelocityPotentialMemory, WithPlanAfterItHeadsStraightForTheGoalWhileItGetsNearerAndPlansFromAStall) {
  // Something on the straight way 1 m ahead (beyond the field's reach):
  // the map has the goal out of sight, so by default the robot turns onto
  // a path round it at once.
  Observation obs = open_field({{0, 0}, 0.0}, {10, 0});
  obs.ranges[1] = {{0.15, 0}, 0.0, 1.0, 2.55, true};
  auto turn = [](VelocityPotential& vp, const Observation& o) { return std::abs(vp.decide(o).omega); };
  VelocityPotential by_default;
  EXPECT_GT(turn(by_default, at_time(obs, 0)), 0.05);

  VelocityPotentialParams p;
  p.plan_after_s = 5.0;
  // Getting nearer the goal all the while (what it saw ahead moves on with
  // it, as a neighbour going the same way would): straight at the goal.
  VelocityPotential making_headway(p);
  for (int step = 0; step < 150; ++step) {
    Observation moved = at_time(obs, step);
    moved.pose.position.x = 0.04 * step;
    ASSERT_LT(turn(making_headway, moved), 1e-9) << "at step " << step;
  }
  // Held where it is: straight at the goal until 5 s without headway, then
  // onto the path.
  VelocityPotential held(p);
  int step = 0;
  for (; step * obs.dt_s < 4.5; ++step) ASSERT_LT(turn(held, at_time(obs, step)), 1e-9) << "at step " << step;
  for (; step * obs.dt_s < 5.5; ++step) turn(held, at_time(obs, step));
  EXPECT_GT(turn(held, at_time(obs, step)), 0.05);
}

}  // namespace
}  // namespace formation::control

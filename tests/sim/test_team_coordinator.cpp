// The coordinator between sensing and deciding: what of the leader's
// readings is terrain, and what each follower is told.

#include <gtest/gtest.h>

#include <numbers>
#include <vector>

#include "formation/robot/robot_model.hpp"
#include "sim/team_coordinator.hpp"

namespace formation::sim::detail {
namespace {

using geometry::Pose2;

// A disc of an X80's size with two narrow sonars: one to the left, one behind.
robot::RobotModel two_sonars() {
  robot::RobotModel m = robot::x80();
  m.sensors.assign(2, {});
  m.sensors[0].mount = {{0.0, 0.0}, std::numbers::pi / 2};
  m.sensors[1].mount = {{0.0, 0.0}, std::numbers::pi};
  for (robot::RangeSensorSpec& s : m.sensors) {
    s.max_range_m = 2.0;
    s.fov_rad = 0.1;
  }
  return m;
}

TEST(TeamCoordinator, TheLeadersEchoesOfItsFollowersAreNotTerrain) {
  const robot::RobotModel m = two_sonars();
  const std::vector<const robot::RobotModel*> models = {&m, &m};
  // The leader at the origin heading +x, its follower 0.6 m behind it.
  const std::vector<Pose2> poses = {{{0.0, 0.0}, 0.0}, {{-0.6, 0.0}, 0.0}};
  formation::FormationParams p;
  p.shape = formation::ShapeKind::platoon;
  TeamCoordinator c(p, 0, models, poses);
  ASSERT_TRUE(c.follows(1));
  ASSERT_FALSE(c.follows(0));
  const std::vector<robot::Twist> executed = {{0.2, 0.1}, {0.0, 0.0}};
  // A wall 0.5 m to the left; behind, the echo of the follower's front,
  // 0.6 - radius away. Counted as terrain it would put a wall on the
  // leader's own line (left 0).
  const std::vector<robot::RangeReading> readings = {{0.5, true}, {0.6 - m.radius_m, true}};
  c.coordinate({.time_s = 1.0,
                .poses = poses,
                .executed = executed,
                .leader_readings = readings,
                .leader_arrived = false,
                .leader_travel_m = 0.0});
  const formation::Corridor& corridor = c.team().corridor();
  ASSERT_TRUE(corridor.left_m.has_value());
  EXPECT_NEAR(*corridor.left_m, 0.5, 1e-12);
  EXPECT_FALSE(corridor.right_m.has_value());

  // The follower keeps its place from the leader, told its pose and twist.
  const control::FormationTarget& t = c.target(1);
  EXPECT_EQ(t.reference_pose, poses[0]);
  EXPECT_EQ(t.reference_v, 0.2);
  EXPECT_EQ(t.reference_omega, 0.1);
  EXPECT_EQ(t.rho_d, p.spacing_m);
  EXPECT_FALSE(t.leader_arrived);
  // And told of its team: the leader's disc, not its own.
  std::vector<geometry::Circle> mates;
  c.teammates(1, poses, mates);
  ASSERT_EQ(mates.size(), 1u);
  EXPECT_EQ(mates[0].center, poses[0].position);
  EXPECT_EQ(mates[0].radius, m.radius_m);
}

TEST(TeamCoordinator, TheFormationErrorCountsFromTheSettleTime) {
  const robot::RobotModel m = two_sonars();
  const std::vector<const robot::RobotModel*> models = {&m, &m};
  const std::vector<Pose2> poses = {{{0.0, 0.0}, 0.0}, {{-1.0, 0.0}, 0.0}};
  formation::FormationParams p;
  p.shape = formation::ShapeKind::platoon;
  p.settle_time_s = 2.0;
  TeamCoordinator c(p, 0, models, poses);
  FormationMetrics f;
  // 1 m behind a leader it should be spacing_m behind: off by 1 - spacing.
  const double off = 1.0 - p.spacing_m;
  c.after_step(1.0, poses, f);
  EXPECT_NEAR(f.final_error_m, off, 1e-12);
  EXPECT_EQ(f.samples, 0) << "before the settle time";
  c.after_step(2.0, poses, f);
  EXPECT_EQ(f.samples, 1);
  EXPECT_NEAR(f.max_error_m, off, 1e-12);
  EXPECT_NEAR(f.rms_error_m(), off, 1e-12);
}

}  // namespace
}  // namespace formation::sim::detail

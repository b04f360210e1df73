// Closed-loop navigation: the memory variant of the velocity-potential
// navigator against the worlds where the thesis' navigator loops for ever
// (a wall longer than its sensors' window, a trap facing it, a narrow gap
// off the straight line). The sensors, contacts and motion are the
// simulator's own; the worlds are small so the sanitized build stays fast.
#include <gtest/gtest.h>

#include "formation/control/velocity_potential.hpp"
#include "formation/sim/simulation.hpp"

namespace formation::sim {
namespace {

using geometry::Polygon;
using geometry::Rect;
using geometry::Vec2;

Polygon box(Vec2 lo, Vec2 hi) { return geometry::rect_polygon(Rect{lo, hi}); }

struct Outcome {
  bool arrived = false;
  std::int64_t contacts = 0;
  double path_m = 0.0;
  double clearance_m = 0.0;
};

Outcome drive(std::vector<Polygon> walls, Rect bounds, Vec2 goal, control::NavigatorVariant variant,
              double max_time_s = 300.0) {
  control::VelocityPotentialParams p;
  p.variant = variant;
  std::vector<RobotSetup> robots(1);
  robots[0].name = "x80";
  robots[0].pose = {{0, 0}, 0.0};
  robots[0].goal = Goal{goal, 0.1};
  robots[0].controller = std::make_unique<control::VelocityPotential>(p);
  SimConfig cfg;
  cfg.max_time_s = max_time_s;
  Simulation sim(world::World(std::move(walls), {}, bounds, std::nullopt), std::move(robots), cfg);
  while (!sim.done()) sim.step();
  const RunMetrics& m = sim.metrics();
  return {m.robots[0].arrived, m.obstacle_collisions + m.robot_collisions, m.robots[0].path_length_m,
          m.min_obstacle_clearance_m.value_or(-1.0)};
}

TEST(Navigation, AWallLongerThanTheSensorsSeeIsWalkedRoundNotLoopedInFrontOf) {
  // The wall leaves a way round only 5.5 m to one side of the straight line.
  const std::vector<Polygon> wall{box({5, -8}, {5.2, 5.5})};
  const Rect bounds{{-2, -8}, {12, 8}};
  const Outcome memory = drive(wall, bounds, {10, 0}, control::NavigatorVariant::memory);
  EXPECT_TRUE(memory.arrived);
  EXPECT_EQ(memory.contacts, 0);
  EXPECT_GT(memory.clearance_m, 0.0);
  // Round the wall's end and back: about 15.2 m at best; exploring which
  // way the end lies costs, but not a loop.
  EXPECT_LT(memory.path_m, 2.0 * 15.2);
  // The thesis' navigator runs its figure-eight before the wall.
  const Outcome thesis = drive(wall, bounds, {10, 0}, control::NavigatorVariant::thesis);
  EXPECT_FALSE(thesis.arrived);
}

TEST(Navigation, ATrapFacingTheRobotIsLeftAndRounded) {
  // A U 2.5 m deep, its 3.6 m mouth toward the start, the goal behind it.
  const std::vector<Polygon> trap{box({6, -2}, {6.2, 2}), box({3.5, 1.8}, {6, 2}), box({3.5, -2}, {6, -1.8})};
  const Outcome o = drive(trap, Rect{{-2, -6}, {12, 6}}, {10, 0.3}, control::NavigatorVariant::memory);
  EXPECT_TRUE(o.arrived);
  EXPECT_EQ(o.contacts, 0);
}

TEST(Navigation, AGapBarelyWiderThanTheRobotOffTheStraightLineIsFoundAndPassed) {
  // 0.65 m for a 0.38 m footprint, 3 m to one side.
  const std::vector<Polygon> wall{box({5, -6}, {5.2, 2.7}), box({5, 3.35}, {5.2, 6})};
  const Outcome o = drive(wall, Rect{{-2, -6}, {12, 6}}, {10, 0}, control::NavigatorVariant::memory);
  EXPECT_TRUE(o.arrived);
  EXPECT_EQ(o.contacts, 0);
}

TEST(Navigation, AGoalBesideAWallOrInACornerIsReachedNotCircled) {
  // Goals 0.3 m from a wall's face and from both walls of a corner (the
  // footprint's radius is 0.19 m): the way to them runs into the wall
  // beyond, which must not hold the robot off at arm's length.
  const std::vector<Polygon> corner{box({6, -3}, {6.2, 1.5}), box({3, 1.5}, {6.2, 1.7})};
  const Rect bounds{{-2, -4}, {8, 4}};
  for (const Vec2 goal : {Vec2{5.7, 0.0}, Vec2{5.72, 1.22}}) {
    SCOPED_TRACE(testing::Message() << "goal " << goal.x << "," << goal.y);
    const Outcome o = drive(corner, bounds, goal, control::NavigatorVariant::memory, 120.0);
    EXPECT_TRUE(o.arrived);
    EXPECT_EQ(o.contacts, 0);
  }
}

TEST(Navigation, InTheOpenTheMemoryVariantDrivesAsTheThesisDoes) {
  // Nothing sensed, nothing remembered: the same flow, step for step.
  const Rect bounds{{-20, -20}, {20, 20}};
  const Outcome memory = drive({}, bounds, {8, 3}, control::NavigatorVariant::memory, 60.0);
  const Outcome thesis = drive({}, bounds, {8, 3}, control::NavigatorVariant::thesis, 60.0);
  EXPECT_TRUE(memory.arrived);
  EXPECT_DOUBLE_EQ(memory.path_m, thesis.path_m);
}

}  // namespace
}  // namespace formation::sim

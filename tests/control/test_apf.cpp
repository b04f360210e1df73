#include <gtest/gtest.h>

#include <cmath>

#include "formation/control/apf.hpp"
#include "formation/geometry/angle.hpp"

namespace formation::control {
namespace {

using geometry::deg_to_rad;

Observation one_reading(double bearing_deg, double range_m, geometry::Vec2 goal) {
  Observation obs;
  obs.pose = {{0, 0}, 0.0};
  obs.goal = goal;
  obs.ranges.push_back({{0, 0}, deg_to_rad(bearing_deg), range_m, 2.55, true});
  return obs;
}

TEST(Apf, ForceIsTheNegativeGradientOfEq43AndEq45) {
  ApfParams p;
  Apf apf(p);
  const Observation obs = one_reading(90.0, 0.5, {4, 0});
  const geometry::Vec2 f = apf.force(obs);
  // Attraction zeta (q_goal - q); repulsion eta (1/D - 1/Q*) / D^2 away from the reading.
  EXPECT_NEAR(f.x, p.zeta * 4.0, 1e-9);
  EXPECT_NEAR(f.y, -p.eta * (1.0 / 0.5 - 1.0 / p.influence) / 0.25, 1e-9);
}

TEST(Apf, ForceMatchesAFiniteDifferenceOfThePotential) {
  // U(q) = zeta/2 |q - g|^2 + eta/2 (1/D - 1/Q*)^2 with D the distance to a
  // wall x = 1 seen straight ahead; the force must be -grad U.
  ApfParams p;
  Apf apf(p);
  const geometry::Vec2 goal{3.0, 0.7};
  auto potential = [&](geometry::Vec2 q) {
    const double d = 1.0 - q.x;
    const double rep = d <= p.influence ? 0.5 * p.eta * std::pow(1.0 / d - 1.0 / p.influence, 2) : 0.0;
    return 0.5 * p.zeta * norm2(q - goal) + rep;
  };
  for (double x : {0.2, 0.35, 0.5, 0.7}) {
    Observation obs = one_reading(0.0, 1.0 - x, goal);
    obs.pose.position = {x, 0.1};
    const geometry::Vec2 f = apf.force(obs);
    const double h = 1e-6;
    const double gx = (potential({x + h, 0.1}) - potential({x - h, 0.1})) / (2 * h);
    const double gy = (potential({x, 0.1 + h}) - potential({x, 0.1 - h})) / (2 * h);
    EXPECT_NEAR(f.x, -gx, 1e-4) << x;
    EXPECT_NEAR(f.y, -gy, 1e-4) << x;
  }
}

TEST(Apf, AtTheBalancePointTheRobotStops) {
  // Goal straight ahead beyond a wall: find D where attraction equals repulsion.
  ApfParams p;
  Apf apf(p);
  double lo = 0.05, hi = p.influence;
  const double goal_x = 3.0;
  for (int i = 0; i < 200; ++i) {
    const double d = 0.5 * (lo + hi);
    const double net = apf.force(one_reading(0.0, d, {goal_x, 0})).x;
    (net > 0.0 ? hi : lo) = d;
  }
  const Command c = apf.decide(one_reading(0.0, 0.5 * (lo + hi), {goal_x, 0}));
  EXPECT_NEAR(c.v, 0.0, 1e-6);
  EXPECT_NEAR(c.omega, 0.0, 1e-6);
}

TEST(Apf, DrivesTowardTheGoalInTheOpen) {
  Apf apf;
  Observation obs;
  obs.pose = {{0, 0}, 0.0};
  obs.goal = geometry::Vec2{5, 0};
  const Command c = apf.decide(obs);
  EXPECT_GT(c.v, 0.0);
  EXPECT_NEAR(c.omega, 0.0, 1e-12);
}

}  // namespace
}  // namespace formation::control

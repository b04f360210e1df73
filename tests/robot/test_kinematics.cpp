#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "formation/geometry/angle.hpp"
#include "formation/robot/kinematics.hpp"

namespace formation::robot {
namespace {

using geometry::kPi;
using geometry::Pose2;
using geometry::wrap_angle;

constexpr double kTol = 1e-9;
constexpr int kRandomCases = 20000;

// The textbook arc for omega != 0: centre of turn at distance v/omega.
Pose2 closed_form_arc(const Pose2& p, Twist t, double dt) {
  const double r = t.v / t.omega;
  const double th = p.theta;
  const double th1 = th + t.omega * dt;
  return {{p.position.x + r * (std::sin(th1) - std::sin(th)), p.position.y - r * (std::cos(th1) - std::cos(th))},
          wrap_angle(th1)};
}

void expect_pose_near(const Pose2& got, const Pose2& want, double tol, const char* what, int i) {
  EXPECT_NEAR(got.position.x, want.position.x, tol) << what << " case " << i;
  EXPECT_NEAR(got.position.y, want.position.y, tol) << what << " case " << i;
  // Headings compared as directions, so pi and -pi + tiny are close.
  EXPECT_NEAR(geometry::angle_diff(got.theta, want.theta), 0.0, tol) << what << " case " << i;
}

struct RandomCase {
  Pose2 pose;
  Twist twist;
  double dt;
};

RandomCase random_case(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> coord(-50.0, 50.0);
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  std::uniform_real_distribution<double> speed(-1.5, 1.5);
  std::uniform_real_distribution<double> turn(0.05, 4.0);
  std::uniform_real_distribution<double> step(0.01, 2.0);
  std::bernoulli_distribution negative(0.5);
  const double omega = negative(rng) ? -turn(rng) : turn(rng);
  return {{{coord(rng), coord(rng)}, heading(rng)}, {speed(rng), omega}, step(rng)};
}

TEST(IntegrateArc, EqualsTheClosedFormArc) {
  std::mt19937_64 rng(42);
  for (int i = 0; i < kRandomCases; ++i) {
    const RandomCase c = random_case(rng);
    const Pose2 got = integrate_arc(c.pose, c.twist, c.dt);
    expect_pose_near(got, closed_form_arc(c.pose, c.twist, c.dt), kTol, "arc", i);
    // The distance from the centre of turn is kept.
    const double r = c.twist.v / c.twist.omega;
    const geometry::Vec2 centre = c.pose.position + geometry::Vec2{-std::sin(c.pose.theta), std::cos(c.pose.theta)} * r;
    EXPECT_NEAR(geometry::distance(got.position, centre), std::abs(r), kTol) << "case " << i;
    if (HasFailure()) return;
  }
}

TEST(IntegrateArc, QuarterTurnByHand) {
  // 1 m/s turning left at pi/2 rad/s for 1 s from the origin facing +x:
  // a quarter circle of radius 2/pi, ending facing +y.
  const Pose2 p = integrate_arc({{0, 0}, 0.0}, {1.0, kPi / 2}, 1.0);
  EXPECT_NEAR(p.position.x, 2.0 / kPi, kTol);
  EXPECT_NEAR(p.position.y, 2.0 / kPi, kTol);
  EXPECT_NEAR(p.theta, kPi / 2, kTol);
  // Turning right mirrors it.
  const Pose2 q = integrate_arc({{0, 0}, 0.0}, {1.0, -kPi / 2}, 1.0);
  EXPECT_NEAR(q.position.x, 2.0 / kPi, kTol);
  EXPECT_NEAR(q.position.y, -2.0 / kPi, kTol);
  EXPECT_NEAR(q.theta, -kPi / 2, kTol);
}

TEST(IntegrateArc, StraightLineWhenOmegaIsZero) {
  std::mt19937_64 rng(43);
  for (int i = 0; i < kRandomCases; ++i) {
    RandomCase c = random_case(rng);
    c.twist.omega = 0.0;
    const Pose2 got = integrate_arc(c.pose, c.twist, c.dt);
    const double s = c.twist.v * c.dt;
    const Pose2 want{{c.pose.position.x + s * std::cos(c.pose.theta), c.pose.position.y + s * std::sin(c.pose.theta)},
                     c.pose.theta};
    expect_pose_near(got, want, kTol, "line", i);
    if (HasFailure()) return;
  }
}

TEST(IntegrateArc, TurningOnTheSpotKeepsThePosition) {
  const Pose2 p = integrate_arc({{3, -4}, 1.0}, {0.0, 2.0}, 0.5);
  EXPECT_NEAR(p.position.x, 3.0, kTol);
  EXPECT_NEAR(p.position.y, -4.0, kTol);
  EXPECT_NEAR(p.theta, 2.0, kTol);
}

TEST(IntegrateArc, ContinuousAsOmegaGoesToZero) {
  std::mt19937_64 rng(44);
  for (int i = 0; i < 2000; ++i) {
    RandomCase c = random_case(rng);
    Twist straight = c.twist;
    straight.omega = 0.0;
    const Pose2 line = integrate_arc(c.pose, straight, c.dt);
    for (double omega : {1e-3, 1e-5, 1e-7, -1e-7, 1e-9}) {
      const Pose2 bent = integrate_arc(c.pose, {c.twist.v, omega}, c.dt);
      // The arc leaves the line sideways by about v dt^2 omega / 2.
      const double bound = std::abs(c.twist.v) * c.dt * c.dt * std::abs(omega) * 0.5 + 1e-12;
      ASSERT_LE(geometry::distance(bent.position, line.position), bound) << "case " << i << " omega " << omega;
      ASSERT_NEAR(geometry::angle_diff(bent.theta, line.theta), omega * c.dt, 1e-14) << "case " << i;
    }
    // Either side of where the implementation may switch formulas, the
    // closed form still holds.
    for (double omega : {1.9e-4 / c.dt, 2.1e-4 / c.dt, -2.1e-4 / c.dt, 1e-2}) {
      const Twist t{c.twist.v, omega};
      // The closed form itself loses |v/omega| * 1e-16 to cancellation.
      expect_pose_near(integrate_arc(c.pose, t, c.dt), closed_form_arc(c.pose, t, c.dt), 1e-9, "small omega", i);
    }
    if (HasFailure()) return;
  }
  // w = 1e-7 against w = 0, at 1 m/s for 1 s: 5e-8 m apart at most.
  const Pose2 a = integrate_arc({{0, 0}, 0.3}, {1.0, 1e-7}, 1.0);
  const Pose2 b = integrate_arc({{0, 0}, 0.3}, {1.0, 0.0}, 1.0);
  EXPECT_NEAR(a.position.x, b.position.x, 1e-7);
  EXPECT_NEAR(a.position.y, b.position.y, 1e-7);
}

TEST(IntegrateArc, TwoHalfStepsEqualOneStep) {
  std::mt19937_64 rng(45);
  std::bernoulli_distribution straight(0.1);
  for (int i = 0; i < kRandomCases; ++i) {
    RandomCase c = random_case(rng);
    if (straight(rng)) c.twist.omega = 0.0;
    const Pose2 once = integrate_arc(c.pose, c.twist, c.dt);
    const Pose2 twice = integrate_arc(integrate_arc(c.pose, c.twist, 0.5 * c.dt), c.twist, 0.5 * c.dt);
    expect_pose_near(twice, once, kTol, "half steps", i);
    // And ten tenths.
    Pose2 p = c.pose;
    for (int k = 0; k < 10; ++k) p = integrate_arc(p, c.twist, 0.1 * c.dt);
    expect_pose_near(p, once, kTol, "tenth steps", i);
    if (HasFailure()) return;
  }
}

TEST(IntegrateArc, HeadingIsWrapped) {
  const Pose2 p = integrate_arc({{0, 0}, 3.0}, {0.5, 1.0}, 1.0);
  EXPECT_NEAR(p.theta, 4.0 - geometry::kTwoPi, kTol);
  EXPECT_GT(p.theta, -kPi);
  EXPECT_LE(p.theta, kPi);
  const Pose2 q = integrate_arc({{0, 0}, -3.0}, {0.5, -1.0}, 1.0);
  EXPECT_NEAR(q.theta, -4.0 + geometry::kTwoPi, kTol);
  // Many turns in one long step.
  const Pose2 r = integrate_arc({{0, 0}, 0.0}, {1.0, 3.0}, 100.0);
  EXPECT_GT(r.theta, -kPi);
  EXPECT_LE(r.theta, kPi);
  EXPECT_NEAR(geometry::angle_diff(r.theta, 300.0), 0.0, 1e-9);
  std::mt19937_64 rng(46);
  for (int i = 0; i < kRandomCases; ++i) {
    const RandomCase c = random_case(rng);
    const double th = integrate_arc(c.pose, c.twist, c.dt).theta;
    ASSERT_GT(th, -kPi);
    ASSERT_LE(th, kPi);
  }
}

TEST(ClampTwist, ClipsEachComponentOnItsOwn) {
  const Twist in_range = clamp_twist({0.3, -0.2}, 1.0, 0.5);
  EXPECT_NEAR(in_range.v, 0.3, kTol);
  EXPECT_NEAR(in_range.omega, -0.2, kTol);
  const Twist fast = clamp_twist({2.0, 0.1}, 1.0, 0.5);
  EXPECT_NEAR(fast.v, 1.0, kTol);
  EXPECT_NEAR(fast.omega, 0.1, kTol);  // omega is not scaled down with v
  const Twist back = clamp_twist({-3.0, -4.0}, 1.0, 0.5);
  EXPECT_NEAR(back.v, -1.0, kTol);
  EXPECT_NEAR(back.omega, -0.5, kTol);
  const Twist spin = clamp_twist({0.2, 9.0}, 1.0, 0.5);
  EXPECT_NEAR(spin.v, 0.2, kTol);
  EXPECT_NEAR(spin.omega, 0.5, kTol);
  const Twist edge = clamp_twist({1.0, -0.5}, 1.0, 0.5);
  EXPECT_NEAR(edge.v, 1.0, kTol);
  EXPECT_NEAR(edge.omega, -0.5, kTol);
}

TEST(ArcBetween, InvertsIntegrateArcForRandomTwists) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> v(-1.0, 1.0), w(-3.0, 3.0), c(-5.0, 5.0), a(-3.1, 3.1);
  for (int i = 0; i < 5000; ++i) {
    const geometry::Pose2 from{{c(rng), c(rng)}, a(rng)};
    // Some straight, some on the spot, most both.
    const Twist t{i % 7 == 0 ? 0.0 : v(rng), i % 5 == 0 ? 0.0 : w(rng)};
    const double dt = 0.1;
    const geometry::Pose2 to = integrate_arc(from, t, dt);
    const Twist back = arc_between(from, to, dt);
    ASSERT_NEAR(back.v, t.v, 1e-9) << i;
    ASSERT_NEAR(back.omega, t.omega, 1e-9) << i;
  }
}

TEST(ArcBetween, BackwardsWhenTheNewPoseIsBehind) {
  const Twist t = arc_between({{1.0, 1.0}, 0.0}, {{0.9, 1.0}, 0.0}, 0.5);
  EXPECT_NEAR(t.v, -0.2, 1e-12);
  EXPECT_EQ(t.omega, 0.0);
  const Twist still = arc_between({{1.0, 1.0}, 0.3}, {{1.0, 1.0}, 0.3}, 0.1);
  EXPECT_EQ(still.v, 0.0);
  EXPECT_EQ(still.omega, 0.0);
}

}  // namespace
}  // namespace formation::robot

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "formation/control/leader_follower.hpp"
#include "formation/geometry/angle.hpp"

namespace formation::control {
namespace {

using geometry::angle_diff;
using geometry::Pose2;

// The exact unicycle motion over time h (arc, or line for omega ~ 0).
Pose2 drive(const Pose2& p, double v, double omega, double h) {
  if (std::abs(omega) < 1e-12) return {p.position + v * h * geometry::unit(p.theta), p.theta};
  const double r = v / omega;
  return {{p.position.x + r * (std::sin(p.theta + omega * h) - std::sin(p.theta)),
           p.position.y - r * (std::cos(p.theta + omega * h) - std::cos(p.theta))},
          geometry::wrap_angle(p.theta + omega * h)};
}

TEST(LeaderFollowerModel, RatesMatchFiniteDifferencesOfTheTruePolarCoordinates) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr double kH = 1e-5;
  int checked = 0;
  for (int k = 0; k < 5000; ++k) {
    const Pose2 f{{3 * u(rng), 3 * u(rng)}, geometry::kPi * u(rng)};
    const Pose2 l{{3 * u(rng), 3 * u(rng)}, geometry::kPi * u(rng)};
    if (distance(f.position, l.position) < 0.3) continue;
    const double vf = u(rng), wf = 2 * u(rng), vl = u(rng), wl = 2 * u(rng);
    const PolarState s = polar_state(f, l);
    const PolarState a = polar_state(drive(f, vf, wf, -kH), drive(l, vl, wl, -kH));
    const PolarState b = polar_state(drive(f, vf, wf, kH), drive(l, vl, wl, kH));
    const PolarState r = polar_rates(s, vf, wf, vl, wl);
    // Central differences, O(h^2); the tolerance allows for rounding over 2h.
    const double tol = 1e-5 * (1.0 + 1.0 / s.rho);
    EXPECT_NEAR(r.rho, (b.rho - a.rho) / (2 * kH), tol) << k;
    EXPECT_NEAR(r.alpha, angle_diff(b.alpha, a.alpha) / (2 * kH), tol) << k;
    EXPECT_NEAR(r.psi, angle_diff(b.psi, a.psi) / (2 * kH), tol) << k;
    ++checked;
  }
  EXPECT_GT(checked, 4000);
}

// Closed loop with a prescribed leader: the errors must decay as exp(-k t).
void expect_exponential_decay(double v_l, double omega_l) {
  LeaderFollowerParams p;
  p.k = 0.8;
  p.v_max = 100.0;  // keep the drive limits out of the way of the law itself
  p.omega_max = 100.0;
  const double rho_d = 1.0, alpha_d = 0.3;
  Pose2 leader{{1.0, 0.2}, 0.1};
  Pose2 follower{{-0.2, 0.0}, 0.0};
  const PolarState s0 = polar_state(follower, leader);
  const double e_rho0 = s0.rho - rho_d, e_alpha0 = angle_diff(s0.alpha, alpha_d);
  ASSERT_GT(std::abs(e_rho0), 0.05);
  constexpr double kDt = 1e-4;
  for (int step = 1; step <= 30000; ++step) {
    const Command c = follower_command(polar_state(follower, leader), rho_d, alpha_d, v_l, omega_l, p);
    follower = drive(follower, c.v, c.omega, kDt);
    leader = drive(leader, v_l, omega_l, kDt);
    if (step % 5000 == 0) {
      const double t = step * kDt;
      const PolarState s = polar_state(follower, leader);
      EXPECT_NEAR(s.rho - rho_d, e_rho0 * std::exp(-p.k * t), 2e-3) << "t " << t;
      EXPECT_NEAR(angle_diff(s.alpha, alpha_d), e_alpha0 * std::exp(-p.k * t), 2e-3) << "t " << t;
    }
  }
}

TEST(LeaderFollowerLaw, ErrorsDecayAtRateKBehindAStraightLeader) { expect_exponential_decay(0.5, 0.0); }

TEST(LeaderFollowerLaw, ErrorsDecayAtRateKBehindACirclingLeader) { expect_exponential_decay(0.5, 0.2); }

TEST(LeaderFollowerLaw, SaturationKeepsTheCommandsDirection) {
  LeaderFollowerParams free;
  free.v_max = free.omega_max = 1e9;
  LeaderFollowerParams tight;
  tight.v_max = 0.2;
  tight.omega_max = 0.3;
  const PolarState s{3.0, 0.6, 2.5};
  const Command a = follower_command(s, 1.0, 0.0, 0.4, 0.0, free);
  const Command b = follower_command(s, 1.0, 0.0, 0.4, 0.0, tight);
  EXPECT_LE(std::abs(b.v), tight.v_max + 1e-12);
  EXPECT_LE(std::abs(b.omega), tight.omega_max + 1e-12);
  EXPECT_NEAR(b.v * a.omega, b.omega * a.v, 1e-9);  // parallel in (v, omega)
  EXPECT_GT(b.v * a.v, 0.0);
}

TEST(LeaderFollowerLaw, ALeaderBehindMakesTheFollowerReverse) {
  // The thesis' 180-degree case: the follower faces away from its leader.
  const Pose2 leader{{0.0, 0.0}, 0.0};
  const Pose2 follower{{1.0, 0.0}, 0.0};
  const Command c = follower_command(polar_state(follower, leader), 1.5, geometry::kPi, 0.0, 0.0, {});
  // Too close (1 m of 1.5 m): it must back away from the leader, i.e. drive forward.
  EXPECT_GT(c.v, 0.0);
  const Command d = follower_command(polar_state({{3.0, 0.0}, 0.0}, leader), 1.5, geometry::kPi, 0.0, 0.0, {});
  EXPECT_LT(d.v, 0.0);  // too far: reverse toward it
}

TEST(LeaderFollowerLaw, StaysFiniteWithTheLeaderAbeamOrOnTop) {
  const LeaderFollowerParams p;
  for (const PolarState& s :
       {PolarState{1.0, geometry::kPi / 2, 0.3}, PolarState{1.0, -geometry::kPi / 2, 2.0}, PolarState{0.0, 0.4, 1.0}}) {
    const Command c = follower_command(s, 1.0, 0.0, 0.5, 0.1, p);
    EXPECT_TRUE(std::isfinite(c.v) && std::isfinite(c.omega));
    EXPECT_LE(std::abs(c.v), p.v_max + 1e-12);
    EXPECT_LE(std::abs(c.omega), p.omega_max + 1e-12);
  }
}

}  // namespace
}  // namespace formation::control

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "formation/control/controller.hpp"
#include "formation/control/leader_follower.hpp"
#include "formation/control/velocity_potential.hpp"
#include "formation/geometry/angle.hpp"
#include "formation/robot/kinematics.hpp"

namespace formation::control {
namespace {

using geometry::Pose2;
using geometry::Vec2;

// An observation of a follower at `pose` with no sensors and no
// teammates, told to keep (rho_d, alpha_d) from `reference`.
Observation follower_at(const Pose2& pose, const Pose2& reference, double v_ref, double omega_ref, double rho_d,
                        double alpha_d) {
  Observation o;
  o.dt_s = 0.05;
  o.pose = pose;
  o.radius_m = 0.19;
  o.formation = FormationTarget{reference, v_ref, omega_ref, rho_d, alpha_d};
  return o;
}

// Default parameters but for the stop distance [m].
LeaderFollowerParams stopping_at(double stop_distance) {
  LeaderFollowerParams p;
  p.stop_distance = stop_distance;
  return p;
}

// A follower at the origin heading +x whose target lies far ahead (a law
// that wants full speed forward), or far behind it (full speed reversing).
Observation wants_forward() { return follower_at({{0, 0}, 0.0}, {{5.0, 0.0}, 0.0}, 0.5, 0.0, 1.0, 0.0); }
Observation wants_reverse() {
  // The reference 5 m behind, the slot 1 m ahead of it (alpha_d = pi):
  // 4 m too far, with the reference behind the follower.
  return follower_at({{0, 0}, 0.0}, {{-5.0, 0.0}, 0.0}, 0.0, 0.0, 1.0, geometry::kPi);
}

// ------------------------------------------------------ FormationFollower

TEST(FormationFollower, WithTheLeaderArrivedItDrivesToItsSlotAndStandsThere) {
  // The leader stopped at (0, 0) heading +x, the slot 3 m behind it; the
  // follower at the right distance but 0.45 m to one side, facing away.
  // The leader-frame law only turns there (its alpha error does not depend
  // on the follower's heading); the arrived leader's follower closes in.
  const Pose2 leader{{0, 0}, 0.0};
  const Vec2 slot = desired_position(leader, 3.0, 0.0);
  Pose2 me{{-std::sqrt(9.0 - 0.45 * 0.45), 0.45}, 2.5};
  FormationFollower f({}, {});
  Observation o = follower_at(me, leader, 0.0, 0.0, 3.0, 0.0);
  o.formation->leader_arrived = true;
  for (int i = 0; i < 600 && distance(me.position, slot) > 0.05; ++i) {
    o.pose = me;
    o.time_s = 0.05 * i;
    const Command c = f.decide(o);
    me = robot::integrate_arc(me, {c.v, c.omega}, o.dt_s);
  }
  EXPECT_LE(distance(me.position, slot), 0.05 + 1e-9);
  o.pose = me;
  const Command held = f.decide(o);
  EXPECT_EQ(held.v, 0.0);
  EXPECT_EQ(held.omega, 0.0);
  // Without the flag, the law as it is: the follower turns on the spot.
  FormationFollower law({}, {});
  Observation moving = follower_at({{-std::sqrt(9.0 - 0.45 * 0.45), 0.45}, 2.5}, leader, 0.0, 0.0, 3.0, 0.0);
  const Command turn = law.decide(moving);
  EXPECT_NEAR(turn.v, 0.0, 0.05);
  EXPECT_GT(std::abs(turn.omega), 0.05);
}

TEST(FormationFollower, OnTheLeadersTrailBesideAWallItDrivesAlongTheTrail) {
  // The leader went east along a wall 0.28 m to the follower's left and
  // then north round its end; the slot (3.5 m behind the leader, which
  // faces south) lies beyond the wall, out of sight. The follower heads
  // along the trail, straight on, at speed: the wall beside it is not in
  // its way, and a vortex about it would turn it.
  std::vector<Vec2> trail;
  for (double x = -2.0; x <= 4.0 + 1e-9; x += 0.05) trail.push_back({x, 0.0});
  const Pose2 leader{{4.0, 0.0}, -geometry::kPi / 2};
  Observation o = follower_at({{0, 0}, 0.0}, leader, 0.0, 0.0, 3.5, 0.0);
  o.formation->trail = trail;
  constexpr double kWallY = 0.28;
  for (const double deg : {30.0, 45.0, 60.0, 90.0, 120.0, 150.0}) {
    const double b = geometry::deg_to_rad(deg);
    o.ranges.push_back({{0.0, 0.0}, b, kWallY / std::sin(b), 2.0, true, geometry::deg_to_rad(5.0), 0.0});
  }
  o.ranges.push_back({{0.0, 0.0}, 0.0, 2.0, 2.0, false, geometry::deg_to_rad(5.0), 0.0});
  FormationFollower f({}, {});
  Command c;
  for (int i = 0; i < 5; ++i) {
    o.time_s = 0.05 * i;
    c = f.decide(o);
  }
  EXPECT_GT(c.v, 0.1);
  EXPECT_NEAR(c.omega, 0.0, 1e-6);
}

TEST(FormationFollower, AtItsSlotItMovesAsTheReferenceDoes) {
  FormationFollower f({}, {});
  EXPECT_EQ(f.type(), "leader_follower");
  for (double theta : {0.0, 0.3, -2.0}) {
    for (double alpha_d : {0.0, 0.5, -0.4}) {
      const Pose2 ref{{2.0, -1.0}, theta};
      const Pose2 me{desired_position(ref, 0.75, alpha_d), theta};
      const Observation o = follower_at(me, ref, 0.5, 0.0, 0.75, alpha_d);
      ASSERT_TRUE(o.ranges.empty());
      const Command c = f.decide(o);
      EXPECT_NEAR(c.v, 0.5, 1e-9) << theta << " " << alpha_d;
      EXPECT_NEAR(c.omega, 0.0, 1e-9) << theta << " " << alpha_d;
    }
  }
}

TEST(FormationFollower, WithoutATargetItStands) {
  FormationFollower f({}, {});
  Observation o = wants_forward();
  o.formation.reset();
  o.goal = Vec2{3.0, 1.0};  // a goal alone does not make a follower move
  const Command c = f.decide(o);
  EXPECT_EQ(c.v, 0.0);
  EXPECT_EQ(c.omega, 0.0);
}

TEST(FormationFollower, UnhinderedItDrivesAtItsSpeedLimit) {
  // The reference of the braking tests below, without anything in the way.
  LeaderFollowerParams p;
  FormationFollower f(p, {});
  EXPECT_NEAR(f.decide(wants_forward()).v, p.v_max, 1e-9);
  EXPECT_NEAR(f.decide(wants_reverse()).v, -p.v_max, 1e-9);
}

TEST(FormationFollower, BrakesForATeammateAhead) {
  const LeaderFollowerParams p = stopping_at(0.05);  // the distances below are laid out for it
  FormationFollower f(p, {});
  Observation o = wants_forward();
  o.teammates = {{{0.45, 0.0}, 0.19}};
  const double room = 0.45 - (0.19 + p.stop_distance + 0.19);
  const Command c = f.decide(o);
  EXPECT_LE(c.v, room / p.brake_time + 1e-12);
  EXPECT_GE(c.v, 0.0);  // still closing the remaining gap, not backing off
  // Touching (and overlapping): it never drives on.
  for (double x : {0.38, 0.40, 0.43, 0.30}) {
    o.teammates = {{{x, 0.0}, 0.19}};
    EXPECT_LE(f.decide(o).v, 0.0) << x;
  }
  // Off to the side of the lane it sweeps, a teammate does not brake it.
  o.teammates = {{{0.45, 0.7}, 0.19}};
  EXPECT_NEAR(f.decide(o).v, p.v_max, 1e-9);
  // Nor does one behind it while it drives forward.
  o.teammates = {{{-0.40, 0.0}, 0.19}};
  EXPECT_NEAR(f.decide(o).v, p.v_max, 1e-9);
}

TEST(FormationFollower, BrakesForATeammateBehindWhileReversing) {
  const LeaderFollowerParams p = stopping_at(0.05);  // the distances below are laid out for it
  FormationFollower f(p, {});
  Observation o = wants_reverse();
  o.teammates = {{{-0.45, 0.0}, 0.19}};
  const double room = 0.45 - (0.19 + p.stop_distance + 0.19);
  const Command c = f.decide(o);
  EXPECT_GE(c.v, -room / p.brake_time - 1e-12);
  EXPECT_LE(c.v, 0.0);
  for (double x : {-0.38, -0.40, -0.43}) {
    o.teammates = {{{x, 0.0}, 0.19}};
    const Command d = f.decide(o);
    EXPECT_GE(d.v, 0.0) << x;
    // Blocked with its reference behind it: it turns on the spot toward it.
    EXPECT_DOUBLE_EQ(std::abs(d.omega), p.omega_max) << x;
  }
  // A teammate ahead does not hold it back from reversing.
  o.teammates = {{{0.40, 0.0}, 0.19}};
  EXPECT_NEAR(f.decide(o).v, -p.v_max, 1e-9);
}

TEST(FormationFollower, ARangeReadingAheadStopsIt) {
  const LeaderFollowerParams p = stopping_at(0.05);  // the distances below are laid out for it
  FormationFollower f(p, {});
  Observation o = wants_forward();
  // A sonar on the nose sees something 0.04 m off the footprint: inside
  // stop_distance (0.05 m), so no forward motion at all.
  o.ranges = {RangeObservation{{0.19, 0.0}, 0.0, 0.04, 2.55, true}};
  EXPECT_LE(f.decide(o).v, 0.0);
  // At 0.06 m there is 0.01 m of room left: v <= 0.01 / brake_time.
  o.ranges[0].range_m = 0.06;
  EXPECT_LE(f.decide(o).v, (0.06 - p.stop_distance) / p.brake_time + 1e-12);
  // A reading that is no hit is nothing in the way.
  o.ranges[0].hit = false;
  o.ranges[0].range_m = 2.55;
  EXPECT_NEAR(f.decide(o).v, p.v_max, 1e-9);
}

TEST(FormationFollower, BlockedFacingItsSlotItTurnsAwayFromWhatBlocks) {
  // The slot straight ahead, a teammate in the lane ahead and to the right:
  // it stops and turns left on the spot; mirrored, it turns right. The
  // turn keeps its direction while it is blocked.
  const LeaderFollowerParams p;
  for (double side : {1.0, -1.0}) {
    FormationFollower f(p, {});
    Observation o = wants_forward();
    o.teammates = {{{0.3, -0.2 * side}, 0.19}};
    const Command c = f.decide(o);
    EXPECT_EQ(c.v, 0.0);
    EXPECT_DOUBLE_EQ(c.omega, side * p.omega_max);
    o.teammates = {{{0.3, 0.2 * side}, 0.19}};  // now on the other side, still blocking
    EXPECT_DOUBLE_EQ(f.decide(o).omega, side * p.omega_max);
  }
}

TEST(FormationFollower, BlockedNotFacingItsSlotItTurnsToFaceIt) {
  // Slot to its left (90 deg), something touching ahead: it turns left.
  const LeaderFollowerParams p;
  FormationFollower f(p, {});
  Observation o = follower_at({{0, 0}, 0.0}, {{0.0, 5.0}, geometry::kPi / 2}, 0.0, 0.0, 1.0, 0.0);
  o.teammates = {{{0.39, 0.0}, 0.19}};
  const Command c = f.decide(o);
  EXPECT_EQ(c.v, 0.0);
  EXPECT_DOUBLE_EQ(c.omega, p.omega_max);
}

TEST(FormationFollower, RemembersAnObstacleThatLeavesItsSensorsView) {
  // An obstacle 0.1 m off the nose at t = 0; at t = 0.1 s no sensor reads
  // it (it could have passed into a blind sector). With hit_memory the
  // follower still brakes for it; without, it drives on at full speed.
  auto second_v = [](double memory) {
    LeaderFollowerParams p;
    p.hit_memory = memory;
    FormationFollower f(p, {});
    Observation o = wants_forward();
    o.ranges = {RangeObservation{{0.19, 0.0}, 0.0, 0.1, 2.55, true, 0.17, 0.08}};
    f.decide(o);
    o.time_s = 0.1;
    o.ranges[0].hit = false;
    o.ranges[0].range_m = 2.55;
    return f.decide(o).v;
  };
  const LeaderFollowerParams p;
  EXPECT_LE(second_v(p.hit_memory), (0.1 - p.stop_distance) / p.brake_time + 1e-12);
  EXPECT_NEAR(second_v(0.0), p.v_max, 1e-9);
}

TEST(FormationFollower, DoesNotRememberAReadingOfATeammate) {
  // A teammate 0.4 m ahead is read by the nose sonar; a period later it has
  // gone (its footprint is elsewhere). Nothing is left in the lane.
  const LeaderFollowerParams p;
  FormationFollower f(p, {});
  Observation o = wants_forward();
  o.ranges = {RangeObservation{{0.19, 0.0}, 0.0, 0.21, 2.55, true, 0.17, 0.08}};
  o.teammates = {{{0.59, 0.0}, 0.19}};
  f.decide(o);
  o.time_s = 0.1;
  o.ranges[0].hit = false;
  o.ranges[0].range_m = 2.55;
  o.teammates = {{{0.0, 3.0}, 0.19}};
  EXPECT_NEAR(f.decide(o).v, p.v_max, 1e-9);
}

TEST(FormationFollower, AReadingAtTheSensorsMinimumIsTakenAsTouching) {
  // The infrared reads its minimum (0.1 m) for anything nearer: the
  // follower must not creep on as if it had 0.1 m of room.
  const LeaderFollowerParams p;
  FormationFollower f(p, {});
  Observation o = wants_forward();
  o.ranges = {RangeObservation{{0.17, 0.04}, 0.17, 0.1, 0.8, true, 0.087, 0.1}};
  EXPECT_LE(f.decide(o).v, 0.0);
}

TEST(FormationFollower, ArrivesAndHoldsItsSlotBehindACirclingLeader) {
  // A leader on a circle (v 0.4, omega 0.1: radius 4 m) and one follower
  // told rho_d 1, alpha_d 0.5 rad, starting near its slot. In the leader's
  // frame the slot is held; with the thesis' bearing (leader_frame false)
  // the follower lags with its own heading.
  auto final_error = [](bool leader_frame) {
    LeaderFollowerParams p;
    p.leader_frame = leader_frame;
    FormationFollower f(p, VelocityPotentialParams{});
    constexpr double kV = 0.4, kOmega = 0.1, kRho = 1.0, kAlpha = 0.5, kDt = 0.05;
    Pose2 leader{{0.0, 0.0}, 0.0};
    Pose2 me{desired_position(leader, kRho, kAlpha) + Vec2{-0.1, 0.15}, 0.1};
    for (int step = 0; step < 600; ++step) {
      Observation o = follower_at(me, leader, kV, kOmega, kRho, kAlpha);
      o.time_s = kDt * static_cast<double>(step);
      o.dt_s = kDt;
      const Command c = f.decide(o);
      EXPECT_TRUE(std::isfinite(c.v) && std::isfinite(c.omega));
      EXPECT_LE(std::abs(c.v), p.v_max + 1e-12);
      EXPECT_LE(std::abs(c.omega), p.omega_max + 1e-12);
      me = robot::integrate_arc(me, {c.v, c.omega}, kDt);
      leader = robot::integrate_arc(leader, {kV, kOmega}, kDt);
    }
    return distance(me.position, desired_position(leader, kRho, kAlpha));
  };
  const double held = final_error(true);
  const double thesis = final_error(false);
  EXPECT_LT(held, 0.05);
  EXPECT_GT(thesis, 0.1);
}

// --------------------------------------------------------- the PD variant

TEST(PdFollowerLaw, WithoutDerivativeGainItIsTheLawOfEq4112) {
  // K_d = 0, K_p = k: with the leader dead ahead (cos alpha = 1) both laws
  // give v = k e_rho - v_l cos psi; omega is the same for any alpha.
  LeaderFollowerParams p;
  p.k = p.k_p = 0.7;
  p.k_d = 0.0;
  p.v_max = p.omega_max = 1e9;
  std::mt19937 rng(7u);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    const double rho = 0.5 + 2.0 * (u(rng) + 1.0);
    const double psi = geometry::kPi * u(rng);
    const double rho_d = 1.0 + 0.5 * u(rng), alpha_d = u(rng), v_l = 0.5 * u(rng);
    const PolarState ahead{rho, 0.0, psi};
    const Command a = follower_command(ahead, rho_d, alpha_d, v_l, 0.0, p);
    const Command b = pd_follower_command(ahead, rho_d, alpha_d, v_l, p);
    EXPECT_NEAR(b.v, a.v, 1e-12) << k;
    EXPECT_NEAR(b.v, p.k * (rho - rho_d) - v_l * std::cos(psi), 1e-12) << k;
    EXPECT_NEAR(b.omega, a.omega, 1e-12) << k;

    // Off the axis (|alpha| < 1 rad keeps cos alpha above its guard) only
    // v's gain term differs: it is not divided by cos alpha.
    const PolarState off{rho, u(rng), psi};
    const Command c = follower_command(off, rho_d, alpha_d, v_l, 0.0, p);
    const Command d = pd_follower_command(off, rho_d, alpha_d, v_l, p);
    const double e_rho = rho - rho_d;
    EXPECT_NEAR(d.v, c.v - p.k * e_rho / std::cos(off.alpha) + p.k * e_rho, 1e-9) << k;
    EXPECT_NEAR(d.omega, c.omega, 1e-9) << k;
  }
}

TEST(PdFollowerLaw, TheDerivativeGainDampsTheRangeTerm) {
  // v's gain term is K_p / (1 + K_d cos alpha) e_rho: with the leader dead
  // ahead and standing, v = K_p e_rho / (1 + K_d).
  LeaderFollowerParams p;
  p.k_p = 0.3;
  p.k_d = 0.3;
  const PolarState s{2.0, 0.0, geometry::kPi};
  const Command c = pd_follower_command(s, 1.0, 0.0, 0.0, p);
  EXPECT_NEAR(c.v, 0.3 * 1.0 / 1.3, 1e-12);
  EXPECT_NEAR(c.omega, 0.0, 1e-12);
}

TEST(PdFollowerLaw, SaturationKeepsTheCommandsDirection) {
  LeaderFollowerParams free;
  free.v_max = free.omega_max = 1e9;
  LeaderFollowerParams tight = free;
  tight.v_max = 0.2;
  tight.omega_max = 0.3;
  for (const PolarState& s : {PolarState{3.0, 0.6, 2.5}, PolarState{4.0, -0.3, 0.2}, PolarState{0.4, 1.0, -2.8}}) {
    const Command a = pd_follower_command(s, 1.0, 0.2, 0.4, free);
    const Command b = pd_follower_command(s, 1.0, 0.2, 0.4, tight);
    ASSERT_TRUE(std::abs(a.v) > tight.v_max || std::abs(a.omega) > tight.omega_max);  // a limit binds
    EXPECT_LE(std::abs(b.v), tight.v_max + 1e-12);
    EXPECT_LE(std::abs(b.omega), tight.omega_max + 1e-12);
    // The binding limit is reached, and the ratio v / omega kept.
    EXPECT_NEAR(std::max(std::abs(b.v) / tight.v_max, std::abs(b.omega) / tight.omega_max), 1.0, 1e-12);
    EXPECT_NEAR(b.v * a.omega, b.omega * a.v, 1e-9);
    EXPECT_GE(b.v * a.v, 0.0);
    EXPECT_GE(b.omega * a.omega, 0.0);
  }
}

TEST(FormationFollower, ThePdLawAlsoHoldsASteadySlot) {
  LeaderFollowerParams p;
  p.pd = true;
  FormationFollower f(p, {});
  // Straight behind a leader driving straight: pd v = K_p/(1+K_d) e_rho + v_l.
  const Pose2 ref{{1.0, 1.0}, 0.8};
  const Pose2 me{desired_position(ref, 1.0, 0.0), 0.8};
  const Command c = f.decide(follower_at(me, ref, 0.3, 0.0, 1.0, 0.0));
  EXPECT_NEAR(c.v, 0.3, 1e-9);
  EXPECT_NEAR(c.omega, 0.0, 1e-9);
}

// ------------------------------------------------------------- the slot

TEST(DesiredPosition, IsRhoBackAlongTheReferenceHeadingPlusAlpha) {
  const Pose2 ref{{1.0, 2.0}, geometry::kPi / 2};  // heading +y
  const Vec2 behind = desired_position(ref, 1.5, 0.0);
  EXPECT_NEAR(behind.x, 1.0, 1e-12);
  EXPECT_NEAR(behind.y, 0.5, 1e-12);
  // Positive alpha_d: behind and to the right (here +x).
  const Vec2 right = desired_position(ref, 1.0, geometry::kPi / 6);
  EXPECT_GT(right.x, 1.0);
  EXPECT_LT(right.y, 2.0);
  EXPECT_NEAR(distance(right, ref.position), 1.0, 1e-12);
  // And it is where the polar state is (rho_d, alpha_d) for the same heading.
  for (double alpha_d : {-1.0, -0.3, 0.0, 0.7, 2.0}) {
    const PolarState s = polar_state({desired_position(ref, 0.8, alpha_d), ref.theta}, ref);
    EXPECT_NEAR(s.rho, 0.8, 1e-12);
    EXPECT_NEAR(geometry::angle_diff(s.alpha, alpha_d), 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace formation::control

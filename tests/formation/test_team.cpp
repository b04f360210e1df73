#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "formation/formation/shapes.hpp"
#include "formation/formation/team.hpp"
#include "formation/geometry/angle.hpp"
#include "formation/geometry/shapes.hpp"

namespace formation::formation {
namespace {

using geometry::deg_to_rad;
using geometry::Pose2;
using geometry::Vec2;

// The window a Team uses by default (FormationParams).
constexpr double kAhead = 2.0;
constexpr double kBehind = 0.5;
constexpr double kSide = 2.0;

// The leader's hit points of a straight passage of the given width centred
// on it: walls at y = +-width/2 for x in 0..2.
std::vector<Vec2> passage(double width_m) {
  std::vector<Vec2> hits;
  for (int i = 0; i <= 8; ++i) {
    const double x = 0.25 * static_cast<double>(i);
    hits.push_back({x, 0.5 * width_m});
    hits.push_back({x, -0.5 * width_m});
  }
  return hits;
}

// The thesis' V angle for a passage (section 9.2).
double v_angle(double width_m, std::size_t robots, double spacing_m) {
  return std::asin((width_m / 4.0) / (static_cast<double>(robots - 1) * spacing_m / 2.0));
}

// ---------------------------------------------------------------- corridor

TEST(Corridor, NearestHitOnEachSideGivesTheWidth) {
  const std::vector<Vec2> hits{{1.0, 0.8}, {1.5, -0.6}};
  const Corridor c = measure_corridor(hits, kAhead, kBehind, kSide);
  ASSERT_TRUE(c.left_m && c.right_m);
  EXPECT_DOUBLE_EQ(*c.left_m, 0.8);
  EXPECT_DOUBLE_EQ(*c.right_m, 0.6);
  ASSERT_TRUE(c.width());
  EXPECT_DOUBLE_EQ(*c.width(), 1.4);
}

TEST(Corridor, TheNearerOfSeveralHitsOnASideCounts) {
  const std::vector<Vec2> hits{{0.5, 1.2}, {1.0, 0.7}, {1.8, 0.9}, {0.2, -1.1}, {-0.3, -0.4}, {1.9, -1.5}};
  const Corridor c = measure_corridor(hits, kAhead, kBehind, kSide);
  ASSERT_TRUE(c.left_m && c.right_m);
  EXPECT_DOUBLE_EQ(*c.left_m, 0.7);
  EXPECT_DOUBLE_EQ(*c.right_m, 0.4);
  EXPECT_DOUBLE_EQ(*c.width(), 1.1);
}

TEST(Corridor, HitsOutsideTheWindowAreIgnored) {
  const std::vector<Vec2> outside{
      {2.1, 0.1},    // too far ahead
      {-0.6, -0.1},  // too far behind
      {1.0, 2.1},    // too far to the left
      {1.0, -2.1},   // too far to the right
  };
  const Corridor none = measure_corridor(outside, kAhead, kBehind, kSide);
  EXPECT_FALSE(none.left_m);
  EXPECT_FALSE(none.right_m);
  EXPECT_FALSE(none.width());

  // The same far hits next to two in the window change nothing.
  std::vector<Vec2> hits = outside;
  hits.push_back({1.0, 0.8});
  hits.push_back({1.5, -0.6});
  const Corridor c = measure_corridor(hits, kAhead, kBehind, kSide);
  ASSERT_TRUE(c.left_m && c.right_m);
  EXPECT_DOUBLE_EQ(*c.left_m, 0.8);
  EXPECT_DOUBLE_EQ(*c.right_m, 0.6);
}

TEST(Corridor, TheWindowsEdgesAreInside) {
  // x in [-behind, ahead], |y| <= side: the bounds themselves count.
  const Corridor a = measure_corridor(std::vector<Vec2>{{kAhead, 1.0}, {-kBehind, -1.5}}, kAhead, kBehind, kSide);
  ASSERT_TRUE(a.left_m && a.right_m);
  EXPECT_DOUBLE_EQ(*a.left_m, 1.0);
  EXPECT_DOUBLE_EQ(*a.right_m, 1.5);
  const Corridor b = measure_corridor(std::vector<Vec2>{{0.0, kSide}, {0.0, -kSide}}, kAhead, kBehind, kSide);
  ASSERT_TRUE(b.width());
  EXPECT_DOUBLE_EQ(*b.width(), 2.0 * kSide);
}

TEST(Corridor, OneSideOnlyIsTakenAsCentred) {
  const Corridor left = measure_corridor(std::vector<Vec2>{{1.0, 0.8}}, kAhead, kBehind, kSide);
  ASSERT_TRUE(left.left_m);
  EXPECT_FALSE(left.right_m);
  ASSERT_TRUE(left.width());
  EXPECT_DOUBLE_EQ(*left.width(), 1.6);

  const Corridor right = measure_corridor(std::vector<Vec2>{{1.5, -0.6}}, kAhead, kBehind, kSide);
  EXPECT_FALSE(right.left_m);
  ASSERT_TRUE(right.right_m);
  EXPECT_DOUBLE_EQ(*right.right_m, 0.6);
  EXPECT_DOUBLE_EQ(*right.width(), 1.2);
}

TEST(Corridor, NoHitsIsOpenTerrain) {
  const Corridor c = measure_corridor(std::vector<Vec2>{}, kAhead, kBehind, kSide);
  EXPECT_FALSE(c.left_m);
  EXPECT_FALSE(c.right_m);
  EXPECT_FALSE(c.width().has_value());
  EXPECT_FALSE(Corridor{}.width().has_value());
}

TEST(Corridor, AHitOnTheAxisCountsAsLeft) {
  const Corridor c = measure_corridor(std::vector<Vec2>{{1.0, 0.0}}, kAhead, kBehind, kSide);
  ASSERT_TRUE(c.left_m);
  EXPECT_DOUBLE_EQ(*c.left_m, 0.0);
  EXPECT_FALSE(c.right_m);
}

TEST(Corridor, EachSideIsTheBruteForceMinimumOverTheWindow) {
  std::mt19937 rng(20240611u);
  std::uniform_real_distribution<double> ux(-1.5, 3.0);
  std::uniform_real_distribution<double> uy(-3.0, 3.0);
  std::uniform_int_distribution<int> count(0, 12);
  int both = 0, none = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<Vec2> hits(static_cast<std::size_t>(count(rng)));
    for (Vec2& h : hits) h = {ux(rng), uy(rng)};
    std::optional<double> left, right;
    for (const Vec2& h : hits) {
      if (h.x < -kBehind || h.x > kAhead || std::abs(h.y) > kSide) continue;
      if (h.y >= 0.0) {
        if (!left || h.y < *left) left = h.y;
      } else {
        if (!right || -h.y < *right) right = -h.y;
      }
    }
    const Corridor c = measure_corridor(hits, kAhead, kBehind, kSide);
    ASSERT_EQ(c.left_m.has_value(), left.has_value()) << trial;
    ASSERT_EQ(c.right_m.has_value(), right.has_value()) << trial;
    if (left) {
      EXPECT_EQ(*c.left_m, *left) << trial;
    }
    if (right) {
      EXPECT_EQ(*c.right_m, *right) << trial;
    }
    if (left && right) {
      ++both;
      EXPECT_DOUBLE_EQ(*c.width(), *left + *right) << trial;
    } else if (left || right) {
      EXPECT_DOUBLE_EQ(*c.width(), 2.0 * (left ? *left : *right)) << trial;
    } else {
      ++none;
      EXPECT_FALSE(c.width()) << trial;
    }
  }
  // The random sets cover both the two-sided and the empty case.
  EXPECT_GT(both, 100);
  EXPECT_GT(none, 10);
}

// ------------------------------------------------------------------- team

// A five-robot V (4 followers, 0.75 m, 30 deg), the leader id 2 at a
// skewed pose and the followers standing exactly on the V's slots, but
// listed in an order unrelated to the slots.
struct VTeam {
  FormationParams p;
  Pose2 leader{{3.0, -1.0}, 0.4};
  std::vector<std::size_t> followers{4, 0, 3, 1};
  // The slot index each follower (in `followers` order) stands on.
  std::vector<std::size_t> stands_on{2, 3, 0, 1};
  std::vector<Pose2> poses;
  std::vector<Slot> slots;

  explicit VTeam(FormationParams params = {}) : p(std::move(params)) {
    p.shape = ShapeKind::v;
    p.spacing_m = 0.75;
    p.angle_rad = deg_to_rad(30.0);
    slots = v_slots(4, p.spacing_m, p.angle_rad);
    poses.assign(5, Pose2{});
    poses[2] = leader;
    for (std::size_t f = 0; f < followers.size(); ++f) {
      poses[followers[f]] = {slot_position(leader, slots[stands_on[f]]), leader.theta};
    }
  }
  Team team() const { return Team(p, 2, followers, poses); }
};

TEST(Team, SlotsGoToTheFollowersStandingOnThemNotByFileOrder) {
  const VTeam v;
  const Team t = v.team();
  EXPECT_EQ(t.leader(), 2u);
  EXPECT_EQ(t.followers(), v.followers);
  EXPECT_EQ(t.shape(), (ShapeState{ShapeKind::v, deg_to_rad(30.0)}));
  for (std::size_t f = 0; f < v.followers.size(); ++f) {
    const std::size_t id = v.followers[f];
    const Slot& s = v.slots[v.stands_on[f]];
    const FollowerTarget target = t.target(id);
    EXPECT_EQ(target.reference, 2u) << "robot " << id;
    EXPECT_NEAR(target.rho_d_m, s.rho_d_m, 1e-12) << "robot " << id;
    EXPECT_NEAR(target.alpha_d_rad, s.alpha_d_rad, 1e-12) << "robot " << id;
    const Vec2 at = t.slot_point(id, v.poses);
    EXPECT_NEAR(at.x, v.poses[id].position.x, 1e-9) << "robot " << id;
    EXPECT_NEAR(at.y, v.poses[id].position.y, 1e-9) << "robot " << id;
  }
}

TEST(Team, WithTheLeaderInFollowersNearerItTakeTheRanksAhead) {
  // A platoon of three behind a leader at the origin heading +x, ranked by
  // slot (the 1st nearest). They come out of a passage in reverse order.
  FormationParams p;
  p.shape = ShapeKind::platoon;
  p.spacing_m = 0.75;
  std::vector<Pose2> poses{{{0, 0}, 0.0}, {{-0.75, 0}, 0.0}, {{-1.5, 0}, 0.0}, {{-2.25, 0}, 0.0}};
  Team t(p, 0, {1, 2, 3}, poses);
  ASSERT_NEAR(t.target(1).rho_d_m, 0.75, 1e-12);
  poses[1].position = {-2.5, 0.0};
  poses[2].position = {-2.0, 0.3};
  poses[3].position = {-1.0, 0.0};
  // One pass from the front: 1 trades with 2, then (now 2nd) with 3.
  t.rerank_from_front(poses);
  EXPECT_NEAR(t.target(2).rho_d_m, 0.75, 1e-12);
  EXPECT_NEAR(t.target(3).rho_d_m, 1.5, 1e-12);
  EXPECT_NEAR(t.target(1).rho_d_m, 2.25, 1e-12);
  // The next: 3 is nearer than 2 and goes ahead; then the order holds.
  t.rerank_from_front(poses);
  EXPECT_NEAR(t.target(3).rho_d_m, 0.75, 1e-12);
  EXPECT_NEAR(t.target(2).rho_d_m, 1.5, 1e-12);
  EXPECT_NEAR(t.target(1).rho_d_m, 2.25, 1e-12);
  // Nearer by less than the margin, nothing trades: two robots about as
  // near as each other do not swap back and forth.
  poses[1].position = {-1.45, 0.0};
  poses[2].position = {-1.55, 0.0};
  t.rerank_from_front(poses);
  EXPECT_NEAR(t.target(2).rho_d_m, 1.5, 1e-12);
  EXPECT_NEAR(t.target(1).rho_d_m, 2.25, 1e-12);
}

TEST(Team, AVTradesRanksBetweenRowsOnlyNotAcrossItsArms) {
  VTeam v;
  Team t = v.team();
  // The two robots of the first row swap places: each is now on the other
  // arm, at the same distance from the leader; no trade.
  std::vector<Pose2> poses = v.poses;
  const std::size_t a = v.followers[2];  // on slot 0
  const std::size_t b = v.followers[3];  // on slot 1
  std::swap(poses[a], poses[b]);
  const FollowerTarget ta = t.target(a);
  t.rerank_from_front(poses);
  EXPECT_NEAR(t.target(a).alpha_d_rad, ta.alpha_d_rad, 1e-12);
  // A robot of the second row standing next to the leader takes the first
  // row's rank it is nearer than.
  const std::size_t c = v.followers[0];                     // on slot 2, second row
  poses[c].position = poses[2].position + Vec2{-0.3, 0.0};  // robot 2 is the leader
  t.rerank_from_front(poses);
  EXPECT_NEAR(t.target(c).rho_d_m, v.p.spacing_m, 1e-12);
}

TEST(Team, APassageNarrowsTheVAtOnce) {
  Team t = VTeam().team();
  t.update(4.0, 1.0, passage(2.5));
  const double expected = v_angle(2.5, 5, 0.75);
  EXPECT_NEAR(geometry::rad_to_deg(expected), 24.62, 0.01);
  EXPECT_EQ(t.shape().kind, ShapeKind::v);
  EXPECT_NEAR(t.shape().angle_rad, expected, 1e-9);
  ASSERT_TRUE(t.corridor().width());
  EXPECT_NEAR(*t.corridor().width(), 2.5, 1e-12);
  ASSERT_EQ(t.reconfigurations().size(), 1u);
  const Reconfiguration& e = t.reconfigurations()[0];
  EXPECT_DOUBLE_EQ(e.time_s, 4.0);
  EXPECT_EQ(e.from, (ShapeState{ShapeKind::v, deg_to_rad(30.0)}));
  EXPECT_EQ(e.to.kind, ShapeKind::v);
  EXPECT_NEAR(e.to.angle_rad, expected, 1e-9);
  EXPECT_NE(e.why.find("passage"), std::string::npos) << e.why;
  // The followers' targets follow the narrower angle at once.
  for (std::size_t id : t.followers()) EXPECT_NEAR(std::abs(t.target(id).alpha_d_rad), expected, 1e-9);
}

TEST(Team, ANarrowPassageMakesAPlatoon) {
  Team t = VTeam().team();
  t.update(1.0, 0.5, passage(1.2));  // asin(0.3 / 1.5) = 11.5 deg < 20 deg
  EXPECT_EQ(t.shape().kind, ShapeKind::platoon);
  ASSERT_EQ(t.reconfigurations().size(), 1u);
  EXPECT_EQ(t.reconfigurations()[0].to.kind, ShapeKind::platoon);
  EXPECT_NE(t.reconfigurations()[0].why.find("passage"), std::string::npos);
  // Single file behind the leader, one spacing per rank.
  std::vector<double> rho;
  for (std::size_t id : t.followers()) {
    const FollowerTarget f = t.target(id);
    EXPECT_EQ(f.reference, 2u);
    EXPECT_DOUBLE_EQ(f.alpha_d_rad, 0.0);
    rho.push_back(f.rho_d_m);
  }
  std::sort(rho.begin(), rho.end());
  EXPECT_EQ(rho, (std::vector<double>{0.75, 1.5, 2.25, 3.0}));
}

TEST(Team, AnObstacleOnOneSideSaysWhichSide) {
  Team t = VTeam().team();
  t.update(1.0, 0.0, std::vector<Vec2>{{1.0, 0.5}, {1.5, 0.6}});  // width 2 * 0.5 = 1.0: platoon
  EXPECT_EQ(t.shape().kind, ShapeKind::platoon);
  ASSERT_EQ(t.reconfigurations().size(), 1u);
  EXPECT_NE(t.reconfigurations()[0].why.find("left"), std::string::npos) << t.reconfigurations()[0].why;
}

TEST(Team, TheShapeReopensOnlyAfterTheReopenDistance) {
  Team t = VTeam().team();
  const ShapeState nominal{ShapeKind::v, deg_to_rad(30.0)};
  t.update(1.0, 5.0, passage(2.5));
  const ShapeState narrowed = t.shape();
  ASSERT_EQ(t.reconfigurations().size(), 1u);
  ASSERT_NE(narrowed, nominal);
  // Clear from odometer 10 m; the default reopen distance is 4 * 0.75 = 3 m.
  t.update(2.0, 10.0, {});
  EXPECT_EQ(t.shape(), narrowed);
  EXPECT_FALSE(t.corridor().width());
  t.update(3.0, 11.5, {});
  t.update(4.0, 12.9, {});
  EXPECT_EQ(t.shape(), narrowed);
  EXPECT_EQ(t.reconfigurations().size(), 1u);
  t.update(5.0, 13.0, {});
  EXPECT_EQ(t.shape(), nominal);
  ASSERT_EQ(t.reconfigurations().size(), 2u);
  const Reconfiguration& e = t.reconfigurations()[1];
  EXPECT_DOUBLE_EQ(e.time_s, 5.0);
  EXPECT_EQ(e.from, narrowed);
  EXPECT_EQ(e.to, nominal);
  // Open terrain from then on: no more events.
  t.update(6.0, 20.0, {});
  EXPECT_EQ(t.reconfigurations().size(), 2u);
}

TEST(Team, TheReopenDistanceCountsFromTheLastNarrowReading) {
  Team t = VTeam().team();
  t.update(1.0, 0.0, passage(1.2));
  ASSERT_EQ(t.shape().kind, ShapeKind::platoon);
  t.update(2.0, 1.0, {});            // clear from 1 m ...
  t.update(3.0, 3.0, passage(1.2));  // ... but narrow again at 3 m
  t.update(4.0, 3.5, {});            // clear from 3.5 m
  t.update(5.0, 6.0, {});            // 5 m after the first clear, 2.5 m after the last
  EXPECT_EQ(t.shape().kind, ShapeKind::platoon);
  EXPECT_EQ(t.reconfigurations().size(), 1u);
  t.update(6.0, 6.5, {});
  EXPECT_EQ(t.shape().kind, ShapeKind::v);
  EXPECT_EQ(t.reconfigurations().size(), 2u);
}

TEST(Team, AnExplicitReopenDistanceIsUsed) {
  FormationParams p;
  p.reopen_distance_m = 1.0;
  Team t = VTeam(p).team();
  t.update(1.0, 0.0, passage(1.2));
  t.update(2.0, 2.0, {});
  t.update(3.0, 2.9, {});
  EXPECT_EQ(t.shape().kind, ShapeKind::platoon);
  t.update(4.0, 3.0, {});
  EXPECT_EQ(t.shape().kind, ShapeKind::v);
}

TEST(Team, TheSameNarrowCorridorIsOneEvent) {
  Team t = VTeam().team();
  for (int k = 0; k < 20; ++k) {
    // Widths a little different each step, all within one angle step.
    const double w = 2.5 + (k % 2 == 0 ? 0.0 : -0.05);
    t.update(0.1 * static_cast<double>(k), 0.05 * static_cast<double>(k), passage(w));
  }
  EXPECT_EQ(t.reconfigurations().size(), 1u);
  EXPECT_NEAR(t.shape().angle_rad, v_angle(2.5, 5, 0.75), 1e-9);

  // Narrower by less than a step (asin(0.55 / 1.5) = 21.5 deg) is no event either ...
  t.update(3.0, 2.0, passage(2.2));
  EXPECT_EQ(t.reconfigurations().size(), 1u);
  EXPECT_NEAR(t.shape().angle_rad, v_angle(2.5, 5, 0.75), 1e-9);
  // ... but a change of kind is (asin(0.475 / 1.5) = 18.5 deg < 20 deg).
  t.update(3.1, 2.1, passage(1.9));
  ASSERT_EQ(t.reconfigurations().size(), 2u);
  EXPECT_EQ(t.shape().kind, ShapeKind::platoon);
}

TEST(Team, WithoutReconfigureTheShapeNeverChanges) {
  FormationParams p;
  p.reconfigure = false;
  Team t = VTeam(p).team();
  const ShapeState nominal = t.shape();
  t.update(1.0, 0.0, passage(1.2));
  t.update(2.0, 1.0, passage(2.5));
  t.update(3.0, 10.0, {});
  EXPECT_EQ(t.shape(), nominal);
  EXPECT_TRUE(t.reconfigurations().empty());
  // The corridor is still measured.
  t.update(4.0, 11.0, passage(1.2));
  ASSERT_TRUE(t.corridor().width());
  EXPECT_NEAR(*t.corridor().width(), 1.2, 1e-12);
  EXPECT_EQ(t.shape(), nominal);
}

TEST(Team, APlatoonKeepsItsShapeInAnyCorridor) {
  FormationParams p;
  p.shape = ShapeKind::platoon;
  std::vector<Pose2> poses{{{0, 0}, 0.0}, {{-0.75, 0}, 0.0}, {{-1.5, 0}, 0.0}};
  Team t(p, 0, {1, 2}, poses);
  t.update(1.0, 0.0, passage(0.6));
  t.update(2.0, 5.0, {});
  EXPECT_EQ(t.shape().kind, ShapeKind::platoon);
  EXPECT_TRUE(t.reconfigurations().empty());
}

// A platoon of three followers standing in file behind leader 0, listed
// out of order: robot 3 first in file, then 1, then 2.
struct PlatoonTeam {
  FormationParams p;
  std::vector<Pose2> poses;
  explicit PlatoonTeam(Reference r) {
    p.shape = ShapeKind::platoon;
    p.spacing_m = 0.75;
    p.reference = r;
    const Pose2 leader{{1.0, 2.0}, -0.7};
    poses = {leader, {}, {}, {}};
    const auto slots = platoon_slots(3, p.spacing_m);
    poses[3] = {slot_position(leader, slots[0]), leader.theta};
    poses[1] = {slot_position(leader, slots[1]), leader.theta};
    poses[2] = {slot_position(leader, slots[2]), leader.theta};
  }
  Team team() const { return Team(p, 0, {1, 2, 3}, poses); }
};

// A two-robot platoon whose leader drives 1 m along +x from the origin and
// then turns on the spot and drives 0.5 m along +y, recorded every 1 cm.
Team after_an_l_turn(Reference r) {
  FormationParams p;
  p.shape = ShapeKind::platoon;
  p.spacing_m = 0.75;
  p.reference = r;
  std::vector<Pose2> poses = {{{0.0, 0.0}, 0.0}, {{-0.75, 0.0}, 0.0}};
  Team t(p, 0, {1}, poses);
  for (int k = 1; k <= 100; ++k) {
    poses[0] = {{0.01 * k, 0.0}, 0.0};
    t.record(poses);
  }
  for (int k = 1; k <= 50; ++k) {
    poses[0] = {{1.0, 0.01 * k}, geometry::kPi / 2};
    t.record(poses);
  }
  return t;
}

TEST(Team, AChainedPlatoonFollowsTheTrailOfTheRobotAhead) {
  // The place 0.75 m back along the leader's path: 0.5 m back down +y,
  // then 0.25 m back along x, at (0.75, 0), not straight behind its
  // present heading.
  std::vector<Pose2> now = {{{1.0, 0.5}, geometry::kPi / 2}, {{0.0, 0.0}, 0.0}};
  const Vec2 chained = after_an_l_turn(Reference::predecessor).slot_point(1, now);
  EXPECT_NEAR(chained.x, 0.75, 0.02);
  EXPECT_NEAR(chained.y, 0.0, 0.02);
  // The thesis' reference: straight back from the leader's heading.
  const Vec2 straight = after_an_l_turn(Reference::leader).slot_point(1, now);
  EXPECT_NEAR(straight.x, 1.0, 1e-9);
  EXPECT_NEAR(straight.y, -0.25, 1e-9);
}

TEST(Team, ATrailIsNotMovedByTurningOnTheSpot) {
  FormationParams p;
  p.shape = ShapeKind::platoon;
  p.reference = Reference::predecessor;
  std::vector<Pose2> poses = {{{0.0, 0.0}, 0.0}, {{-0.75, 0.0}, 0.0}};
  Team t(p, 0, {1}, poses);
  for (int k = 1; k <= 100; ++k) {
    poses[0] = {{0.01 * k, 0.0}, 0.0};
    t.record(poses);
  }
  const Vec2 before = t.slot_point(1, poses);
  for (double theta : {0.5, 1.5, 3.0, -2.0}) {
    poses[0].theta = theta;
    t.record(poses);
    const Vec2 at = t.slot_point(1, poses);
    EXPECT_NEAR(distance(at, before), 0.0, 1e-9) << theta;
  }
}

TEST(Team, APredecessorReferenceChainsThePlatoon) {
  const PlatoonTeam pt(Reference::predecessor);
  const Team t = pt.team();
  // Rank 1 (robot 3) keeps from the leader, rank 2 (robot 1) from rank 1,
  // rank 3 (robot 2) from rank 2, each one spacing back.
  const FollowerTarget r1 = t.target(3), r2 = t.target(1), r3 = t.target(2);
  EXPECT_EQ(r1.reference, 0u);
  EXPECT_EQ(r2.reference, 3u);
  EXPECT_EQ(r3.reference, 1u);
  for (const FollowerTarget& f : {r1, r2, r3}) {
    EXPECT_NEAR(f.rho_d_m, 0.75, 1e-12);
    EXPECT_NEAR(f.alpha_d_rad, 0.0, 1e-12);
  }
  for (std::size_t id : {1u, 2u, 3u}) {
    const Vec2 at = t.slot_point(id, pt.poses);
    EXPECT_NEAR(at.x, pt.poses[id].position.x, 1e-9) << id;
    EXPECT_NEAR(at.y, pt.poses[id].position.y, 1e-9) << id;
  }
}

TEST(Team, ALeaderReferenceCountsSpacingsFromTheLeader) {
  const PlatoonTeam pt(Reference::leader);
  const Team t = pt.team();
  const FollowerTarget r2 = t.target(1);
  EXPECT_EQ(r2.reference, 0u);
  EXPECT_DOUBLE_EQ(r2.rho_d_m, 2.0 * 0.75);
  EXPECT_DOUBLE_EQ(r2.alpha_d_rad, 0.0);
  EXPECT_EQ(t.target(3).reference, 0u);
  EXPECT_DOUBLE_EQ(t.target(3).rho_d_m, 0.75);
  EXPECT_EQ(t.target(2).reference, 0u);
  EXPECT_DOUBLE_EQ(t.target(2).rho_d_m, 3.0 * 0.75);
}

TEST(Team, APredecessorVChainsEachArmToTheSamePlaces) {
  // With every robot on its slot and heading the same way, keeping place
  // from the robot ahead in the arm puts each follower where keeping place
  // from the leader does.
  FormationParams chained;
  chained.reference = Reference::predecessor;
  const VTeam lv, pv(chained);
  const Team by_leader = lv.team(), by_predecessor = pv.team();
  for (std::size_t id : lv.followers) {
    const FollowerTarget f = by_predecessor.target(id);
    EXPECT_DOUBLE_EQ(f.rho_d_m, 0.75) << id;
    EXPECT_NEAR(std::abs(f.alpha_d_rad), deg_to_rad(30.0), 1e-12) << id;
    const Vec2 a = by_leader.slot_point(id, lv.poses);
    const Vec2 b = by_predecessor.slot_point(id, pv.poses);
    EXPECT_NEAR(a.x, b.x, 1e-9) << id;
    EXPECT_NEAR(a.y, b.y, 1e-9) << id;
  }
  // The second pair keeps from the first: the robots on slots 2 and 3
  // (robots 4 and 0) from those on slots 0 and 1 (robots 3 and 1).
  EXPECT_EQ(by_predecessor.target(4).reference, 3u);
  EXPECT_EQ(by_predecessor.target(0).reference, 1u);
  EXPECT_EQ(by_predecessor.target(3).reference, 2u);
  EXPECT_EQ(by_predecessor.target(1).reference, 2u);
}

TEST(Team, CustomSlotsAreTheTargets) {
  FormationParams p;
  p.shape = ShapeKind::custom;
  p.custom = {{1.0, deg_to_rad(45.0)}, {1.0, deg_to_rad(-45.0)}, {2.0, 0.0}};
  const Pose2 leader{{-1.0, 0.5}, 1.2};
  // Robots 1, 2, 3 stand on custom slots 2, 0, 1.
  const std::vector<std::size_t> on{2, 0, 1};
  std::vector<Pose2> poses{leader, {}, {}, {}};
  for (std::size_t i = 0; i < 3; ++i) poses[i + 1] = {slot_position(leader, p.custom[on[i]]), leader.theta};
  const Team t(p, 0, {1, 2, 3}, poses);
  EXPECT_EQ(t.shape().kind, ShapeKind::custom);
  ASSERT_EQ(t.followers().size(), p.custom.size());
  for (std::size_t i = 0; i < 3; ++i) {
    const FollowerTarget f = t.target(i + 1);
    EXPECT_EQ(f.reference, 0u);
    EXPECT_DOUBLE_EQ(f.rho_d_m, p.custom[on[i]].rho_d_m) << i + 1;
    EXPECT_DOUBLE_EQ(f.alpha_d_rad, p.custom[on[i]].alpha_d_rad) << i + 1;
    const Vec2 at = t.slot_point(i + 1, poses);
    EXPECT_NEAR(at.x, poses[i + 1].position.x, 1e-9);
    EXPECT_NEAR(at.y, poses[i + 1].position.y, 1e-9);
  }
}

TEST(Team, ChainedCustomSlotsAreKeptFromThePreviousSlot) {
  FormationParams p;
  p.shape = ShapeKind::custom;
  p.reference = Reference::predecessor;
  p.custom = {{0.8, 0.3}, {0.8, -0.3}, {0.6, 0.0}};
  const Pose2 leader{{0.0, 0.0}, 0.0};
  // Chained places: each slot is taken from the one before.
  std::vector<Vec2> at;
  Pose2 ref = leader;
  for (const Slot& s : p.custom) {
    ref = {slot_position(ref, s), leader.theta};
    at.push_back(ref.position);
  }
  // Robots 1, 2, 3 stand on chained slots 1, 2, 0.
  std::vector<Pose2> poses{leader, {at[1], 0.0}, {at[2], 0.0}, {at[0], 0.0}};
  const Team t(p, 0, {1, 2, 3}, poses);
  EXPECT_EQ(t.target(3).reference, 0u);
  EXPECT_EQ(t.target(1).reference, 3u);
  EXPECT_EQ(t.target(2).reference, 1u);
  EXPECT_DOUBLE_EQ(t.target(1).alpha_d_rad, -0.3);
  EXPECT_DOUBLE_EQ(t.target(2).rho_d_m, 0.6);
  for (std::size_t id : {1u, 2u, 3u}) {
    const Vec2 q = t.slot_point(id, poses);
    EXPECT_NEAR(q.x, poses[id].position.x, 1e-9) << id;
    EXPECT_NEAR(q.y, poses[id].position.y, 1e-9) << id;
  }
}

TEST(Team, ACustomShapeFallsIntoSingleFileWhereItDoesNotFit) {
  FormationParams p;
  p.shape = ShapeKind::custom;
  // Half width 1.0 sin(30 deg) = 0.5 m: it fits corridors of 4 * 0.5 = 2 m.
  p.custom = {{1.0, deg_to_rad(30.0)}, {1.0, deg_to_rad(-30.0)}};
  const Pose2 leader{{0.0, 0.0}, 0.0};
  std::vector<Pose2> poses{
      leader, {slot_position(leader, p.custom[0]), 0.0}, {slot_position(leader, p.custom[1]), 0.0}};
  Team t(p, 0, {1, 2}, poses);
  t.update(1.0, 0.0, passage(2.1));
  EXPECT_EQ(t.shape().kind, ShapeKind::custom);
  EXPECT_TRUE(t.reconfigurations().empty());
  t.update(2.0, 1.0, passage(1.9));
  EXPECT_EQ(t.shape().kind, ShapeKind::platoon);
  ASSERT_EQ(t.reconfigurations().size(), 1u);
  // In file: one spacing per rank from the leader.
  EXPECT_DOUBLE_EQ(t.target(1).alpha_d_rad, 0.0);
  t.update(3.0, 2.0, {});
  t.update(4.0, 2.0 + 2 * 0.75, {});  // reopen: 2 followers * 0.75 m
  EXPECT_EQ(t.shape().kind, ShapeKind::custom);
  EXPECT_EQ(t.reconfigurations().size(), 2u);
}

// ------------------------------------------------------------ at rest

// A platoon of three followers 0.75 m apart whose leader (robot 0) came
// down the y axis from (0, 2) to the origin and turned to face +x, so its
// file points back at a wall the leader sensed along x = -1 (y in [-3, 3]).
struct RestingPlatoon {
  static constexpr double kFootprint = 0.19;
  static constexpr double kMargin = 0.05;
  std::vector<Pose2> poses{{{0.0, 2.0}, -0.5 * geometry::kPi},
                           {{0.0, 2.75}, -0.5 * geometry::kPi},
                           {{0.0, 3.5}, -0.5 * geometry::kPi},
                           {{0.0, 4.25}, -0.5 * geometry::kPi}};
  Team t;

  static FormationParams params(Reference reference) {
    FormationParams p;
    p.shape = ShapeKind::platoon;
    p.spacing_m = 0.75;
    p.reference = reference;
    return p;
  }
  static std::vector<geometry::Circle> wall() {
    std::vector<geometry::Circle> hits;
    for (int k = -60; k <= 60; ++k) hits.push_back({{-1.0, 0.05 * k}, 0.02});
    return hits;
  }
  explicit RestingPlatoon(Reference reference = Reference::leader) : t(params(reference), 0, {1, 2, 3}, poses) {
    for (int k = 1; k <= 40; ++k) {
      for (Pose2& p : poses) p.position.y -= 0.05;
      t.record(poses);
    }
    poses[0].theta = 0.0;
    t.record(poses);
  }
  // The least distance from the wall x = -1 of any slot and of the file
  // between them.
  double file_clearance() const {
    double least = std::numeric_limits<double>::infinity();
    Vec2 ahead = poses[0].position;
    for (std::size_t r = 1; r <= 3; ++r) {
      Vec2 at{};
      for (std::size_t f = 1; f <= 3; ++f) {
        if (std::abs(t.target(f).rho_d_m - 0.75 * static_cast<double>(r)) < 1e-9) at = t.slot_point(f, poses);
      }
      for (const Vec2 q : {ahead, at}) least = std::min(least, std::abs(q.x + 1.0));
      if ((ahead.x + 1.0) * (at.x + 1.0) < 0.0) least = 0.0;  // the way crosses the wall
      ahead = at;
    }
    return least;
  }
};

TEST(Team, AtRestAFilePointedIntoAWallTurnsToTheNearestHeadingClearOfIt) {
  RestingPlatoon rp;
  rp.t.remember(RestingPlatoon::wall());
  ASSERT_LT(rp.file_clearance(), RestingPlatoon::kFootprint);  // the last slot lies beyond the wall
  rp.t.settle(true, RestingPlatoon::kFootprint, RestingPlatoon::kMargin);
  ASSERT_TRUE(rp.t.rest_heading());
  // The last slot, 2.25 m back, keeps 0.24 m from the wall only at
  // |heading| >= acos(0.76 / 2.25) = 70.3 deg; in 5 degree steps, 75.
  EXPECT_NEAR(std::abs(*rp.t.rest_heading()), deg_to_rad(75.0), 1e-9);
  EXPECT_GE(rp.file_clearance(), RestingPlatoon::kFootprint + RestingPlatoon::kMargin);
  // The targets turn with the slots: each follower's bearing of the leader
  // is its nominal one plus the turn.
  for (std::size_t f = 1; f <= 3; ++f) {
    EXPECT_NEAR(rp.t.target(f).alpha_d_rad, geometry::wrap_angle(*rp.t.rest_heading()), 1e-9) << f;
  }
  // Chosen once: what is sensed later does not turn it again.
  const double rest = *rp.t.rest_heading();
  std::vector<geometry::Circle> more;
  for (int k = -20; k <= 20; ++k) more.push_back({{0.05 * k, -1.0}, 0.02});
  rp.t.remember(more);
  rp.t.settle(true, RestingPlatoon::kFootprint, RestingPlatoon::kMargin);
  EXPECT_DOUBLE_EQ(*rp.t.rest_heading(), rest);
  // With the leader gone from its goal the slots follow its heading again.
  rp.t.settle(false, RestingPlatoon::kFootprint, RestingPlatoon::kMargin);
  EXPECT_FALSE(rp.t.rest_heading());
  EXPECT_NEAR(rp.t.target(1).alpha_d_rad, 0.0, 1e-12);
}

TEST(Team, AtRestTheLeadersOwnHeadingStandsWhereNothingSurelyBlocksIt) {
  // Nothing sensed: the slots stay where the leader's heading puts them.
  RestingPlatoon open;
  open.t.settle(true, RestingPlatoon::kFootprint, RestingPlatoon::kMargin);
  ASSERT_TRUE(open.t.rest_heading());
  EXPECT_DOUBLE_EQ(*open.t.rest_heading(), 0.0);
  EXPECT_NEAR(open.t.target(3).alpha_d_rad, 0.0, 1e-12);
  // A far echo whose beam may have placed it on the file (its disc reaches
  // it) but need not have: the file stands.
  RestingPlatoon loose;
  loose.t.remember(std::vector<geometry::Circle>{{{-1.5, 0.15}, 0.1}});
  loose.t.settle(true, RestingPlatoon::kFootprint, RestingPlatoon::kMargin);
  EXPECT_DOUBLE_EQ(*loose.t.rest_heading(), 0.0);
  // The same echo placed surely on it turns the file.
  RestingPlatoon sure;
  sure.t.remember(std::vector<geometry::Circle>{{{-1.5, 0.15}, 0.02}});
  sure.t.settle(true, RestingPlatoon::kFootprint, RestingPlatoon::kMargin);
  EXPECT_NE(*sure.t.rest_heading(), 0.0);
}

TEST(Team, AtRestEchoesWhereTheLeaderDroveDoNotCount) {
  // Besides the wall, echoes strewn along the leader's own way down the y
  // axis, where its footprint has been, and along the axis below it, where
  // it never was. Those below shut the turn to +75 deg (the first slot
  // 0.19 m from them); those on the way, were they counted, would shut
  // every heading (each file starts at the leader, 0.05 m from them).
  RestingPlatoon rp;
  std::vector<geometry::Circle> hits = RestingPlatoon::wall();
  for (int k = 1; k <= 40; ++k) hits.push_back({{0.0, 0.05 * k}, 0.02});
  for (int k = 0; k <= 50; ++k) hits.push_back({{0.0, -0.5 - 0.05 * k}, 0.02});
  rp.t.remember(hits);
  rp.t.settle(true, RestingPlatoon::kFootprint, RestingPlatoon::kMargin);
  ASSERT_TRUE(rp.t.rest_heading());
  EXPECT_NEAR(*rp.t.rest_heading(), deg_to_rad(-75.0), 1e-9);
}

TEST(Team, AChainedShapeDoesNotTurnAtRest) {
  RestingPlatoon rp(Reference::predecessor);
  rp.t.remember(RestingPlatoon::wall());
  rp.t.settle(true, RestingPlatoon::kFootprint, RestingPlatoon::kMargin);
  EXPECT_FALSE(rp.t.rest_heading());
}

}  // namespace
}  // namespace formation::formation

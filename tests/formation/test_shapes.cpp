#include <gtest/gtest.h>

#include <cmath>

#include "formation/control/leader_follower.hpp"
#include "formation/formation/shapes.hpp"
#include "formation/geometry/angle.hpp"

namespace formation::formation {
namespace {

using geometry::deg_to_rad;
using geometry::Pose2;
using geometry::Vec2;

TEST(Shapes, PlatoonAndVSlotsFollowAppendixI) {
  const auto p = platoon_slots(4, 0.75);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_DOUBLE_EQ(p[3].rho_d_m, 3.0);
  EXPECT_DOUBLE_EQ(p[3].alpha_d_rad, 0.0);
  const double a = deg_to_rad(30.0);
  const auto v = v_slots(4, 0.75, a);
  // i = 1, 2, 3, 4: -a at 0.75, +a at 0.75, -a at 1.5, +a at 1.5.
  EXPECT_DOUBLE_EQ(v[0].alpha_d_rad, -a);
  EXPECT_DOUBLE_EQ(v[1].alpha_d_rad, a);
  EXPECT_DOUBLE_EQ(v[1].rho_d_m, 0.75);
  EXPECT_DOUBLE_EQ(v[2].rho_d_m, 1.5);
  EXPECT_DOUBLE_EQ(v[3].alpha_d_rad, a);
}

TEST(Shapes, ASlotIsWhereTheFollowerLawHasZeroError) {
  // At its slot and heading as the leader does, a follower's polar state is (rho_d, alpha_d).
  for (double theta : {0.0, 1.0, -2.5}) {
    const Pose2 leader{{1.0, 2.0}, theta};
    for (const Slot& s : v_slots(5, 0.8, deg_to_rad(25.0))) {
      const Pose2 follower{slot_position(leader, s), theta};
      const control::PolarState ps = control::polar_state(follower, leader);
      EXPECT_NEAR(ps.rho, s.rho_d_m, 1e-12);
      EXPECT_NEAR(geometry::angle_diff(ps.alpha, s.alpha_d_rad), 0.0, 1e-12);
    }
  }
  // And it is behind the leader: positive alpha_d to the right.
  const Vec2 right = slot_position({{0, 0}, 0.0}, {1.0, deg_to_rad(30.0)});
  EXPECT_LT(right.x, 0.0);
  EXPECT_LT(right.y, 0.0);
}

TEST(Shapes, FollowersTakeTheSlotsTheyStartNearNotTheirFileOrder) {
  const Pose2 leader{{0, 0}, 0.0};
  const auto slots = v_slots(4, 1.0, deg_to_rad(30.0));
  // Followers listed in reverse of the slots they stand near (slightly off).
  std::vector<Vec2> followers;
  for (int i = 3; i >= 0; --i) followers.push_back(slot_position(leader, slots[i]) + Vec2{0.05, -0.03});
  const auto got = assign_slots(leader, followers, slots);
  EXPECT_EQ(got, (std::vector<std::size_t>{3, 2, 1, 0}));
}

TEST(Shapes, TheVNarrowsToFitAPassageThenFallsIntoSingleFile) {
  const double max = deg_to_rad(30.0), min = deg_to_rad(8.0);
  // Wide open: the configured angle.
  EXPECT_DOUBLE_EQ(*v_angle_for_width(10.0, 5, 0.75, max, min), max);
  // asin((w/4) / ((n-1) rho / 2)) for w = 1.2, n = 5, rho = 0.75.
  EXPECT_NEAR(*v_angle_for_width(1.2, 5, 0.75, max, min), std::asin(0.3 / 1.5), 1e-12);
  // Narrower than the minimum angle allows: a platoon.
  EXPECT_FALSE(v_angle_for_width(0.3, 5, 0.75, max, min).has_value());
  EXPECT_FALSE(v_angle_for_width(1.0, 1, 0.75, max, min).has_value());
}

}  // namespace
}  // namespace formation::formation

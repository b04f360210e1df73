#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "formation/geometry/angle.hpp"

namespace formation::geometry {
namespace {

// Wrapping subtracts a multiple of 2 pi; for |a| up to ~1e3 the rounding of
// that subtraction stays far below this.
constexpr double kTol = 1e-9;
constexpr int kRandomCases = 20000;

// True when r is in the half-open interval (-pi, pi] that wrap_angle promises.
bool in_wrap_range(double r) { return r > -kPi && r <= kPi; }

// How far (a - r) is from the nearest multiple of 2 pi [rad].
double off_multiple_of_two_pi(double a, double r) {
  const double turns = (a - r) / kTwoPi;
  return std::abs(turns - std::round(turns)) * kTwoPi;
}

TEST(WrapAngle, LeavesValuesInRangeUnchanged) {
  for (double a : {0.0, 0.5, -0.5, 3.0, -3.0, kPi - 1e-12, -kPi + 1e-12}) {
    EXPECT_DOUBLE_EQ(wrap_angle(a), a) << "a = " << a;
  }
}

TEST(WrapAngle, PiStaysPiAndMinusPiBecomesPi) {
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_TRUE(in_wrap_range(wrap_angle(kPi)));
  // -pi is outside the half-open range; it names the same direction as pi.
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_TRUE(in_wrap_range(wrap_angle(-kPi)));
  // Odd multiples of pi name the same direction; the rounded product k * pi
  // may fall a hair either side of it, so only its size is pinned down.
  for (int k : {-7, -5, -3, 3, 5, 7}) {
    const double r = wrap_angle(k * kPi);
    EXPECT_TRUE(in_wrap_range(r)) << "k = " << k << ", r = " << r;
    EXPECT_NEAR(std::abs(r), kPi, kTol) << "k = " << k;
  }
}

TEST(WrapAngle, JustOutsideTheRangeWrapsToTheOtherEnd) {
  constexpr double kStep = 1e-6;
  EXPECT_NEAR(wrap_angle(kPi + kStep), -kPi + kStep, kTol);
  EXPECT_NEAR(wrap_angle(-kPi - kStep), kPi - kStep, kTol);
  EXPECT_TRUE(in_wrap_range(wrap_angle(kPi + kStep)));
  EXPECT_TRUE(in_wrap_range(wrap_angle(-kPi - kStep)));
}

TEST(WrapAngle, MultiplesOfTwoPiWrapToZero) {
  // k * 2pi carries the rounding of the product, up to ~1e-12 for |k| <= 1000.
  constexpr double kProductTol = 1e-11;
  for (int k = -1000; k <= 1000; ++k) {
    const double r = wrap_angle(k * kTwoPi);
    EXPECT_NEAR(r, 0.0, kProductTol) << "k = " << k;
  }
  for (int k = -50; k <= 50; ++k) {
    EXPECT_NEAR(wrap_angle(k * kTwoPi + 1.0), 1.0, kProductTol) << "k = " << k;
    EXPECT_NEAR(wrap_angle(k * kTwoPi - 2.5), -2.5, kProductTol) << "k = " << k;
  }
}

TEST(WrapAngle, HugeValuesStayInRange) {
  // 1e6 turns: the input itself is only known to ~1e-9 rad.
  constexpr double kHugeTol = 1e-8;
  EXPECT_NEAR(wrap_angle(1e6 * kTwoPi + 0.5), 0.5, kHugeTol);
  EXPECT_NEAR(wrap_angle(-1e6 * kTwoPi - 0.5), -0.5, kHugeTol);
  for (double a : {1e10, -1e10, 1e15, -1e15, 1e300, -1e300, 123456789.123}) {
    const double r = wrap_angle(a);
    EXPECT_TRUE(std::isfinite(r)) << "a = " << a;
    EXPECT_TRUE(in_wrap_range(r)) << "a = " << a << ", r = " << r;
  }
}

TEST(WrapAngle, RandomValuesLandInRangeAndDifferByWholeTurns) {
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> any(-1000.0, 1000.0);
  std::uniform_real_distribution<double> near_range(-4.0, 4.0);
  for (int i = 0; i < kRandomCases; ++i) {
    const double a = (i % 2 == 0) ? any(rng) : near_range(rng);
    const double r = wrap_angle(a);
    ASSERT_TRUE(in_wrap_range(r)) << "a = " << a << ", r = " << r;
    ASSERT_LT(off_multiple_of_two_pi(a, r), kTol) << "a = " << a << ", r = " << r;
    // Wrapping twice changes nothing.
    ASSERT_DOUBLE_EQ(wrap_angle(r), r) << "a = " << a;
  }
}

TEST(AngleDiff, SmallestSignedRotation) {
  EXPECT_NEAR(angle_diff(0.3, 0.1), 0.2, kTol);
  EXPECT_NEAR(angle_diff(0.1, 0.3), -0.2, kTol);
  // Across the +-pi seam the short way round is a small positive turn.
  EXPECT_NEAR(angle_diff(-3.1, 3.1), kTwoPi - 6.2, kTol);
  EXPECT_NEAR(angle_diff(3.1, -3.1), 6.2 - kTwoPi, kTol);
  EXPECT_NEAR(angle_diff(kPi, -kPi), 0.0, kTol);
  // Half a turn either way is reported as +pi.
  EXPECT_NEAR(angle_diff(kPi / 2, -kPi / 2), kPi, kTol);
  EXPECT_NEAR(angle_diff(-kPi / 2, kPi / 2), kPi, kTol);
  // Inputs need not be wrapped themselves.
  EXPECT_NEAR(angle_diff(10 * kTwoPi + 0.25, -3 * kTwoPi), 0.25, kTol);
}

TEST(AngleDiff, RandomPairsRotateFromOneToTheOther) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> any(-20.0, 20.0);
  for (int i = 0; i < kRandomCases; ++i) {
    const double to = any(rng);
    const double from = any(rng);
    const double d = angle_diff(to, from);
    ASSERT_TRUE(in_wrap_range(d)) << "to = " << to << ", from = " << from;
    // from + d points the same way as to.
    ASSERT_LT(off_multiple_of_two_pi(to, from + d), kTol) << "to = " << to << ", from = " << from;
    // Reversing the pair reverses the turn, except at exactly half a turn.
    if (std::abs(d) < kPi - 1e-6) {
      ASSERT_NEAR(angle_diff(from, to), -d, kTol);
    }
  }
}

TEST(AngleUnits, DegreesAndRadians) {
  EXPECT_NEAR(deg_to_rad(180.0), kPi, kTol);
  EXPECT_NEAR(deg_to_rad(-45.0), -kPi / 4, kTol);
  EXPECT_NEAR(rad_to_deg(kPi / 2), 90.0, kTol);
  EXPECT_NEAR(rad_to_deg(deg_to_rad(37.5)), 37.5, kTol);
}

}  // namespace
}  // namespace formation::geometry

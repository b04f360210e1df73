#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "random/stream.hpp"

namespace formation::random {
namespace {

TEST(Stream, GaussianHasZeroMeanAndUnitSd) {
  Stream noise(123, 4, static_cast<std::uint64_t>(Purpose::range_noise));
  constexpr int kDraws = 100000;
  double sum = 0.0;
  double sum2 = 0.0;
  int within_one = 0;
  int beyond_three = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double g = noise.gaussian();
    ASSERT_TRUE(std::isfinite(g));
    sum += g;
    sum2 += g * g;
    if (std::abs(g) < 1.0) ++within_one;
    if (std::abs(g) > 3.0) ++beyond_three;
  }
  const double mean = sum / kDraws;
  const double sd = std::sqrt(sum2 / kDraws - mean * mean);
  // Five standard errors: 5 / sqrt(1e5) for the mean, 5 / sqrt(2e5) for the sd.
  EXPECT_NEAR(mean, 0.0, 0.016);
  EXPECT_NEAR(sd, 1.0, 0.012);
  // The shape too: 68.27 % within one sd, 0.27 % beyond three.
  EXPECT_NEAR(static_cast<double>(within_one) / kDraws, 0.6827, 0.0075);
  EXPECT_NEAR(static_cast<double>(beyond_three) / kDraws, 0.0027, 0.001);
}

TEST(Stream, UniformIsInTheUnitInterval) {
  Stream noise(1, 2, 3);
  constexpr int kDraws = 100000;
  double sum = 0.0;
  int low = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double u = noise.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    if (u < 0.1) ++low;
  }
  EXPECT_NEAR(sum / kDraws, 0.5, 0.005);
  EXPECT_NEAR(static_cast<double>(low) / kDraws, 0.1, 0.005);
}

TEST(Stream, StreamsAreDeterministicAndDistinct) {
  Stream a(42, 1, 1);
  Stream b(42, 1, 1);
  Stream other_purpose(42, 1, 2);
  Stream other_robot(42, 2, 1);
  int same_as_purpose = 0;
  int same_as_robot = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = a.next_u64();
    ASSERT_EQ(x, b.next_u64()) << "draw " << i;
    if (x == other_purpose.next_u64()) ++same_as_purpose;
    if (x == other_robot.next_u64()) ++same_as_robot;
  }
  EXPECT_EQ(same_as_purpose, 0);
  EXPECT_EQ(same_as_robot, 0);
}

TEST(Stream, APurposeSeedsAsItsNumberDoes) {
  Stream by_name(7, 3, Purpose::placement);
  Stream by_number(7, 3, static_cast<std::uint64_t>(Purpose::placement));
  for (int i = 0; i < 10; ++i) ASSERT_EQ(by_name.next_u64(), by_number.next_u64());
}

}  // namespace
}  // namespace formation::random

#include <gtest/gtest.h>

#include <vector>

#include "study/stats.hpp"

namespace formation::study {
namespace {

// Hand-computed with z = 1.959964 (z^2 = 3.841459):
// centre = (p + z^2/2n) / (1 + z^2/n),
// half = z / (1 + z^2/n) * sqrt(p (1 - p) / n + z^2 / 4n^2).
constexpr double kTol = 1e-5;

TEST(Wilson, NoTrialsHaveNoInterval) { EXPECT_FALSE(wilson_interval(0, 0).has_value()); }

TEST(Wilson, NoSuccessesStartAtZero) {
  // 0/10: [0, z^2 / (n + z^2)] = [0, 3.841459 / 13.841459].
  const auto ci = *wilson_interval(0, 10);
  EXPECT_EQ(ci.low, 0.0);
  EXPECT_NEAR(ci.high, 0.277533, kTol);
}

TEST(Wilson, AllSuccessesEndAtOne) {
  // 10/10: [n / (n + z^2), 1] = [10 / 13.841459, 1].
  const auto ci = *wilson_interval(10, 10);
  EXPECT_NEAR(ci.low, 0.722467, kTol);
  EXPECT_EQ(ci.high, 1.0);
}

TEST(Wilson, SevenOfTen) {
  // centre 0.892073 / 1.384146 = 0.644494; half 1.416010 * 0.174939 = 0.247715.
  const auto ci = *wilson_interval(7, 10);
  EXPECT_NEAR(ci.low, 0.396778, kTol);
  EXPECT_NEAR(ci.high, 0.892209, kTol);
}

TEST(Wilson, OneOfOneAndHalfOfAHundred) {
  // 1/1: [1 / (1 + z^2), 1].
  EXPECT_NEAR(wilson_interval(1, 1)->low, 0.206549, kTol);
  // 50/100: symmetric about 0.5, half = z / (1 + z^2/n) * sqrt(0.0025 + z^2/40000).
  const auto ci = *wilson_interval(50, 100);
  EXPECT_NEAR(ci.low, 0.403832, kTol);
  EXPECT_NEAR(ci.high, 0.596168, kTol);
}

TEST(Wilson, ContainsTheProportionAndStaysInTheUnitInterval) {
  for (std::size_t n = 1; n <= 60; ++n) {
    for (std::size_t k = 0; k <= n; ++k) {
      const auto ci = *wilson_interval(k, n);
      const double p = static_cast<double>(k) / static_cast<double>(n);
      EXPECT_LE(0.0, ci.low);
      EXPECT_LE(ci.low, p);
      EXPECT_LE(p, ci.high);
      EXPECT_LE(ci.high, 1.0);
    }
  }
}

TEST(Quantile, NoValuesHaveNone) {
  EXPECT_FALSE(quantile({}, 0.5).has_value());
  EXPECT_FALSE(quartiles({}).has_value());
}

TEST(Quantile, OneValueIsEveryQuantile) {
  const std::vector<double> v{4.5};
  const auto q = *quartiles(v);
  EXPECT_EQ(q.q1, 4.5);
  EXPECT_EQ(q.median, 4.5);
  EXPECT_EQ(q.q3, 4.5);
}

TEST(Quantile, InterpolatesBetweenOrderStatistics) {
  // Definition 7: h = (n - 1) p. For 1, 2, 3, 4: h = 0.75, 1.5, 2.25.
  const std::vector<double> v{4.0, 1.0, 3.0, 2.0};
  const auto q = *quartiles(v);
  EXPECT_DOUBLE_EQ(q.q1, 1.75);
  EXPECT_DOUBLE_EQ(q.median, 2.5);
  EXPECT_DOUBLE_EQ(q.q3, 3.25);
  EXPECT_DOUBLE_EQ(*quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(*quantile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(*quantile(v, 0.9), 3.7);
}

TEST(Quantile, OddCountsHitOrderStatistics) {
  // 1..5: h = 1, 2, 3 exactly.
  const std::vector<double> v{5.0, 3.0, 1.0, 4.0, 2.0};
  const auto q = *quartiles(v);
  EXPECT_DOUBLE_EQ(q.q1, 2.0);
  EXPECT_DOUBLE_EQ(q.median, 3.0);
  EXPECT_DOUBLE_EQ(q.q3, 4.0);
  // Three values: 1, 2, 10: q1 at h = 0.5, q3 at h = 1.5.
  const std::vector<double> w{10.0, 1.0, 2.0};
  EXPECT_DOUBLE_EQ(quartiles(w)->q1, 1.5);
  EXPECT_DOUBLE_EQ(quartiles(w)->median, 2.0);
  EXPECT_DOUBLE_EQ(quartiles(w)->q3, 6.0);
}

}  // namespace
}  // namespace formation::study

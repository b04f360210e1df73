#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "formation/geometry/vec2.hpp"
#include "world/separation.hpp"

namespace formation::world {
namespace {

using geometry::Vec2;

constexpr double kInf = std::numeric_limits<double>::infinity();

double brute_force(const std::vector<Vec2>& c, const std::vector<double>& r) {
  double best = kInf;
  for (std::size_t i = 0; i < c.size(); ++i) {
    for (std::size_t j = i + 1; j < c.size(); ++j) {
      if (!std::isfinite(c[i].x) || !std::isfinite(c[i].y) || !std::isfinite(r[i])) continue;
      if (!std::isfinite(c[j].x) || !std::isfinite(c[j].y) || !std::isfinite(r[j])) continue;
      best = std::min(best, distance(c[i], c[j]) - r[i] - r[j]);
    }
  }
  return best;
}

TEST(LeastSeparation, IsExactlyTheBruteForceMinimumOnRandomSets) {
  std::mt19937_64 rng(11);
  LeastSeparation least;  // one, reused, as the plots and the simulation use it
  for (int trial = 0; trial < 400; ++trial) {
    // Dense and sparse, round and long (the sweep turns to the long axis),
    // radii from points to discs wider than their spacing (overlaps).
    const std::size_t n = 2 + rng() % 60;
    const double w = std::pow(10.0, std::uniform_real_distribution<double>(-1.0, 3.0)(rng));
    const double h = w * std::pow(10.0, std::uniform_real_distribution<double>(-2.0, 2.0)(rng));
    std::uniform_real_distribution<double> ux(-w, w), uy(-h, h), ur(0.0, 0.5);
    std::vector<Vec2> c;
    std::vector<double> r;
    for (std::size_t i = 0; i < n; ++i) {
      c.push_back({ux(rng), uy(rng)});
      r.push_back(ur(rng));
    }
    // Some entries a recording may hold: not finite.
    if (trial % 7 == 0) c[rng() % n].x = std::numeric_limits<double>::quiet_NaN();
    if (trial % 11 == 0) r[rng() % n] = kInf;
    EXPECT_EQ(least(c, r), brute_force(c, r)) << "trial " << trial << ", " << n << " discs";
  }
}

TEST(LeastSeparation, FewerThanTwoUsableDiscsHaveNone) {
  LeastSeparation least;
  EXPECT_EQ(least({}, {}), kInf);
  EXPECT_EQ(least(std::vector<Vec2>{{0, 0}}, std::vector<double>{0.2}), kInf);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(least(std::vector<Vec2>{{0, 0}, {nan, 1}}, std::vector<double>{0.2, 0.2}), kInf);
}

TEST(LeastSeparation, OverlappingDiscsAreNegative) {
  LeastSeparation least;
  EXPECT_DOUBLE_EQ(least(std::vector<Vec2>{{0, 0}, {0.3, 0}, {5, 5}}, std::vector<double>{0.19, 0.19, 0.19}), -0.08);
}

}  // namespace
}  // namespace formation::world

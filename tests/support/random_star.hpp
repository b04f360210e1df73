#pragma once

// Random simple polygons for property tests, shared by the geometry and
// world tests.

#include <random>
#include <vector>

#include "formation/geometry/angle.hpp"
#include "formation/geometry/vec2.hpp"

namespace formation::testing {

/// A random star-shaped polygon around centre: sorted angles, each jittered
/// inside its own sector so that consecutive angles are less than pi apart,
/// with radii in [r_min, r_max]. Such a polygon is always simple.
inline std::vector<geometry::Vec2> random_star(std::mt19937_64& rng, geometry::Vec2 centre, double r_min, double r_max,
                                               int max_vertices = 14) {
  std::uniform_int_distribution<int> count(3, max_vertices);
  std::uniform_real_distribution<double> unit01(0.0, 1.0);
  std::uniform_real_distribution<double> radius(r_min, r_max);
  const int n = count(rng);
  // With 3 vertices a full-width jitter could open a gap wider than pi.
  const double jitter = n == 3 ? 0.25 : 0.7;
  const double offset = geometry::kTwoPi * unit01(rng);
  std::vector<geometry::Vec2> v;
  for (int i = 0; i < n; ++i) {
    const double a = offset + (i + 0.5 + jitter * (unit01(rng) - 0.5)) * geometry::kTwoPi / n;
    v.push_back(centre + geometry::unit(a) * radius(rng));
  }
  return v;
}

}  // namespace formation::testing

// make_polygon's O(n log n) simplicity test against the all-pairs one it
// replaced, on random polygons: simple and self-intersecting ones, with
// collinear edges, vertices on other edges and shared points.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "formation/geometry/angle.hpp"
#include "formation/geometry/shapes.hpp"

namespace formation::geometry {
namespace {

// The former O(n^2) acceptance test, kept here as the reference: at least
// 3 finite, distinct vertices, not all on a line, no two non-adjacent edges
// sharing a point, no adjacent edges folding back, non-zero area.
bool brute_force_simple(const std::vector<Vec2>& v) {
  const std::size_t n = v.size();
  if (n < 3) return false;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (v[i] == v[j]) return false;
    }
  }
  double spread = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) spread += std::abs(cross(v[i] - v[0], v[i + 1] - v[0]));
  if (spread <= 2e-12) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const Segment ei{v[i], v[(i + 1) % n]};
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool adjacent = (j == i + 1) || (i == 0 && j == n - 1);
      const Segment ej{v[j], v[(j + 1) % n]};
      if (!adjacent) {
        if (segments_intersect(ei, ej)) return false;
      } else {
        const Vec2 shared = (j == i + 1) ? ei.b : ei.a;
        const Vec2 d1 = ((j == i + 1) ? ei.a : ei.b) - shared;
        const Vec2 d2 = ((j == i + 1) ? ej.b : ej.a) - shared;
        if (cross(d1, d2) == 0.0 && dot(d1, d2) > 0.0) return false;
      }
    }
  }
  return std::abs(signed_area(v)) > 1e-12;
}

std::string describe(const std::vector<Vec2>& v) {
  std::string out;
  for (Vec2 p : v) out += "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ") ";
  return out;
}

// Vertices on a small integer grid: exact arithmetic, and many collinear
// edges, vertices on edges, touching and overlapping edges.
std::vector<Vec2> grid_polygon(std::mt19937_64& rng, std::size_t n, int side) {
  std::uniform_int_distribution<int> coord(0, side);
  std::vector<Vec2> v(n);
  for (Vec2& p : v) p = {static_cast<double>(coord(rng)), static_cast<double>(coord(rng))};
  return v;
}

// A simple polygon: vertices on a grid sorted by angle around a centre
// (a star), sometimes with one vertex moved, which may make it cross.
std::vector<Vec2> star_polygon(std::mt19937_64& rng, std::size_t n, bool disturb) {
  std::uniform_real_distribution<double> radius(1.0, 10.0);
  std::vector<Vec2> v(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double a = kTwoPi * static_cast<double>(k) / static_cast<double>(n);
    const double r = radius(rng);
    v[k] = {std::round(16.0 * r * std::cos(a)), std::round(16.0 * r * std::sin(a))};
  }
  if (disturb) {
    std::uniform_int_distribution<std::size_t> which(0, n - 1);
    std::uniform_int_distribution<int> coord(-160, 160);
    v[which(rng)] = {static_cast<double>(coord(rng)), static_cast<double>(coord(rng))};
  }
  return v;
}

TEST(SimplePolygon, AgreesWithAllPairsOnRandomGridPolygons) {
  std::mt19937_64 rng(2026);
  int simple = 0;
  int not_simple = 0;
  for (int i = 0; i < 20000; ++i) {
    const std::size_t n = 3 + static_cast<std::size_t>(i % 9);
    const std::vector<Vec2> v = grid_polygon(rng, n, i % 3 == 0 ? 3 : 6);
    const bool expected = brute_force_simple(v);
    ASSERT_EQ(try_make_polygon(v).has_value(), expected) << "case " << i << ": " << describe(v);
    (expected ? simple : not_simple)++;
  }
  // Both kinds occur, so the comparison means something.
  EXPECT_GT(simple, 1000);
  EXPECT_GT(not_simple, 1000);
}

TEST(SimplePolygon, AgreesWithAllPairsOnStarsAndDisturbedStars) {
  std::mt19937_64 rng(7);
  int simple = 0;
  int not_simple = 0;
  for (int i = 0; i < 2000; ++i) {
    const std::size_t n = 3 + static_cast<std::size_t>(i % 60);
    const std::vector<Vec2> v = star_polygon(rng, n, i % 2 == 1);
    const bool expected = brute_force_simple(v);
    ASSERT_EQ(try_make_polygon(v).has_value(), expected) << "case " << i << ": " << describe(v);
    (expected ? simple : not_simple)++;
  }
  EXPECT_GT(simple, 500);
  EXPECT_GT(not_simple, 100);
}

// Collinear and touching cases, each beside the brute force's verdict.
TEST(SimplePolygon, DegenerateCasesAgreeWithAllPairs) {
  const std::vector<std::vector<Vec2>> cases = {
      {{0, 0}, {2, 0}, {2, 2}, {1, 0}},                          // a vertex on a non-adjacent edge
      {{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}},                  // a spike touching the base
      {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {0, 1}},                  // collinear consecutive vertices
      {{0, 0}, {2, 0}, {1, 0}, {1, 1}},                          // an edge folding back
      {{0, 0}, {0, 2}, {1, 1}, {0, 1}, {-1, 1}},                 // vertical edges, a vertex on one
      {{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 0}, {1, 3}},          // an edge on another, collinear
      {{0, 0}, {2, 2}, {2, 0}, {0, 2}},                          // a bow tie
      {{0, 0}, {1, 1}, {2, 0}, {2, 2}, {1, 1}, {0, 2}},          // two lobes sharing a point (repeated)
      {{0, 0}, {4, 0}, {4, 4}, {0, 4}, {0, 3}, {2, 2}, {0, 1}},  // a notch, simple
      {{0, 0}, {1, 0}, {1, 1}},                                  // a triangle
  };
  for (const auto& v : cases) {
    EXPECT_EQ(try_make_polygon(v).has_value(), brute_force_simple(v)) << describe(v);
  }
}

// 20,000 vertices: a simple one is accepted, the same with one vertex
// pulled across the polygon refused. The time is printed, not asserted.
TEST(SimplePolygon, TwentyThousandVertices) {
  constexpr std::size_t kN = 20000;
  std::vector<Vec2> v(kN);
  for (std::size_t k = 0; k < kN; ++k) {
    const double a = kTwoPi * static_cast<double>(k) / static_cast<double>(kN);
    const double r = k % 2 == 0 ? 100.0 : 99.0;
    v[k] = {r * std::cos(a), r * std::sin(a)};
  }
  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(try_make_polygon(v).has_value());
  std::vector<Vec2> crossed = v;
  crossed[kN / 2] = {150.0, 0.5};
  EXPECT_FALSE(try_make_polygon(crossed).has_value());
  try {
    make_polygon(crossed);
    ADD_FAILURE() << "a crossed polygon was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cross"), std::string::npos) << e.what();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("two 20,000-vertex polygons checked in %.3f s\n", s);
}

}  // namespace
}  // namespace formation::geometry

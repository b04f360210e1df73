#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "formation/geometry/angle.hpp"
#include "formation/geometry/ray.hpp"
#include "formation/geometry/shapes.hpp"
#include "support/random_star.hpp"

namespace formation::geometry {
namespace {

constexpr double kTol = 1e-9;
constexpr double kInf = std::numeric_limits<double>::infinity();

using ::formation::testing::random_star;

// Where the full line of the ray crosses segment ab, solved by Cramer's rule
// in the test: t along the ray (any sign), u along the segment.
struct LineHit {
  double t;
  double u;
};
std::optional<LineHit> brute_line_hit(const Ray& r, Vec2 a, Vec2 b) {
  const Vec2 e = b - a;
  const double den = -r.direction.x * e.y + r.direction.y * e.x;
  if (std::abs(den) < 1e-14) return std::nullopt;
  const Vec2 w = a - r.origin;
  const double t = (-w.x * e.y + w.y * e.x) / den;
  const double u = (r.direction.x * w.y - r.direction.y * w.x) / den;
  return LineHit{t, u};
}

// Earliest t in [0, max_range] at which the ray meets any polygon edge.
double brute_first_edge_hit(const Ray& r, const std::vector<Vec2>& v) {
  double best = kInf;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto h = brute_line_hit(r, v[i], v[(i + 1) % v.size()]);
    if (h && h->t >= 0.0 && h->t <= r.max_range && h->u >= 0.0 && h->u <= 1.0) best = std::min(best, h->t);
  }
  return best;
}

double boundary_distance(const Polygon& poly, Vec2 p) {
  double best = kInf;
  for (std::size_t i = 0; i < poly.size(); ++i) best = std::min(best, distance(poly.edge(i), p));
  return best;
}

Ray random_ray(std::mt19937_64& rng, double extent, double min_range, double max_range) {
  std::uniform_real_distribution<double> coord(-extent, extent);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> range(min_range, max_range);
  return {{coord(rng), coord(rng)}, unit(angle(rng)), range(rng)};
}

// A random ray aimed roughly at target, so that most of them meet what is there.
Ray aimed_ray(std::mt19937_64& rng, Vec2 target, double extent, double min_range, double max_range) {
  Ray r = random_ray(rng, extent, min_range, max_range);
  std::uniform_real_distribution<double> jitter(-0.6, 0.6);
  r.direction = unit(angle_of(target - r.origin) + jitter(rng));
  return r;
}

TEST(CastRaySegment, PerpendicularHitAndMisses) {
  const Segment s{{3, -1}, {3, 1}};
  const auto t = cast_ray(Ray{{0, 0}, {1, 0}, 10}, s);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 3.0, kTol);
  // Behind, past the ends, out of range.
  EXPECT_FALSE(cast_ray(Ray{{0, 0}, {-1, 0}, 10}, s).has_value());
  EXPECT_FALSE(cast_ray(Ray{{0, 1.5}, {1, 0}, 10}, s).has_value());
  EXPECT_FALSE(cast_ray(Ray{{0, 0}, {1, 0}, 2.9}, s).has_value());
  // Exactly at max range still counts; the segment's end points count.
  EXPECT_TRUE(cast_ray(Ray{{0, 0}, {1, 0}, 3.0}, s).has_value());
  const auto end = cast_ray(Ray{{0, 1}, {1, 0}, 10}, s);
  ASSERT_TRUE(end.has_value());
  EXPECT_NEAR(*end, 3.0, kTol);
  // Origin on the segment.
  const auto on = cast_ray(Ray{{3, 0.5}, {-1, 0}, 10}, s);
  ASSERT_TRUE(on.has_value());
  EXPECT_NEAR(*on, 0.0, kTol);
}

TEST(CastRaySegment, ObliqueHit) {
  const Vec2 d = unit(deg_to_rad(30.0));
  const auto t = cast_ray(Ray{{0, 0}, d, 10}, Segment{{2, -5}, {2, 5}});
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 2.0 / std::cos(deg_to_rad(30.0)), kTol);
}

TEST(CastRaySegment, ParallelAndCollinear) {
  const Ray r{{0, 0}, {1, 0}, 10};
  // Parallel, off the line: never met.
  EXPECT_FALSE(cast_ray(r, Segment{{1, 1}, {5, 1}}).has_value());
  EXPECT_FALSE(cast_ray(r, Segment{{1, -1e-9}, {5, -1e-9}}).has_value());
  // Collinear ahead: met at the nearer end, whichever way the segment runs.
  const auto ahead = cast_ray(r, Segment{{3, 0}, {5, 0}});
  ASSERT_TRUE(ahead.has_value());
  EXPECT_NEAR(*ahead, 3.0, kTol);
  const auto reversed = cast_ray(r, Segment{{5, 0}, {3, 0}});
  ASSERT_TRUE(reversed.has_value());
  EXPECT_NEAR(*reversed, 3.0, kTol);
  // Collinear around the origin: met at once.
  const auto around = cast_ray(r, Segment{{-2, 0}, {2, 0}});
  ASSERT_TRUE(around.has_value());
  EXPECT_NEAR(*around, 0.0, kTol);
  // Collinear behind: never met.
  EXPECT_FALSE(cast_ray(r, Segment{{-5, 0}, {-3, 0}}).has_value());
  // Collinear but beyond range; and reaching into range.
  EXPECT_FALSE(cast_ray(r, Segment{{11, 0}, {12, 0}}).has_value());
  const auto into = cast_ray(r, Segment{{9.5, 0}, {20, 0}});
  ASSERT_TRUE(into.has_value());
  EXPECT_NEAR(*into, 9.5, kTol);
  // The same along y, pointing down.
  const auto down = cast_ray(Ray{{1, 4}, {0, -1}, 10}, Segment{{1, -3}, {1, 1}});
  ASSERT_TRUE(down.has_value());
  EXPECT_NEAR(*down, 3.0, kTol);
}

TEST(CastRaySegment, RandomRaysMatchTheLineSolution) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> coord(-5.0, 5.0);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Ray r = random_ray(rng, 5.0, 0.5, 8.0);
    const Segment s{{coord(rng), coord(rng)}, {coord(rng), coord(rng)}};
    const auto t = cast_ray(r, s);
    const auto h = brute_line_hit(r, s.a, s.b);
    if (!h) continue;  // nearly parallel: covered by the exact cases above
    // Away from the edges of the acceptance region the two must agree.
    constexpr double kMargin = 1e-7;
    const bool clear_hit = h->t > kMargin && h->t < r.max_range - kMargin && h->u > kMargin && h->u < 1 - kMargin;
    const bool clear_miss = h->t < -kMargin || h->t > r.max_range + kMargin || h->u < -kMargin || h->u > 1 + kMargin;
    if (clear_hit) {
      ASSERT_TRUE(t.has_value()) << "case " << i;
      ASSERT_NEAR(*t, h->t, kTol) << "case " << i;
      ASSERT_LT(distance(s, r.at(*t)), kTol) << "case " << i;
      ++hits;
    } else if (clear_miss) {
      ASSERT_FALSE(t.has_value()) << "case " << i << " t = " << *t;
    }
  }
  EXPECT_GT(hits, 1000);
}

TEST(CastRayCircle, HitFromOutside) {
  const Circle c{{5, 0}, 1};
  const auto t = cast_ray(Ray{{0, 0}, {1, 0}, 10}, c);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 4.0, kTol);
  EXPECT_FALSE(cast_ray(Ray{{0, 0}, {-1, 0}, 10}, c).has_value());
  EXPECT_FALSE(cast_ray(Ray{{0, 0}, {0, 1}, 10}, c).has_value());
  EXPECT_FALSE(cast_ray(Ray{{0, 0}, {1, 0}, 3.9}, c).has_value());
  // Beyond the circle, looking back at it.
  const auto back = cast_ray(Ray{{9, 0}, {-1, 0}, 10}, c);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(*back, 3.0, kTol);
}

TEST(CastRayCircle, OriginInsideOrOnTheCircleGivesZero) {
  const Circle c{{1, 1}, 2};
  for (Vec2 d : {Vec2{1, 0}, Vec2{0, -1}, unit(2.0)}) {
    const auto inside = cast_ray(Ray{{1.5, 0.5}, d, 10}, c);
    ASSERT_TRUE(inside.has_value());
    EXPECT_NEAR(*inside, 0.0, kTol);
    const auto on = cast_ray(Ray{{3, 1}, d, 10}, c);
    ASSERT_TRUE(on.has_value());
    EXPECT_NEAR(*on, 0.0, kTol);
  }
}

TEST(CastRayCircle, Tangency) {
  const Circle c{{0, 0}, 1};
  // Grazing the top of the circle.
  const auto t = cast_ray(Ray{{-5, 1}, {1, 0}, 10}, c);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 5.0, kTol);
  // A hair above: missed; a hair below: met close to the tangent point.
  EXPECT_FALSE(cast_ray(Ray{{-5, 1 + 1e-9}, {1, 0}, 10}, c).has_value());
  const auto below = cast_ray(Ray{{-5, 1 - 1e-9}, {1, 0}, 10}, c);
  ASSERT_TRUE(below.has_value());
  constexpr double kNearTangentTol = 1e-3;  // sqrt(2e-9) of chord half-width
  EXPECT_NEAR(*below, 5.0, kNearTangentTol);
  EXPECT_LT(*below, 5.0);
}

TEST(CastRayCircle, RandomRaysMatchTheQuadratic) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> coord(-3.0, 3.0);
  std::uniform_real_distribution<double> radius(0.1, 2.0);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Ray r = random_ray(rng, 6.0, 0.5, 10.0);
    const Circle c{{coord(rng), coord(rng)}, radius(rng)};
    const auto t = cast_ray(r, c);
    const Vec2 m = r.origin - c.center;
    const double b = m.x * r.direction.x + m.y * r.direction.y;
    const double cc = m.x * m.x + m.y * m.y - c.radius * c.radius;
    if (cc <= 0.0) {
      ASSERT_TRUE(t.has_value());
      ASSERT_NEAR(*t, 0.0, kTol);
      continue;
    }
    const double disc = b * b - cc;
    const double near_root = -b - std::sqrt(std::max(disc, 0.0));
    constexpr double kMargin = 1e-6;
    if (disc > kMargin && near_root > 0.0 && near_root < r.max_range - kMargin) {
      ASSERT_TRUE(t.has_value()) << "case " << i;
      ASSERT_NEAR(*t, near_root, kTol) << "case " << i;
      ASSERT_NEAR(std::hypot(r.at(*t).x - c.center.x, r.at(*t).y - c.center.y), c.radius, kTol);
      ++hits;
    } else if (disc < -kMargin || near_root < 0.0 || near_root > r.max_range + kMargin) {
      ASSERT_FALSE(t.has_value()) << "case " << i;
    }
  }
  EXPECT_GT(hits, 1000);
}

TEST(CastRayPolygon, SquareFromOutsideAndInside) {
  const Polygon sq = rect_polygon({{1, 1}, {3, 3}});
  const auto t = cast_ray(Ray{{0, 2}, {1, 0}, 10}, sq);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 1.0, kTol);
  // Aimed at (2, 1), the middle of the bottom side.
  const auto oblique = cast_ray(Ray{{0, 0}, unit(std::atan2(1.0, 2.0)), 10}, sq);
  ASSERT_TRUE(oblique.has_value());
  EXPECT_NEAR(*oblique, std::sqrt(5.0), kTol);
  // Inside: met at once, whatever the direction.
  for (double a : {0.0, 1.0, -2.0, kPi}) {
    const auto in = cast_ray(Ray{{2.5, 1.5}, unit(a), 10}, sq);
    ASSERT_TRUE(in.has_value());
    EXPECT_NEAR(*in, 0.0, kTol);
  }
  // Sliding along a side: met at the near corner.
  const auto along = cast_ray(Ray{{0, 1}, {1, 0}, 10}, sq);
  ASSERT_TRUE(along.has_value());
  EXPECT_NEAR(*along, 1.0, kTol);
  EXPECT_FALSE(cast_ray(Ray{{0, 2}, {-1, 0}, 10}, sq).has_value());
  EXPECT_FALSE(cast_ray(Ray{{0, 2}, {1, 0}, 0.99}, sq).has_value());
}

TEST(CastRayPolygon, RandomStarPolygonsFirstBoundaryPoint) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> coord(-1.0, 1.0);
  int hits = 0;
  int inside = 0;
  int misses = 0;
  for (int k = 0; k < 300; ++k) {
    const Vec2 centre{coord(rng), coord(rng)};
    const auto v = random_star(rng, centre, 0.3, 3.0);
    const auto poly = try_make_polygon(v);
    ASSERT_TRUE(poly.has_value());
    for (int i = 0; i < 40; ++i) {
      const Ray r = i % 2 == 0 ? random_ray(rng, 6.0, 0.5, 10.0) : aimed_ray(rng, centre, 6.0, 0.5, 10.0);
      const auto t = cast_ray(r, *poly);
      if (contains(*poly, r.origin)) {
        ASSERT_TRUE(t.has_value());
        ASSERT_NEAR(*t, 0.0, kTol);
        ++inside;
        continue;
      }
      const double expected = brute_first_edge_hit(r, v);
      if (!t) {
        // A miss only when no edge is met within range (up to grazing rounding).
        ASSERT_TRUE(expected == kInf || expected > r.max_range - 1e-7) << "polygon " << k << " ray " << i;
        ++misses;
        continue;
      }
      ASSERT_LE(*t, r.max_range);
      ASSERT_GE(*t, 0.0);
      ASSERT_LT(boundary_distance(*poly, r.at(*t)), kTol) << "polygon " << k << " ray " << i;
      ASSERT_NEAR(*t, expected, kTol) << "polygon " << k << " ray " << i;
      ++hits;
    }
  }
  EXPECT_GT(hits, 2000);
  EXPECT_GT(inside, 300);
  EXPECT_GT(misses, 2000);
}

TEST(CastRayPolygon, NoBoundaryPointBeforeTheHitByMarching) {
  // Walking the ray in small steps, the signed distance stays positive
  // (outside) until the reported hit, and the hit is on the boundary.
  std::mt19937_64 rng(31337);
  constexpr double kStep = 0.01;
  int checked = 0;
  for (int k = 0; k < 60; ++k) {
    const auto poly = try_make_polygon(random_star(rng, {0.0, 0.0}, 0.3, 2.5));
    ASSERT_TRUE(poly.has_value());
    for (int i = 0; i < 4; ++i) {
      const Ray r = aimed_ray(rng, {0.0, 0.0}, 5.0, 1.0, 8.0);
      if (contains(*poly, r.origin)) continue;
      const auto t = cast_ray(r, *poly);
      const double end = t ? *t : r.max_range;
      for (double s = 0.0; s < end - kStep; s += kStep) {
        ASSERT_GT(signed_distance(*poly, r.at(s)), 0.0) << "polygon " << k << " ray " << i << " s " << s;
      }
      if (t) {
        ASSERT_NEAR(signed_distance(*poly, r.at(*t)), 0.0, kTol);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(CastRayPolygon, MissesWhenOutOfRange) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int k = 0; k < 500; ++k) {
    const auto poly = try_make_polygon(random_star(rng, {0.0, 0.0}, 0.3, 2.0));
    ASSERT_TRUE(poly.has_value());
    // From 10 m away, aimed at the centre: the first hit is at least 8 m away.
    const double a = angle(rng);
    const Vec2 origin = unit(a) * 10.0;
    const Vec2 dir = unit(a + kPi);
    EXPECT_FALSE(cast_ray(Ray{origin, dir, 7.9}, *poly).has_value());
    const auto t = cast_ray(Ray{origin, dir, 20.0}, *poly);
    ASSERT_TRUE(t.has_value());
    EXPECT_GE(*t, 8.0 - kTol);
    // The range cut-off is sharp around the hit distance.
    EXPECT_TRUE(cast_ray(Ray{origin, dir, *t + 1e-6}, *poly).has_value());
    EXPECT_FALSE(cast_ray(Ray{origin, dir, *t - 1e-6}, *poly).has_value());
  }
}

}  // namespace
}  // namespace formation::geometry

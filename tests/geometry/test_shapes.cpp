#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "formation/geometry/angle.hpp"
#include "formation/geometry/shapes.hpp"
#include "support/random_star.hpp"

namespace formation::geometry {
namespace {

constexpr double kTol = 1e-9;
// Sample points this close to an edge are skipped in the inside/outside
// comparison: the two crossing counts may then disagree by rounding alone.
constexpr double kBoundaryMargin = 1e-7;

using ::formation::testing::random_star;

// Distance from p to segment ab, written out independently of the library.
double brute_segment_distance(Vec2 a, Vec2 b, Vec2 p) {
  const Vec2 ab = b - a;
  const double len2 = ab.x * ab.x + ab.y * ab.y;
  const double da = std::hypot(p.x - a.x, p.y - a.y);
  const double db = std::hypot(p.x - b.x, p.y - b.y);
  double best = std::min(da, db);
  if (len2 > 0.0) {
    const double s = ((p.x - a.x) * ab.x + (p.y - a.y) * ab.y) / len2;
    if (s > 0.0 && s < 1.0) best = std::min(best, std::abs(ab.x * (p.y - a.y) - ab.y * (p.x - a.x)) / std::sqrt(len2));
  }
  return best;
}

double brute_boundary_distance(const std::vector<Vec2>& v, Vec2 p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < v.size(); ++i)
    best = std::min(best, brute_segment_distance(v[i], v[(i + 1) % v.size()], p));
  return best;
}

// Inside by the parity of crossings of a ray from p in a fixed, generic
// direction (not the +x ray the library uses), solved edge by edge.
bool brute_inside(const std::vector<Vec2>& v, Vec2 p) {
  const Vec2 d{std::cos(0.7390851332), std::sin(0.7390851332)};
  int crossings = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec2 a = v[i];
    const Vec2 e = v[(i + 1) % v.size()] - a;
    const double den = d.x * e.y - d.y * e.x;
    if (den == 0.0) continue;
    const Vec2 w = a - p;
    const double t = (w.x * e.y - w.y * e.x) / den;
    const double u = (w.x * d.y - w.y * d.x) / den;
    if (t > 0.0 && u >= 0.0 && u < 1.0) ++crossings;
  }
  return crossings % 2 == 1;
}

// What make_polygon says of v; try_make_polygon must refuse it too.
std::string rejection(const std::vector<Vec2>& v) {
  EXPECT_FALSE(try_make_polygon(v).has_value());
  try {
    make_polygon(v);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()), "");
    return e.what();
  }
  ADD_FAILURE() << "make_polygon accepted it";
  return {};
}

TEST(MakePolygon, RejectsFewerThanThreeVertices) {
  EXPECT_NE(rejection({}).find("3 vertices"), std::string::npos);
  EXPECT_NE(rejection({{0, 0}}).find("3 vertices"), std::string::npos);
  EXPECT_NE(rejection({{0, 0}, {1, 0}}).find("3 vertices"), std::string::npos);
}

TEST(MakePolygon, RejectsNonFiniteVertices) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  EXPECT_NE(rejection({{0, 0}, {1, 0}, {kNan, 1}}).find("finite"), std::string::npos);
  EXPECT_NE(rejection({{0, 0}, {1, kInf}, {0, 1}}).find("finite"), std::string::npos);
}

TEST(MakePolygon, RejectsRepeatedVertices) {
  // Adjacent duplicates (a zero-length edge) and a vertex visited twice.
  EXPECT_NE(rejection({{0, 0}, {1, 0}, {1, 0}, {0, 1}}).find("repeated"), std::string::npos);
  EXPECT_NE(rejection({{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {1, 1}}).find("repeated"), std::string::npos);
}

TEST(MakePolygon, RejectsZeroArea) {
  EXPECT_NE(rejection({{0, 0}, {1, 0}, {2, 0}}).find("zero area"), std::string::npos);
  EXPECT_NE(rejection({{0, 0}, {1, 1}, {2, 2}, {3, 3}}).find("zero area"), std::string::npos);
  // Collinear but not on an axis, and tiny.
  EXPECT_NE(rejection({{0, 0}, {1e-7, 2e-7}, {3e-7, 6e-7}}).find("zero area"), std::string::npos);
}

TEST(MakePolygon, RejectsSelfIntersectingBowTie) {
  // Asymmetric, so its signed area is not zero and only the crossing test can catch it.
  const std::vector<Vec2> bow_tie{{0, 0}, {2, 2}, {2, 0}, {0, 1}};
  ASSERT_GT(std::abs(signed_area(bow_tie)), 0.5);
  EXPECT_NE(rejection(bow_tie).find("cross"), std::string::npos);
  // The symmetric bow tie is rejected too (its lobes cancel to zero area).
  rejection({{0, 0}, {1, 1}, {1, 0}, {0, 1}});
}

TEST(MakePolygon, RejectsAVertexTouchingANonAdjacentEdge) {
  // Vertex (2, 0) lies on the first edge: the polygon pinches to a point.
  EXPECT_NE(rejection({{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}}).find("cross"), std::string::npos);
}

TEST(MakePolygon, RejectsEdgesFoldingBack) {
  // The second edge runs back along the first.
  const std::vector<Vec2> folded{{0, 0}, {2, 0}, {1, 0}, {1, 1}};
  ASSERT_GT(std::abs(signed_area(folded)), 0.1);
  EXPECT_NE(rejection(folded).find("overlap"), std::string::npos);
}

TEST(MakePolygon, AcceptsCollinearConsecutiveVertices) {
  // A vertex in the middle of a straight side is harmless.
  const Polygon poly = make_polygon({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}});
  EXPECT_EQ(poly.size(), 5u);
}

TEST(MakePolygon, ClockwiseInputComesBackCounterClockwise) {
  const std::vector<Vec2> cw{{0, 0}, {0, 2}, {3, 2}, {3, 0}};
  ASSERT_LT(signed_area(cw), 0.0);
  const auto poly = try_make_polygon(cw);
  ASSERT_TRUE(poly.has_value());
  EXPECT_NEAR(signed_area(poly->vertices()), 6.0, kTol);
  ASSERT_EQ(poly->size(), 4u);
  // Same vertices, reversed cyclic order.
  for (std::size_t i = 0; i < 4; ++i) {
    const Vec2 a = poly->vertices()[i];
    const Vec2 next = poly->vertices()[(i + 1) % 4];
    const auto it = std::find(cw.begin(), cw.end(), a);
    ASSERT_NE(it, cw.end());
    const std::size_t k = static_cast<std::size_t>(it - cw.begin());
    EXPECT_EQ(next, cw[(k + 3) % 4]);
  }
  // Every edge has the interior on its left.
  for (std::size_t i = 0; i < poly->size(); ++i) {
    const Segment e = poly->edge(i);
    EXPECT_GT(cross(e.b - e.a, Vec2{1.5, 1.0} - e.a), 0.0) << "edge " << i;
  }
}

TEST(MakePolygon, CounterClockwiseInputKeepsItsOrderAndBounds) {
  const std::vector<Vec2> ccw{{-1, -2}, {3, -1}, {2, 4}, {-2, 1}};
  const auto poly = try_make_polygon(ccw);
  ASSERT_TRUE(poly.has_value());
  EXPECT_EQ(poly->vertices(), ccw);
  const Rect b = poly->bounds();
  EXPECT_NEAR(b.min.x, -2.0, kTol);
  EXPECT_NEAR(b.min.y, -2.0, kTol);
  EXPECT_NEAR(b.max.x, 3.0, kTol);
  EXPECT_NEAR(b.max.y, 4.0, kTol);
}

TEST(MakePolygon, RandomStarPolygonsAreAcceptedCounterClockwise) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 500; ++i) {
    std::vector<Vec2> v = random_star(rng, {0.0, 0.0}, 0.2, 3.0);
    if (i % 2 == 1) std::reverse(v.begin(), v.end());
    SCOPED_TRACE(i);
    const Polygon poly = make_polygon(v);
    ASSERT_GT(signed_area(poly.vertices()), 0.0);
    ASSERT_NEAR(signed_area(poly.vertices()), std::abs(signed_area(v)), kTol);
  }
}

TEST(SignedArea, UnitSquareBothWays) {
  EXPECT_NEAR(signed_area({{0, 0}, {1, 0}, {1, 1}, {0, 1}}), 1.0, kTol);
  EXPECT_NEAR(signed_area({{0, 0}, {0, 1}, {1, 1}, {1, 0}}), -1.0, kTol);
  EXPECT_NEAR(signed_area({{5, 5}, {7, 5}, {5, 8}}), 3.0, kTol);
}

TEST(RectPolygon, IsTheRectangleCounterClockwise) {
  const Polygon p = rect_polygon({{1, 2}, {4, 3}});
  ASSERT_EQ(p.size(), 4u);
  EXPECT_NEAR(signed_area(p.vertices()), 3.0, kTol);
  EXPECT_TRUE(contains(p, {2.5, 2.5}));
  EXPECT_FALSE(contains(p, {0.5, 2.5}));
  EXPECT_NEAR(p.bounds().min.x, 1.0, kTol);
  EXPECT_NEAR(p.bounds().max.y, 3.0, kTol);
}

TEST(ContainsAndSignedDistance, Square) {
  const auto sq = try_make_polygon({{0, 0}, {2, 0}, {2, 2}, {0, 2}});
  ASSERT_TRUE(sq.has_value());
  EXPECT_TRUE(contains(*sq, {1, 1}));
  EXPECT_NEAR(signed_distance(*sq, {1, 1}), -1.0, kTol);
  EXPECT_NEAR(signed_distance(*sq, {0.5, 1.2}), -0.5, kTol);
  EXPECT_NEAR(signed_distance(*sq, {1.9, 0.3}), -0.1, kTol);
  EXPECT_FALSE(contains(*sq, {3, 1}));
  EXPECT_NEAR(signed_distance(*sq, {3, 1}), 1.0, kTol);
  EXPECT_NEAR(signed_distance(*sq, {-1, 1.5}), 1.0, kTol);
  // Off a corner, the distance is to the corner.
  EXPECT_FALSE(contains(*sq, {3, 3}));
  EXPECT_NEAR(signed_distance(*sq, {3, 3}), std::sqrt(2.0), kTol);
  EXPECT_NEAR(signed_distance(*sq, {-3, -4}), 5.0, kTol);
  // The boundary counts as inside, at distance 0.
  for (Vec2 p : {Vec2{2, 1}, Vec2{0, 0}, Vec2{1, 2}, Vec2{0, 0.25}, Vec2{2, 2}}) {
    EXPECT_TRUE(contains(*sq, p)) << p.x << ", " << p.y;
    EXPECT_NEAR(signed_distance(*sq, p), 0.0, kTol) << p.x << ", " << p.y;
  }
}

TEST(ContainsAndSignedDistance, ConcaveNotchIsOutside) {
  // A U shape: the notch between the arms is outside, the arms inside.
  const auto u = try_make_polygon({{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}});
  ASSERT_TRUE(u.has_value());
  EXPECT_FALSE(contains(*u, {1.5, 2.0}));
  EXPECT_NEAR(signed_distance(*u, {1.5, 2.0}), 0.5, kTol);
  EXPECT_TRUE(contains(*u, {0.5, 2.0}));
  EXPECT_NEAR(signed_distance(*u, {0.5, 2.0}), -0.5, kTol);
  EXPECT_TRUE(contains(*u, {1.5, 0.5}));
  EXPECT_NEAR(signed_distance(*u, {1.5, 0.5}), -0.5, kTol);
  // Level with the notch's vertices: the crossing count must not double count.
  EXPECT_FALSE(contains(*u, {1.5, 3.0}));
  EXPECT_TRUE(contains(*u, {0.5, 1.0}));
  EXPECT_FALSE(contains(*u, {-0.5, 1.0}));
  EXPECT_FALSE(contains(*u, {4.0, 3.0}));
}

TEST(ContainsAndSignedDistance, RandomStarPolygonsMatchBruteForce) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> coord(-4.0, 4.0);
  int inside = 0;
  int outside = 0;
  for (int k = 0; k < 200; ++k) {
    const Vec2 centre{coord(rng) * 0.25, coord(rng) * 0.25};
    const auto v = random_star(rng, centre, 0.3, 3.0);
    const auto poly = try_make_polygon(v);
    ASSERT_TRUE(poly.has_value()) << "polygon " << k;
    for (int i = 0; i < 100; ++i) {
      const Vec2 p{coord(rng), coord(rng)};
      const double d = brute_boundary_distance(v, p);
      const double sd = signed_distance(*poly, p);
      ASSERT_NEAR(std::abs(sd), d, kTol) << "polygon " << k << ", point " << p.x << ", " << p.y;
      if (d < kBoundaryMargin) continue;
      const bool in = brute_inside(v, p);
      ASSERT_EQ(contains(*poly, p), in) << "polygon " << k << ", point " << p.x << ", " << p.y;
      ASSERT_EQ(sd < 0.0, in) << "polygon " << k << ", point " << p.x << ", " << p.y;
      (in ? inside : outside)++;
    }
    // Vertices and edge midpoints are on the boundary.
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Vec2 mid = (v[i] + v[(i + 1) % v.size()]) * 0.5;
      ASSERT_NEAR(signed_distance(*poly, v[i]), 0.0, kTol);
      ASSERT_NEAR(signed_distance(*poly, mid), 0.0, kTol);
      ASSERT_TRUE(contains(*poly, v[i]));
    }
    // The centre of a star polygon is inside it.
    ASSERT_TRUE(contains(*poly, centre));
  }
  // Both branches were exercised in earnest.
  EXPECT_GT(inside, 2000);
  EXPECT_GT(outside, 2000);
}

TEST(SignedDistance, Circle) {
  const Circle c{{1.0, -2.0}, 0.5};
  EXPECT_NEAR(signed_distance(c, {1.0, -2.0}), -0.5, kTol);
  EXPECT_NEAR(signed_distance(c, {1.25, -2.0}), -0.25, kTol);
  EXPECT_NEAR(signed_distance(c, {1.0, -1.5}), 0.0, kTol);
  EXPECT_NEAR(signed_distance(c, {4.0, 2.0}), 4.5, kTol);
}

TEST(ClosestPoint, MatchesDenseSampling) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> coord(-5.0, 5.0);
  constexpr int kSamples = 2000;
  for (int i = 0; i < 2000; ++i) {
    const Segment s{{coord(rng), coord(rng)}, {coord(rng), coord(rng)}};
    const Vec2 p{coord(rng), coord(rng)};
    const Vec2 q = closest_point(s, p);
    // q lies on the segment.
    ASSERT_NEAR(brute_segment_distance(s.a, s.b, q), 0.0, kTol);
    const double dq = std::hypot(p.x - q.x, p.y - q.y);
    ASSERT_NEAR(distance(s, p), dq, kTol);
    double sampled = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= kSamples; ++k) {
      const Vec2 r = s.a + (s.b - s.a) * (static_cast<double>(k) / kSamples);
      sampled = std::min(sampled, std::hypot(p.x - r.x, p.y - r.y));
    }
    // No sample is nearer, and the nearest sample is within half a step.
    const double half_step = 0.5 * std::hypot(s.b.x - s.a.x, s.b.y - s.a.y) / kSamples;
    ASSERT_LE(dq, sampled + kTol) << "case " << i;
    ASSERT_GE(dq, sampled - half_step - kTol) << "case " << i;
  }
}

TEST(ClosestPoint, EndsInteriorAndDegenerate) {
  const Segment s{{0, 0}, {4, 0}};
  EXPECT_NEAR(closest_point(s, {-3, 2}).x, 0.0, kTol);
  EXPECT_NEAR(closest_point(s, {7, -1}).x, 4.0, kTol);
  const Vec2 mid = closest_point(s, {1.5, 3});
  EXPECT_NEAR(mid.x, 1.5, kTol);
  EXPECT_NEAR(mid.y, 0.0, kTol);
  EXPECT_NEAR(distance(s, {1.5, 3}), 3.0, kTol);
  const Segment point{{2, 2}, {2, 2}};
  EXPECT_NEAR(closest_point(point, {5, 6}).x, 2.0, kTol);
  EXPECT_NEAR(distance(point, {5, 6}), 5.0, kTol);
}

TEST(SegmentsIntersect, CrossingTouchingCollinearAndApart) {
  EXPECT_TRUE(segments_intersect({{0, 0}, {2, 2}}, {{0, 2}, {2, 0}}));
  EXPECT_FALSE(segments_intersect({{0, 0}, {1, 1}}, {{0, 2}, {0.9, 1.1}}));
  // Sharing only an end point, or an end on the other's interior.
  EXPECT_TRUE(segments_intersect({{0, 0}, {1, 0}}, {{1, 0}, {1, 5}}));
  EXPECT_TRUE(segments_intersect({{0, 0}, {2, 0}}, {{1, 0}, {1, 5}}));
  // Collinear: overlapping, touching, apart.
  EXPECT_TRUE(segments_intersect({{0, 0}, {2, 0}}, {{1, 0}, {3, 0}}));
  EXPECT_TRUE(segments_intersect({{0, 0}, {2, 0}}, {{2, 0}, {3, 0}}));
  EXPECT_FALSE(segments_intersect({{0, 0}, {2, 0}}, {{2.5, 0}, {3, 0}}));
  // Parallel, apart.
  EXPECT_FALSE(segments_intersect({{0, 0}, {2, 0}}, {{0, 1}, {2, 1}}));
}

}  // namespace
}  // namespace formation::geometry

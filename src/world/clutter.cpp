#include "world/clutter.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>

#include "formation/geometry/angle.hpp"
#include "world/generated.hpp"

namespace formation::world {

using detail::to_mm;
using geometry::Polygon;
using geometry::Vec2;

namespace {

constexpr int kMinVertices = 3;
constexpr int kMaxVertices = 6;
constexpr double kClutterMinArea = 0.01;  // coverage closer than this [m^2] to its target is done
constexpr std::size_t kClutterMaxMisses = 2000;

// Squared distance from p to segment s [m^2]: without the square root, as
// these tests run for every draw of every obstacle and footprint.
double distance2(const geometry::Segment& s, Vec2 p) {
  const Vec2 d = s.b - s.a;
  const double len2 = norm2(d);
  const double t = len2 > 0.0 ? std::clamp(dot(p - s.a, d) / len2, 0.0, 1.0) : 0.0;
  return norm2(p - (s.a + t * d));
}

// Whether p is inside the convex polygon or on its boundary (vertices
// counter-clockwise): left of or on every edge.
bool inside_convex(const Polygon& poly, Vec2 p) {
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const geometry::Segment e = poly.edge(i);
    if (cross(e.b - e.a, p - e.a) < 0.0) return false;
  }
  return true;
}

// Whether every vertex of a is at least `gap` from every edge of b.
bool vertices_apart(const Polygon& a, const Polygon& b, double gap) {
  for (const Vec2& v : a.vertices()) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (distance2(b.edge(j), v) < gap * gap) return false;
    }
  }
  return true;
}

// Whether two convex polygons are at least `gap` (> 0) apart. The vertex
// tests reject most near misses at once; what they cannot see is one
// polygon inside the other, or two edges crossing away from any vertex.
bool apart(const Polygon& a, const Polygon& b, double gap) {
  if (!vertices_apart(a, b, gap) || !vertices_apart(b, a, gap)) return false;
  if (inside_convex(a, b.vertices()[0]) || inside_convex(b, a.vertices()[0])) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (geometry::segments_intersect(a.edge(i), b.edge(j))) return false;
    }
  }
  return true;
}

// Whether the disc (p, r) is at least `gap` from the polygon.
bool disc_apart(const Polygon& poly, Vec2 p, double r, double gap) {
  const double d = r + gap;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if (distance2(poly.edge(i), p) < d * d) return false;
  }
  return !inside_convex(poly, p);
}

// A convex polygon with n vertices on the circle (c, across / 2), at
// angles evenly spaced from `base`, each moved by its jitter (a fraction of
// the spacing, within +-1/4 so the order holds), in whole millimetres.
std::optional<Polygon> convex_polygon(Vec2 c, double across, double base, const std::vector<double>& jitter) {
  const auto n = static_cast<double>(jitter.size());
  std::vector<Vec2> vs;
  vs.reserve(jitter.size());
  for (std::size_t k = 0; k < jitter.size(); ++k) {
    const double a = base + geometry::kTwoPi * (static_cast<double>(k) + jitter[k]) / n;
    vs.push_back(to_mm(c + 0.5 * across * geometry::unit(a)));
  }
  return geometry::try_make_polygon(std::move(vs));
}

}  // namespace

bool Clutter::clear(const Polygon& poly, Vec2 c, double r) const {
  bool ok = true;
  index.for_each_near(c, r + kClutterGap, [&](Vec2 oc, double orad, std::size_t id) {
    const double reach = orad + r + kClutterGap;
    if (ok && norm2(oc - c) < reach * reach && !apart(polygons[id], poly, kClutterGap)) ok = false;
  });
  return ok;
}

double Clutter::room(Vec2 p, double cap) const {
  double d = cap + kClutterGap;
  index.for_each_near(p, d, [&](Vec2 oc, double orad, std::size_t id) {
    const double to_centre = std::sqrt(norm2(oc - p));  // not hypot: this runs millions of times
    if (d <= 0.0 || to_centre - orad >= d) return;      // its circle is farther than the nearest so far
    const Polygon& poly = polygons[id];
    if (to_centre <= orad && inside_convex(poly, p)) {
      d = 0.0;
      return;
    }
    double d2 = d * d;
    for (std::size_t i = 0; i < poly.size(); ++i) d2 = std::min(d2, distance2(poly.edge(i), p));
    d = std::sqrt(d2);
  });
  return d - kClutterGap;
}

Vec2 Clutter::push_out(Vec2 p, double clear_m) const {
  for (int round = 0; round < 4; ++round) {
    double worst = clear_m;  // signed distance to the obstacle, negative inside
    Vec2 nearest;
    index.for_each_near(p, clear_m, [&](Vec2, double, std::size_t id) {
      const Polygon& poly = polygons[id];
      double d2 = std::numeric_limits<double>::infinity();
      Vec2 q;
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec2 qi = geometry::closest_point(poly.edge(i), p);
        if (norm2(qi - p) < d2) {
          d2 = norm2(qi - p);
          q = qi;
        }
      }
      const double sd = inside_convex(poly, p) ? -std::sqrt(d2) : std::sqrt(d2);
      if (sd < worst) {
        worst = sd;
        nearest = q;
      }
    });
    if (worst >= clear_m) return p;
    Vec2 out = worst < 0.0 ? nearest - p : p - nearest;
    const double len = norm(out);
    out = len > 0.0 ? out * (1.0 / len) : Vec2{1.0, 0.0};
    p = nearest + (clear_m + 0.01) * out;
  }
  return p;
}

bool Clutter::disc_clear(Vec2 p, double r, double gap) const {
  bool ok = true;
  index.for_each_near(p, r + gap, [&](Vec2 oc, double orad, std::size_t id) {
    const double reach = orad + r + gap;
    if (ok && norm2(oc - p) < reach * reach && !disc_apart(polygons[id], p, r, gap)) ok = false;
  });
  return ok;
}

double fill_clutter(Clutter& cl, double half, double cover_m2, random::Stream& rng) {
  const double inner = half - kClutterGap;  // obstacles' circles stay inside this
  // Rounding to millimetres moves a vertex by under 1 mm off its circle.
  constexpr double kSlack = 1e-3;
  double covered = 0.0;
  std::size_t misses = 0;
  std::vector<double> jitter;
  while (cover_m2 - covered > kClutterMinArea && misses < kClutterMaxMisses && inner > 0.0) {
    const Vec2 c{rng.uniform(-inner, inner), rng.uniform(-inner, inner)};
    const int n = kMinVertices + static_cast<int>(rng.uniform() * (kMaxVertices - kMinVertices + 1));
    const double drawn = rng.uniform(kClutterMinAcross, kClutterMaxAcross);
    const double base = rng.uniform() * geometry::kTwoPi;
    jitter.clear();
    for (int k = 0; k < n; ++k) jitter.push_back(rng.uniform(-0.25, 0.25));
    // The largest circle about c that keeps the gap: a polygon inside it fits.
    const double room =
        std::min(inner - std::max(std::abs(c.x), std::abs(c.y)), cl.room(c, 0.5 * kClutterMaxAcross)) - kSlack;
    std::optional<Polygon> poly;
    double across = drawn;
    if (room >= 0.5 * kClutterMinAcross) {
      poly = convex_polygon(c, drawn, base, jitter);
      if (!poly || 0.5 * drawn > room || !cl.clear(*poly, c, 0.5 * drawn + kSlack)) {
        across = std::min(drawn, 2.0 * room);
        poly = convex_polygon(c, across, base, jitter);
      }
    }
    if (!poly) {
      ++misses;
      continue;
    }
    misses = 0;
    double area = geometry::signed_area(poly->vertices());
    const double need = cover_m2 - covered;
    if (area > need) {
      // Area grows with the size squared; smaller still fits.
      across *= std::sqrt(need / area);
      poly = convex_polygon(c, across, base, jitter);
      if (!poly) break;
      area = geometry::signed_area(poly->vertices());
    }
    cl.index.add(c, 0.5 * across + kSlack);
    cl.polygons.push_back(std::move(*poly));
    covered += area;
  }
  return covered;
}

}  // namespace formation::world

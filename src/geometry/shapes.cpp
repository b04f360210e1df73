#include "formation/geometry/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace formation::geometry {

double signed_area(const std::vector<Vec2>& v) {
  double a = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) a += cross(v[i], v[(i + 1) % v.size()]);
  return 0.5 * a;
}

namespace {

int orientation(Vec2 a, Vec2 b, Vec2 c) {
  const double o = cross(b - a, c - a);
  if (o > 0.0) return 1;
  if (o < 0.0) return -1;
  return 0;
}

bool on_segment(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

}  // namespace

bool segments_intersect(const Segment& s, const Segment& t) {
  const int o1 = orientation(s.a, s.b, t.a);
  const int o2 = orientation(s.a, s.b, t.b);
  const int o3 = orientation(t.a, t.b, s.a);
  const int o4 = orientation(t.a, t.b, s.b);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && on_segment(s.a, s.b, t.a)) return true;
  if (o2 == 0 && on_segment(s.a, s.b, t.b)) return true;
  if (o3 == 0 && on_segment(t.a, t.b, s.a)) return true;
  if (o4 == 0 && on_segment(t.a, t.b, s.b)) return true;
  return false;
}

std::optional<Polygon> make_polygon(std::vector<Vec2> v, std::string* why) {
  auto reject = [why](const char* msg) -> std::optional<Polygon> {
    if (why) *why = msg;
    return std::nullopt;
  };
  if (v.size() < 3) return reject("a polygon needs at least 3 vertices");
  for (Vec2 p : v) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return reject("a polygon vertex is not finite");
  }
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (v[i] == v[j]) return reject("a polygon has a repeated vertex");
    }
  }
  // All vertices on one line: say so, rather than which edges overlap.
  double spread = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) spread += std::abs(cross(v[i] - v[0], v[i + 1] - v[0]));
  if (spread <= 2e-12) return reject("a polygon has zero area");
  // Non-adjacent edges must not touch; adjacent ones share only their vertex.
  for (std::size_t i = 0; i < n; ++i) {
    const Segment ei{v[i], v[(i + 1) % n]};
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool adjacent = (j == i + 1) || (i == 0 && j == n - 1);
      const Segment ej{v[j], v[(j + 1) % n]};
      if (!adjacent) {
        if (segments_intersect(ei, ej)) return reject("a polygon's edges cross (it must be simple)");
      } else {
        // Adjacent edges folding back onto each other overlap along a line.
        const Vec2 shared = (j == i + 1) ? ei.b : ei.a;
        const Vec2 other_i = (j == i + 1) ? ei.a : ei.b;
        const Vec2 other_j = (j == i + 1) ? ej.b : ej.a;
        const Vec2 d1 = other_i - shared;
        const Vec2 d2 = other_j - shared;
        if (cross(d1, d2) == 0.0 && dot(d1, d2) > 0.0) return reject("a polygon's edges overlap (it must be simple)");
      }
    }
  }
  // After the crossing test: a bow-tie can have zero signed area, and
  // "edges cross" says why.
  const double area = signed_area(v);
  if (std::abs(area) <= 1e-12) return reject("a polygon has zero area");
  if (area < 0.0) std::reverse(v.begin(), v.end());
  Polygon poly;
  Rect b{v[0], v[0]};
  for (Vec2 p : v) {
    b.min = {std::min(b.min.x, p.x), std::min(b.min.y, p.y)};
    b.max = {std::max(b.max.x, p.x), std::max(b.max.y, p.y)};
  }
  poly.vertices_ = std::move(v);
  poly.bounds_ = b;
  return poly;
}

Polygon rect_polygon(const Rect& r) {
  auto p = make_polygon({r.min, {r.max.x, r.min.y}, r.max, {r.min.x, r.max.y}});
  // A Rect with min < max always makes a valid polygon; callers validate the rect.
  return p ? *p : Polygon{};
}

Vec2 closest_point(const Segment& s, Vec2 p) {
  const Vec2 d = s.b - s.a;
  const double l2 = norm2(d);
  if (l2 <= 0.0) return s.a;
  const double t = std::clamp(dot(p - s.a, d) / l2, 0.0, 1.0);
  return s.a + d * t;
}

double distance(const Segment& s, Vec2 p) { return norm(p - closest_point(s, p)); }

bool contains(const Polygon& poly, Vec2 p) {
  const auto& v = poly.vertices();
  bool in = false;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    if (distance(Segment{v[j], v[i]}, p) == 0.0) return true;
    if ((v[i].y > p.y) != (v[j].y > p.y)) {
      const double x = v[j].x + (p.y - v[j].y) * (v[i].x - v[j].x) / (v[i].y - v[j].y);
      if (x > p.x) in = !in;
    }
  }
  return in;
}

double signed_distance(const Polygon& poly, Vec2 p) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) d = std::min(d, distance(poly.edge(i), p));
  return contains(poly, p) ? -d : d;
}

double signed_distance(const Circle& c, Vec2 p) { return distance(c.center, p) - c.radius; }

}  // namespace formation::geometry

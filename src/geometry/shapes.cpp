#include "formation/geometry/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <set>
#include <stdexcept>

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

namespace {

// Lexicographic order of points: x, then y (the sweep's order).
bool before(Vec2 p, Vec2 q) { return p.x < q.x || (p.x == q.x && p.y < q.y); }

// Whether the vertices are all different: sorted, equal ones are neighbours.
bool all_distinct(const std::vector<Vec2>& v) {
  std::vector<Vec2> sorted = v;
  std::sort(sorted.begin(), sorted.end(), before);
  return std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end();
}

// Whether two edges meeting at a vertex fold back onto each other (they
// overlap along a line): the only way adjacent edges of distinct vertices
// share more than that vertex.
bool folds_back(Vec2 before_shared, Vec2 shared, Vec2 after_shared) {
  const Vec2 d1 = before_shared - shared;
  const Vec2 d2 = after_shared - shared;
  return cross(d1, d2) == 0.0 && dot(d1, d2) > 0.0;
}

// Shamos and Hoey's sweep: whether any two non-adjacent edges of the closed
// ring v (distinct vertices) share a point, in O(n log n). A line sweeps
// left to right over the edges' endpoints; the edges it crosses are kept in
// their order along it, and every pair that becomes neighbours there is
// tested. The first pair of edges to meet are neighbours before the sweep
// passes where they meet, so testing neighbours finds a crossing if there
// is one, touching and collinear ones included.
bool non_adjacent_edges_meet(const std::vector<Vec2>& v) {
  const std::size_t n = v.size();
  struct Edge {
    Vec2 left;  // the endpoint the sweep meets first
    Vec2 right;
  };
  std::vector<Edge> edges(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = v[i];
    const Vec2 b = v[(i + 1) % n];
    edges[i] = before(a, b) ? Edge{a, b} : Edge{b, a};
  }
  auto adjacent = [n](std::size_t i, std::size_t j) { return (i + 1) % n == j || (j + 1) % n == i; };
  // Edge i below edge j where both cross the sweep line, judged from the
  // line of the one the sweep met first (the other's endpoints are not to
  // its left); ties (collinear edges, which then meet) by index, so the
  // order stays strict.
  auto below = [&edges](std::size_t i, std::size_t j) {
    if (i == j) return false;
    const Edge& a = edges[i];
    const Edge& b = edges[j];
    const bool a_first = before(a.left, b.left) || (a.left == b.left && i < j);
    const Edge& base = a_first ? a : b;
    const Edge& other = a_first ? b : a;
    int side = orientation(base.left, base.right, other.left);
    if (side == 0) side = orientation(base.left, base.right, other.right);
    if (side == 0) return i < j;
    // side > 0: the other edge is above the base.
    return a_first ? side > 0 : side < 0;
  };
  std::set<std::size_t, decltype(below)> status(below);
  std::vector<std::set<std::size_t, decltype(below)>::iterator> where(n, status.end());
  // Events: 2i is edge i's left endpoint, 2i + 1 its right. At one point,
  // edges start before others end, so edges touching there are in the
  // status together.
  std::vector<std::size_t> events(2 * n);
  for (std::size_t k = 0; k < events.size(); ++k) events[k] = k;
  auto point_of = [&edges](std::size_t e) { return e % 2 == 0 ? edges[e / 2].left : edges[e / 2].right; };
  std::sort(events.begin(), events.end(), [&](std::size_t e, std::size_t f) {
    const Vec2 p = point_of(e);
    const Vec2 q = point_of(f);
    if (p != q) return before(p, q);
    if (e % 2 != f % 2) return e % 2 == 0;
    return e < f;
  });
  auto meet = [&](std::size_t i, std::size_t j) {
    return !adjacent(i, j) && segments_intersect({edges[i].left, edges[i].right}, {edges[j].left, edges[j].right});
  };
  for (const std::size_t e : events) {
    const std::size_t i = e / 2;
    if (e % 2 == 0) {
      const auto [it, inserted] = status.insert(i);
      where[i] = it;
      if (std::next(it) != status.end() && meet(i, *std::next(it))) return true;
      if (it != status.begin() && meet(i, *std::prev(it))) return true;
    } else {
      const auto it = where[i];
      if (it != status.begin() && std::next(it) != status.end() && meet(*std::prev(it), *std::next(it))) return true;
      status.erase(it);
    }
  }
  return false;
}

// Why v is not a simple polygon, or null when it is; then v is turned
// counter-clockwise.
const char* polygon_fault(std::vector<Vec2>& v) {
  if (v.size() < 3) return "a polygon needs at least 3 vertices";
  for (Vec2 p : v) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return "a polygon vertex is not finite";
  }
  const std::size_t n = v.size();
  if (!all_distinct(v)) return "a polygon has a repeated vertex";
  // All vertices on one line: say so, rather than which edges overlap.
  double spread = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) spread += std::abs(cross(v[i] - v[0], v[i + 1] - v[0]));
  if (spread <= 2e-12) return "a polygon has zero area";
  for (std::size_t i = 0; i < n; ++i) {
    if (folds_back(v[(i + n - 1) % n], v[i], v[(i + 1) % n])) return "a polygon's edges overlap (it must be simple)";
  }
  if (non_adjacent_edges_meet(v)) return "a polygon's edges cross (it must be simple)";
  // After the crossing test: a bow-tie can have zero signed area, and
  // "edges cross" says why.
  const double area = signed_area(v);
  if (std::abs(area) <= 1e-12) return "a polygon has zero area";
  if (area < 0.0) std::reverse(v.begin(), v.end());
  return nullptr;
}

}  // namespace

Polygon::Polygon(std::vector<Vec2> ccw) : vertices_(std::move(ccw)), bounds_{vertices_[0], vertices_[0]} {
  for (Vec2 p : vertices_) {
    bounds_.min = {std::min(bounds_.min.x, p.x), std::min(bounds_.min.y, p.y)};
    bounds_.max = {std::max(bounds_.max.x, p.x), std::max(bounds_.max.y, p.y)};
  }
}

Polygon make_polygon(std::vector<Vec2> vertices) {
  if (const char* fault = polygon_fault(vertices)) throw std::invalid_argument(fault);
  return Polygon(std::move(vertices));
}

std::optional<Polygon> try_make_polygon(std::vector<Vec2> vertices) {
  if (polygon_fault(vertices) != nullptr) return std::nullopt;
  return Polygon(std::move(vertices));
}

Polygon rect_polygon(const Rect& r) { return make_polygon({r.min, {r.max.x, r.min.y}, r.max, {r.min.x, r.max.y}}); }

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

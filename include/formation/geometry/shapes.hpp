#pragma once

#include <optional>
#include <string>
#include <vector>

#include "formation/geometry/vec2.hpp"

namespace formation::geometry {

/// A line segment from a to b [m].
struct Segment {
  Vec2 a;
  Vec2 b;
};

/// A disc: centre [m], radius [m] (> 0).
struct Circle {
  Vec2 center;
  double radius = 0.0;
};

/// An axis-aligned rectangle, min <= max componentwise [m].
struct Rect {
  Vec2 min;
  Vec2 max;

  bool contains(Vec2 p) const { return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y; }
};

/// A simple polygon (no self-intersection), vertices counter-clockwise.
/// Build it with make_polygon, which validates and orients.
class Polygon {
 public:
  /// No vertices: a placeholder to assign a made polygon to.
  Polygon() = default;
  /// Vertices, counter-clockwise, at least 3 [m].
  const std::vector<Vec2>& vertices() const { return vertices_; }
  /// Edge i runs from vertex i to vertex i+1 (mod n).
  Segment edge(std::size_t i) const { return {vertices_[i], vertices_[(i + 1) % vertices_.size()]}; }
  std::size_t size() const { return vertices_.size(); }
  /// Bounding box.
  Rect bounds() const { return bounds_; }

 private:
  friend Polygon make_polygon(std::vector<Vec2>);
  friend std::optional<Polygon> try_make_polygon(std::vector<Vec2>);
  /// Vertices already checked simple and turned counter-clockwise.
  explicit Polygon(std::vector<Vec2> ccw);

  std::vector<Vec2> vertices_;
  Rect bounds_;
};

/// Validates a vertex list as a simple polygon: at least 3 vertices, finite,
/// non-zero area, no repeated vertices, no two non-adjacent edges touching.
/// Returns the polygon oriented counter-clockwise; throws
/// std::invalid_argument saying what is wrong ("a polygon's edges cross").
Polygon make_polygon(std::vector<Vec2> vertices);

/// make_polygon for vertices that may well not be simple (drawn at random):
/// nullopt instead of an exception.
std::optional<Polygon> try_make_polygon(std::vector<Vec2> vertices);

/// The polygon of an axis-aligned rectangle, counter-clockwise; throws
/// std::invalid_argument as make_polygon does for one of no area.
Polygon rect_polygon(const Rect& r);

/// Signed area [m^2]: positive for counter-clockwise vertex order.
double signed_area(const std::vector<Vec2>& vertices);

/// Closest point on segment s to p.
Vec2 closest_point(const Segment& s, Vec2 p);
/// Distance from p to segment s [m].
double distance(const Segment& s, Vec2 p);
/// True when the two closed segments share a point.
bool segments_intersect(const Segment& s, const Segment& t);

/// True when p is inside the polygon or on its boundary.
bool contains(const Polygon& poly, Vec2 p);
/// Distance from p to the polygon: negative inside, 0 on the boundary [m].
double signed_distance(const Polygon& poly, Vec2 p);
/// Distance from p to the circle: negative inside [m].
double signed_distance(const Circle& c, Vec2 p);

}  // namespace formation::geometry

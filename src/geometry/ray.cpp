#include "formation/geometry/ray.hpp"

#include <algorithm>
#include <cmath>

namespace formation::geometry {

std::optional<double> cast_ray(const Ray& ray, const Segment& s) {
  const Vec2 e = s.b - s.a;
  const Vec2 w = s.a - ray.origin;
  const double denom = cross(ray.direction, e);
  if (denom == 0.0) {
    // Parallel: a hit only when collinear, at the nearer end ahead of us.
    if (cross(w, ray.direction) != 0.0) return std::nullopt;
    const double ta = dot(s.a - ray.origin, ray.direction);
    const double tb = dot(s.b - ray.origin, ray.direction);
    if (std::max(ta, tb) < 0.0) return std::nullopt;
    const double t = (std::min(ta, tb) < 0.0) ? 0.0 : std::min(ta, tb);
    if (t > ray.max_range) return std::nullopt;
    return t;
  }
  const double t = cross(w, e) / denom;              // along the ray
  const double u = cross(w, ray.direction) / denom;  // along the segment
  if (t < 0.0 || t > ray.max_range || u < 0.0 || u > 1.0) return std::nullopt;
  return t;
}

std::optional<double> cast_ray(const Ray& ray, const Circle& c) {
  const Vec2 m = ray.origin - c.center;
  const double cc = norm2(m) - c.radius * c.radius;
  if (cc <= 0.0) return 0.0;
  const double b = dot(m, ray.direction);
  if (b > 0.0) return std::nullopt;  // outside and pointing away
  const double disc = b * b - cc;
  if (disc < 0.0) return std::nullopt;
  // Nearer root, written to avoid cancellation: t = cc / (-b + sqrt(disc)).
  const double q = -b + std::sqrt(disc);
  const double t = (q > 0.0) ? cc / q : 0.0;
  if (t > ray.max_range) return std::nullopt;
  return t;
}

std::optional<double> cast_ray(const Ray& ray, const Polygon& poly) {
  if (contains(poly, ray.origin)) return 0.0;
  std::optional<double> best;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if (auto t = cast_ray(ray, poly.edge(i)); t && (!best || *t < *best)) best = t;
  }
  return best;
}

}  // namespace formation::geometry

#pragma once

#include <optional>

#include "formation/geometry/shapes.hpp"
#include "formation/geometry/vec2.hpp"

namespace formation::geometry {

/// A half-line from origin along a unit direction, up to max_range [m].
struct Ray {
  Vec2 origin;
  Vec2 direction;  ///< unit vector
  double max_range = 0.0;

  Vec2 at(double t) const { return origin + direction * t; }
};

/// Distance along the ray to where it first meets the segment, if within
/// [0, max_range]. A ray lying along the segment meets it at its nearer end.
std::optional<double> cast_ray(const Ray& ray, const Segment& s);

/// Distance along the ray to the circle's boundary, if within range; 0 when
/// the origin is inside the disc.
std::optional<double> cast_ray(const Ray& ray, const Circle& c);

/// Distance along the ray to the polygon's boundary (brute force over its
/// edges), 0 when the origin is inside.
std::optional<double> cast_ray(const Ray& ray, const Polygon& poly);

}  // namespace formation::geometry

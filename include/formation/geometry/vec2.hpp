#pragma once

#include <cmath>

namespace formation::geometry {

/// A point or displacement in the plane [m]; x forward, y left (REP-103).
struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2& operator+=(Vec2 o) {
    x += o.x;
    y += o.y;
    return *this;
  }
  constexpr Vec2& operator-=(Vec2 o) {
    x -= o.x;
    y -= o.y;
    return *this;
  }
  constexpr Vec2& operator*=(double s) {
    x *= s;
    y *= s;
    return *this;
  }
  friend constexpr Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend constexpr Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend constexpr Vec2 operator-(Vec2 a) { return {-a.x, -a.y}; }
  friend constexpr Vec2 operator*(Vec2 a, double s) { return {a.x * s, a.y * s}; }
  friend constexpr Vec2 operator*(double s, Vec2 a) { return {a.x * s, a.y * s}; }
  friend constexpr bool operator==(Vec2, Vec2) = default;
};

/// Dot product.
constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
/// z component of the cross product; > 0 when b is counter-clockwise of a.
constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
/// Squared length [m^2].
constexpr double norm2(Vec2 a) { return dot(a, a); }
/// Length [m].
inline double norm(Vec2 a) { return std::hypot(a.x, a.y); }
/// Distance between two points [m].
inline double distance(Vec2 a, Vec2 b) { return norm(a - b); }
/// Unit vector at angle a [rad] from the x axis.
inline Vec2 unit(double angle_rad) { return {std::cos(angle_rad), std::sin(angle_rad)}; }
/// Direction angle of v [rad] in (-pi, pi]; 0 for the zero vector.
inline double angle_of(Vec2 v) { return std::atan2(v.y, v.x); }
/// v rotated counter-clockwise by a [rad].
inline Vec2 rotate(Vec2 v, double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

}  // namespace formation::geometry

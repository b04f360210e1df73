#pragma once

#include <cmath>
#include <numbers>

namespace formation::geometry {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// Wraps an angle [rad] to (-pi, pi]. Exact for inputs already in range.
inline double wrap_angle(double a) {
  if (a > -kPi && a <= kPi) return a;
  double r = std::remainder(a, kTwoPi);  // in [-pi, pi]
  if (r <= -kPi) r += kTwoPi;
  return r;
}

/// The signed smallest rotation from `from` to `to` [rad], in (-pi, pi].
inline double angle_diff(double to, double from) { return wrap_angle(to - from); }

/// Degrees to radians.
constexpr double deg_to_rad(double deg) { return deg * (std::numbers::pi / 180.0); }
/// Radians to degrees.
constexpr double rad_to_deg(double rad) { return rad * (180.0 / std::numbers::pi); }

}  // namespace formation::geometry

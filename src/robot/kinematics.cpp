#include "formation/robot/kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace formation::robot {

Twist clamp_twist(Twist cmd, double v_max, double omega_max) {
  return {std::clamp(cmd.v, -v_max, v_max), std::clamp(cmd.omega, -omega_max, omega_max)};
}

namespace {

// sin(x) / x, by its series near 0: exact to rounding and free of a
// division by a vanishing angle.
double sinc(double x) { return std::abs(x) < 1e-4 ? 1.0 - x * x / 6.0 : std::sin(x) / x; }

}  // namespace

geometry::Pose2 integrate_arc(const geometry::Pose2& pose, Twist t, double dt) {
  const double dtheta = t.omega * dt;
  // Chord of the arc: length 2 (v/omega) sin(dtheta/2) = v dt sinc(dtheta/2),
  // along the mid-step heading.
  const double half = 0.5 * dtheta;
  const double chord = t.v * dt * sinc(half);
  const double mid = pose.theta + half;
  return {{pose.position.x + chord * std::cos(mid), pose.position.y + chord * std::sin(mid)},
          geometry::wrap_angle(pose.theta + dtheta)};
}

Twist arc_between(const geometry::Pose2& from, const geometry::Pose2& to, double dt) {
  const double turn = geometry::angle_diff(to.theta, from.theta);
  const double half = 0.5 * turn;
  const geometry::Vec2 moved = to.position - from.position;
  // The chord runs along the mid heading; its length is v dt sinc(turn / 2).
  const double chord = std::sqrt(norm2(moved));
  const double along = dot(moved, geometry::unit(from.theta + half));
  const double arc = chord / sinc(half);
  return {(along < 0.0 ? -arc : arc) / dt, turn / dt};
}

}  // namespace formation::robot

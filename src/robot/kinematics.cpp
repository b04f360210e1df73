#include "formation/robot/kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace formation::robot {

Twist clamp_twist(Twist cmd, double v_max, double omega_max) {
  return {std::clamp(cmd.v, -v_max, v_max), std::clamp(cmd.omega, -omega_max, omega_max)};
}

geometry::Pose2 integrate_arc(const geometry::Pose2& pose, Twist t, double dt) {
  const double dtheta = t.omega * dt;
  // Chord of the arc: length 2 (v/omega) sin(dtheta/2) = v dt sinc(dtheta/2),
  // along the mid-step heading. sinc by its series near 0 keeps it exact
  // to rounding and free of a division by a vanishing omega.
  const double half = 0.5 * dtheta;
  const double sinc = std::abs(half) < 1e-4 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
  const double chord = t.v * dt * sinc;
  const double mid = pose.theta + half;
  return {{pose.position.x + chord * std::cos(mid), pose.position.y + chord * std::sin(mid)},
          geometry::wrap_angle(pose.theta + dtheta)};
}

}  // namespace formation::robot

#include "formation/control/apf.hpp"

#include <algorithm>
#include <cmath>

#include "formation/control/velocity_potential.hpp"
#include "formation/geometry/angle.hpp"

namespace formation::control {

using geometry::Vec2;

Vec2 Apf::force(const Observation& obs) const {
  if (!obs.goal) return {};
  // -grad U_att = -zeta (q - q_goal), eq. 4.3-4.4.
  Vec2 f = p_.zeta * (*obs.goal - obs.pose.position);
  // D(q): the nearest reading all around the robot (eq. 4.5).
  const int k = nearest_obstacle(obs, p_.influence, geometry::kPi);
  if (k >= 0) {
    const RangeObservation& r = obs.ranges[static_cast<std::size_t>(k)];
    const double d = std::max(r.range_m, 1e-3);
    // grad D points from the obstacle to the robot: opposite the reading's bearing.
    const Vec2 grad_d = geometry::unit(obs.pose.theta + r.bearing_rad + geometry::kPi);
    // -grad U_rep = eta (1/D - 1/Q*) (1/D^2) grad D, eq. 4.6.
    f += p_.eta * (1.0 / d - 1.0 / p_.influence) / (d * d) * grad_d;
  }
  return f;
}

Command Apf::decide(const Observation& obs) {
  const Vec2 f = force(obs);
  const double magnitude = norm(f);
  if (magnitude == 0.0) return {};
  const double error = geometry::angle_diff(std::atan2(f.y, f.x), obs.pose.theta);
  // Both speed and turn rate scale with the force until speed saturates,
  // so at a critical point (F -> 0) the robot comes to rest, as gradient
  // descent does, rather than spinning after an arbitrary direction.
  const double strength = std::min(1.0, p_.k_v * magnitude / p_.v_max);
  const double v = p_.v_max * strength * std::max(0.0, std::cos(error));
  const double omega = strength * std::clamp(p_.k_omega * error, -p_.omega_max, p_.omega_max);
  return {v, omega};
}

}  // namespace formation::control

#include "formation/control/leader_follower.hpp"

#include <algorithm>
#include <cmath>

#include "formation/geometry/angle.hpp"

namespace formation::control {

using geometry::wrap_angle;

PolarState polar_state(const geometry::Pose2& follower, const geometry::Pose2& leader) {
  const geometry::Vec2 d = leader.position - follower.position;
  PolarState s;
  s.rho = norm(d);
  s.alpha = wrap_angle(std::atan2(d.y, d.x) - follower.theta);                  // fig. 4.22
  s.psi = wrap_angle(s.alpha + follower.theta - leader.theta + geometry::kPi);  // eq. 4.99
  return s;
}

PolarState polar_rates(const PolarState& s, double v_f, double omega_f, double v_l, double omega_l) {
  // eq. 4.104: the follower's and the leader's contributions.
  const double lateral = (v_f * std::sin(s.alpha) + v_l * std::sin(s.psi)) / s.rho;
  return {-v_f * std::cos(s.alpha) - v_l * std::cos(s.psi), lateral - omega_f, lateral - omega_l};
}

Command follower_command(const PolarState& s, double rho_d, double alpha_d, double v_l, double omega_l,
                         const LeaderFollowerParams& p) {
  (void)omega_l;  // eq. 4.112: rho and alpha do not depend on the leader's turn rate
  // Guards for the singular set: cos(alpha) = 0 keeps its sign, rho its floor.
  const double c = std::cos(s.alpha);
  const double cos_a = c >= 0.0 ? std::max(c, p.min_cos_alpha) : std::min(c, -p.min_cos_alpha);
  const double rho = std::max(s.rho, p.min_rho);
  const double e_rho = s.rho - rho_d;
  const double e_alpha = wrap_angle(s.alpha - alpha_d);
  // eq. 4.112
  const double v = (p.k * e_rho - v_l * std::cos(s.psi)) / cos_a;
  const double omega = (std::sin(s.alpha) / cos_a) * (p.k * e_rho - v_l * std::cos(s.psi)) / rho +
                       v_l * std::sin(s.psi) / rho + p.k * e_alpha;
  // One scale for both, so the command keeps its direction at the limits.
  const double scale =
      std::min({1.0, p.v_max / std::max(std::abs(v), 1e-12), p.omega_max / std::max(std::abs(omega), 1e-12)});
  return {v * scale, omega * scale};
}

}  // namespace formation::control

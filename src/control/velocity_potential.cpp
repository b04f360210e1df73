#include "formation/control/velocity_potential.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "formation/geometry/angle.hpp"

namespace formation::control {

using geometry::angle_diff;
using geometry::kPi;
using geometry::unit;
using geometry::Vec2;

namespace {
// Beyond this heading error a turn keeps its direction [rad] ...
constexpr double kCommitTurnRad = kPi / 2.0;
// Readings this far off the nose count as "ahead" for braking [rad].
constexpr double kAheadHalfAngleRad = 50.0 * kPi / 180.0;
// ... until the error is below this [rad].
constexpr double kReleaseTurnRad = kPi / 4.0;
}  // namespace

namespace {
// The index of the nearest reading among `ranges` that counts as an
// obstacle and is nearer than best_range (which it lowers), or -1.
int nearest_in(std::span<const RangeObservation> ranges, double view_half_angle_rad, double& best_range) {
  int best = -1;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const RangeObservation& r = ranges[i];
    if (!r.hit || std::abs(geometry::wrap_angle(r.bearing_rad)) > view_half_angle_rad + 1e-9) continue;
    // The nearest, not the last one under the limit (a fault of appendix L).
    if (r.range_m < best_range) {
      best_range = r.range_m;
      best = static_cast<int>(i);
    }
  }
  return best;
}
}  // namespace

int nearest_obstacle(const Observation& obs, double max_range_m, double view_half_angle_rad) {
  double best_range = max_range_m;
  return nearest_in(obs.ranges, view_half_angle_rad, best_range);
}

Command VelocityPotential::decide(const Observation& obs, std::span<const RangeObservation> extra) {
  if (!obs.goal) return {};
  const Vec2 to_goal = *obs.goal - obs.pose.position;
  const double theta = obs.pose.theta;
  const double rho_g = norm(to_goal);                       // eq. 4.53
  const double theta_a = std::atan2(to_goal.y, to_goal.x);  // eq. 4.54
  const double f_g = std::exp(-rho_g / p_.goal_radius);     // eq. 4.56
  const Vec2 u_a = p_.v_max * unit(theta_a);                // eq. 4.57-4.58
  const Vec2 v_a = p_.k_a * (1.0 - f_g) * u_a;              // eq. 4.59

  Vec2 resultant = v_a;
  double turn_gain = p_.k_a * (1.0 - f_g);  // eq. 4.60
  // The nearest obstacle among the sensed readings, then the extra ones.
  double nearest_range = p_.obstacle_radius;
  const int k_sensed = nearest_in(obs.ranges, view_half_angle_rad_, nearest_range);
  const int k_extra = nearest_in(extra, view_half_angle_rad_, nearest_range);
  const RangeObservation* nearest = k_extra >= 0    ? &extra[static_cast<std::size_t>(k_extra)]
                                    : k_sensed >= 0 ? &obs.ranges[static_cast<std::size_t>(k_sensed)]
                                                    : nullptr;
  if (!nearest) {
    side_ = 0;
  } else {
    // Eq. 4.64 leaves the tangent's sign open. Each reading's vortex turns
    // so that its tangent points ahead of the robot: an obstacle on the left
    // keeps it on the robot's left (the robot circles it counter-clockwise), one
    // on the right on its right (clockwise). One dead
    // ahead gives no side of its own: keep the side chosen before
    // (hold_side), or at first sight turn toward the goal's side.
    const double b_near = geometry::wrap_angle(nearest->bearing_rad);
    const bool frontal = std::abs(b_near) <= front_half_angle_rad_;
    if (!frontal || side_ == 0 || !p_.hold_side) {
      if (b_near != 0.0 && !(frontal && p_.hold_side)) {
        side_ = b_near > 0.0 ? 1 : -1;
      } else {
        side_ = angle_diff(theta_a, theta) < 0.0 ? 1 : -1;
      }
    }
    // Appendix G's MATLAB code drops the attraction while an obstacle is in
    // view, so the robot follows the vortex alone until it is clear.
    if (p_.ignore_goal_near_obstacle) resultant = {};
    // Potential flows superpose: with sum_readings every reading in range
    // adds its spiral vortex; otherwise only the nearest does (the thesis).
    auto add_vortex = [&](const RangeObservation& r) {
      if (!p_.sum_readings && &r != nearest) return;
      const double b = geometry::wrap_angle(r.bearing_rad);
      if (!r.hit || r.range_m >= p_.obstacle_radius || std::abs(b) > view_half_angle_rad_ + 1e-9) return;
      // A reading of 0 would make 1/rho infinite; sensors' floors are far above this.
      const double rho_o = std::max(r.range_m, 1e-3);
      const double theta_o = theta + b;                          // bearing from the sensor's mounting
      const double f_o = std::exp(-rho_o / p_.obstacle_radius);  // eq. 4.62
      const double mag = 1.0 / rho_o;                            // eq. 4.61
      const double theta_n = theta_o - kPi;                      // eq. 4.63
      const int side = std::abs(b) <= front_half_angle_rad_ ? side_ : (b > 0.0 ? 1 : -1);
      const double theta_t = theta_n + side * kPi / 2.0;  // eq. 4.64
      const Vec2 u_n = mag * unit(theta_n);               // eq. 4.65
      const Vec2 u_t = mag * unit(theta_t);               // eq. 4.66
      resultant += f_o * (p_.k_n * u_n + p_.k_t * u_t);   // eq. 4.69-4.70 (without 4.70's stray '=')
    };
    for (const RangeObservation& r : obs.ranges) add_vortex(r);
    for (const RangeObservation& r : extra) add_vortex(r);
    const double rho_near = std::max(nearest->range_m, 1e-3);
    turn_gain = p_.k_o * std::exp(-rho_near / p_.obstacle_radius);  // eq. 4.71, with the obstacle relation
  }
  const double desired = std::atan2(resultant.y, resultant.x);  // eq. 4.54 / 4.67, atan2 for every quadrant
  double heading_error = angle_diff(desired, theta);            // eq. 4.55 / 4.68, wrapped
  // A heading more than a quarter turn away is turned to on the spot, and
  // the turn keeps its direction until the heading error is below an
  // eighth of a turn: the readings change as the sensors turn with the
  // robot, and re-choosing the shorter way every step makes it dither.
  if (committed_turn_ != 0 && std::abs(heading_error) < kReleaseTurnRad) committed_turn_ = 0;
  if (committed_turn_ == 0 && std::abs(heading_error) > kCommitTurnRad) committed_turn_ = heading_error > 0.0 ? 1 : -1;
  if (committed_turn_ != 0) heading_error = committed_turn_ * std::abs(heading_error);
  double v = std::min(norm(resultant), p_.v_max);
  // Speed and heading error: (1 + cos)/2 keeps the robot rolling while it
  // turns (it sweeps its sensors, as the fluid particle it imitates would)
  // and stops it only for a heading straight behind.
  if (p_.align_speed) v *= 0.5 * (1.0 + std::cos(heading_error));
  // Never drive faster than lets it stop short of what is ahead.
  if (p_.brake_distance > 0.0) {
    double ahead = std::numeric_limits<double>::infinity();
    auto note_ahead = [&ahead](const RangeObservation& r) {
      if (r.hit && std::abs(geometry::wrap_angle(r.bearing_rad)) <= kAheadHalfAngleRad)
        ahead = std::min(ahead, r.range_m);
    };
    for (const RangeObservation& r : obs.ranges) note_ahead(r);
    for (const RangeObservation& r : extra) note_ahead(r);
    v = std::min(v, std::max(0.0, ahead - p_.brake_distance) / p_.turn_time);
  }
  const double omega = std::clamp(turn_gain * heading_error / p_.turn_time, -p_.omega_max, p_.omega_max);
  return {v, omega};
}

}  // namespace formation::control

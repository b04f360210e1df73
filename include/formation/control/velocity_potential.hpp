#pragma once

#include <span>

#include "formation/control/controller.hpp"
#include "formation/geometry/angle.hpp"

namespace formation::control {

/// Parameters of the velocity-potential navigator (thesis section 4.1.4).
/// Defaults are the Player values of appendix H.
struct VelocityPotentialParams {
  double v_max = 0.4;            ///< v_max [m/s], eq. 4.52, 4.57; > 0
  double omega_max = 0.5;        ///< omega_max [rad/s], eq. 4.52; > 0
  double k_a = 0.8;              ///< k_a, attractive gain, eq. 4.59-4.60; >= 0
  double k_n = 1.0;              ///< k_n, normal (source) gain, eq. 4.69 [m^2/s]; >= 0
  double k_t = 1.0;              ///< k_t, tangential (vortex) gain, eq. 4.69 [m^2/s]; >= 0
  double k_o = 1.0;              ///< k_o, turn gain near obstacles, eq. 4.71; >= 0
  double goal_radius = 1.0;      ///< rho_GR [m], slow-down radius, eq. 4.56; > 0
  double obstacle_radius = 1.0;  ///< rho_OR [m]: readings nearer than this are obstacles; eq. 4.62; > 0
  double turn_time = 1.0;        ///< Delta t of eq. 4.60/4.71 [s] (appendix H: t = 1); > 0
  /// Scale speed by (1 + cos(heading error))/2: slower the farther the
  /// heading is off, stopped only for a heading straight behind (false: the
  /// thesis, which keeps |v| whatever the heading).
  bool align_speed = true;
  /// Speed is capped at (nearest reading ahead - brake_distance) / turn_time,
  /// so the robot can always stop short of what is in front [m]; 0 disables
  /// (the thesis).
  double brake_distance = 0.1;
  /// While the nearest obstacle is dead ahead (within front_half_angle_deg),
  /// keep the turning side chosen before instead of flipping between the
  /// front sensors' readings (false: the side follows each reading's sign,
  /// as in the thesis).
  bool hold_side = false;
  /// Half-width of the "dead ahead" cone for hold_side [deg].
  double front_half_angle_deg = 15.0;
  /// Superpose a spiral vortex for every reading within obstacle_radius
  /// (potential flows add), so walls on both sides of a passage balance;
  /// false: the nearest reading only, as in the thesis.
  bool sum_readings = false;
  /// Drop the attractive flow while an obstacle is in view, as the MATLAB
  /// code of appendix G does (the Player code of appendix H keeps it).
  bool ignore_goal_near_obstacle = false;
  /// Readings from sensors mounted more than this off the robot's nose are
  /// ignored [deg]; appendix H ignores the rear sonar and IR (180 deg).
  double view_half_angle_deg = 135.0;
};

/// Velocity-potential navigation (thesis eq. 4.53-4.71): a uniform flow to
/// the goal, slowed inside the goal radius, plus a spiral vortex (source and
/// vortex, eq. 4.43) around the nearest sensed obstacle.
class VelocityPotential final : public Controller {
 public:
  explicit VelocityPotential(const VelocityPotentialParams& p = {})
      : p_(p),
        view_half_angle_rad_(geometry::deg_to_rad(p.view_half_angle_deg)),
        front_half_angle_rad_(geometry::deg_to_rad(p.front_half_angle_deg)) {}
  Command decide(const Observation& obs) override { return decide(obs, {}); }
  /// As decide(obs), with `extra` readings taken as if sensed (the
  /// neighbours a self-organizing robot is told of, say).
  Command decide(const Observation& obs, std::span<const RangeObservation> extra);
  std::string_view type() const override { return "velocity_potential"; }
  std::optional<CommandLimits> limits() const override { return CommandLimits{p_.v_max, p_.omega_max}; }
  const VelocityPotentialParams& params() const { return p_; }

 private:
  VelocityPotentialParams p_;
  double view_half_angle_rad_;
  double front_half_angle_rad_;
  int committed_turn_ = 0;  // +1/-1 while turning on the spot toward a heading far off; else 0
  int side_ = 0;            // +1: tangent at theta_n + pi/2; -1: at theta_n - pi/2; 0: not chosen
};

/// The nearest reading that counts as an obstacle: a hit closer than
/// max_range_m from a sensor within view_half_angle_rad of the nose.
/// Returns its index in obs.ranges, or -1.
int nearest_obstacle(const Observation& obs, double max_range_m, double view_half_angle_rad);

}  // namespace formation::control

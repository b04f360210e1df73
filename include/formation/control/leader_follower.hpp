#pragma once

#include "formation/control/controller.hpp"
#include "formation/geometry/pose2.hpp"

namespace formation::control {

/// A follower's place relative to its leader (thesis section 4.2, fig. 4.22):
/// rho the distance between them [m], alpha the bearing of the leader in the
/// follower's frame [rad] (alpha = atan2(yL - yF, xL - xF) - thetaF), and
/// psi = alpha + thetaF - thetaL + pi [rad] (eq. 4.99); angles wrapped.
struct PolarState {
  double rho = 0.0;
  double alpha = 0.0;
  double psi = 0.0;
};

/// The polar state of a follower at `follower` with its leader at `leader`.
PolarState polar_state(const geometry::Pose2& follower, const geometry::Pose2& leader);

/// Time derivatives of (rho, alpha, psi) for the two robots' twists: the
/// kinematic model of eq. 4.104. Precondition: rho > 0.
PolarState polar_rates(const PolarState& s, double v_f, double omega_f, double v_l, double omega_l);

/// Parameters of the follower law (eq. 4.105-4.112); defaults from the
/// thesis' MATLAB code (appendix I: k = 1).
struct LeaderFollowerParams {
  double k = 1.0;          ///< k, the rate rho and alpha errors decay at [1/s], eq. 4.105-4.106; > 0
  double v_max = 0.6;      ///< follower speed limit [m/s]; > 0
  double omega_max = 1.5;  ///< follower turn-rate limit [rad/s]; > 0
  /// |cos(alpha)| is kept at least this in eq. 4.112, whose 1/cos(alpha)
  /// is singular with the leader straight abeam; > 0.
  double min_cos_alpha = 0.2;
  /// rho is kept at least this [m] where eq. 4.112 divides by it; > 0.
  double min_rho = 0.05;
};

/// The follower command of eq. 4.112 for desired (rho_d, alpha_d) and the
/// leader's twist: rho and alpha errors decay as exp(-k t) while the
/// command is within the drive limits. Beyond them both components are
/// scaled by one factor, so the direction of the command in (v, omega) is
/// kept. A leader behind the follower (cos(alpha) < 0) gives v < 0: the
/// follower reverses, the only smooth way to a slot behind it (Brockett).
Command follower_command(const PolarState& s, double rho_d, double alpha_d, double v_l, double omega_l,
                         const LeaderFollowerParams& p);

}  // namespace formation::control

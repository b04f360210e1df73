#pragma once

#include <cmath>

#include "formation/control/controller.hpp"
#include "formation/control/local_map.hpp"
#include "formation/control/velocity_potential.hpp"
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

/// Parameters of the formation follower: its law (eq. 4.105-4.112, or the
/// PD variant of appendix J) and the safety layer around it. Defaults from
/// the thesis' MATLAB code (appendix I: k = 1) and Player code (appendix J:
/// K_p = K_d = 0.3); the safety distances are ours (docs/controllers.md).
struct LeaderFollowerParams {
  double k = 1.0;          ///< k, the rate rho and alpha errors decay at [1/s], eq. 4.105-4.106; > 0
  double v_max = 0.8;      ///< follower speed limit [m/s]; > 0 (above the leader's, to catch up)
  double omega_max = 1.5;  ///< follower turn-rate limit [rad/s]; > 0
  /// |cos(alpha)| is kept at least this in eq. 4.112, whose 1/cos(alpha)
  /// is singular with the leader straight abeam; > 0.
  double min_cos_alpha = 0.2;
  /// rho is kept at least this [m] where eq. 4.112 divides by it; > 0.
  double min_rho = 0.05;
  /// Hold the slot in the leader's frame: alpha_d + (theta_L - theta_F) is
  /// the bearing tracked, so behind a turning leader the follower keeps the
  /// slot's place instead of lagging with its own heading (false: alpha_d
  /// as it is, the thesis).
  bool leader_frame = true;
  /// Use the experimental PD law of appendix J instead of eq. 4.112.
  bool pd = false;
  double k_p = 0.3;  ///< K_p of appendix J [1/s]; > 0
  double k_d = 0.3;  ///< K_d of appendix J; in [0, 1) so 1 + K_d cos(alpha) stays > 0
  /// Readings nearer than this blend in velocity-potential avoidance [m]
  /// (kept below the gap between neighbours in a formation); > avoid_full.
  double avoid_radius = 0.3;
  /// At or below this the command is the avoidance alone [m]; >= 0.
  double avoid_full = 0.1;
  /// The follower never drives nearer than this to what is in its way [m].
  double stop_distance = 0.08;
  /// Speed toward the nearest reading in the way is capped at
  /// (range - stop_distance) / brake_time [s]; > 0.
  double brake_time = 0.4;
  /// Hits are remembered this long [s] (in the world frame, within 1 m of
  /// the robot, readings of teammates left out) and braked for like live
  /// ones, so an obstacle that passes into a blind sector between the
  /// sensors stays in the lane; 0: live hits only.
  double hit_memory = 10.0;
  /// A follower whose slot is out of its sight behind what it sensed (a
  /// wall between them) heads along the leader's trail instead, through the
  /// opening the leader took, until the slot is in sight; false: toward the
  /// slot whatever lies between, as in the thesis.
  bool follow_trail = true;
};

/// The follower command of eq. 4.112 for desired (rho_d, alpha_d) and the
/// leader's twist: rho and alpha errors decay as exp(-k t) while the
/// command is within the drive limits. Beyond them both components are
/// scaled by one factor, so the direction of the command in (v, omega) is
/// kept. A leader behind the follower (cos(alpha) < 0) gives v < 0: the
/// follower reverses, the only smooth way to a slot behind it (Brockett).
Command follower_command(const PolarState& s, double rho_d, double alpha_d, double v_l, double omega_l,
                         const LeaderFollowerParams& p);

/// The experimental PD law of appendix J (K_p, K_d; K_d = 0 is eq. 4.112
/// with k = K_p but v's gain term not divided by cos(alpha)), with the same
/// guards and direction-keeping saturation as follower_command.
Command pd_follower_command(const PolarState& s, double rho_d, double alpha_d, double v_l,
                            const LeaderFollowerParams& p);

/// Where a follower should be to see its reference robot at distance rho_d
/// and bearing alpha_d with both heading the same way: rho_d back from the
/// reference along theta_ref + alpha_d (the inverse of polar_state at the
/// desired values).
geometry::Vec2 desired_position(const geometry::Pose2& reference, double rho_d, double alpha_d);

/// A formation follower: the tracking law toward its FormationTarget,
/// blended with velocity-potential avoidance of whatever its sensors see
/// nearer than avoid_radius (obstacles and teammates alike), and braked so
/// it never drives into a reading in its way. Without a target it stands.
class FormationFollower final : public Controller {
 public:
  FormationFollower(const LeaderFollowerParams& p, const VelocityPotentialParams& avoidance);
  Command decide(const Observation& obs) override;
  std::string_view type() const override { return "leader_follower"; }
  std::optional<CommandLimits> limits() const override { return CommandLimits{p_.v_max, p_.omega_max}; }
  const LeaderFollowerParams& params() const { return p_; }

 private:
  LeaderFollowerParams p_;
  VelocityPotential avoid_;
  Observation to_slot_;  // the observation with the slot as goal, reused each period
  struct Remembered {
    geometry::Vec2 point;  // world frame
    double time_s;
  };
  std::vector<Remembered> memory_;
  /// The point of the leader's trail to head for, when the slot is out of
  /// sight over the map; nullopt: the slot is in sight (or no map, no trail).
  std::optional<geometry::Vec2> trail_target(const Observation& obs, geometry::Vec2 slot);
  std::unique_ptr<LocalMap> map_;                        // what it sensed, made at its first hit
  std::vector<std::pair<double, std::size_t>> nearest_;  // trail points by squared distance, reused
  std::size_t trail_reached_ = 0;  // the farthest trail point (counted from the leader's start) headed along from
  int blocked_turn_ = 0;           // +1/-1 while blocked and turning on the spot; else 0
  bool turning_away_ = false;      // that turn is away from what blocks (true) or to face the slot
};

/// A prescribed leader: constant forward speed and turn rate (the thesis'
/// straight-line and circling leaders, sections 9.1.2 and 9.1.4), until it
/// reaches its goal if it has one.
class PrescribedMotion final : public Controller {
 public:
  PrescribedMotion(double v, double omega) : cmd_{v, omega} {}
  Command decide(const Observation&) override { return cmd_; }
  std::string_view type() const override { return "prescribed"; }
  std::optional<CommandLimits> limits() const override { return CommandLimits{std::abs(cmd_.v), std::abs(cmd_.omega)}; }

 private:
  Command cmd_;
};

}  // namespace formation::control

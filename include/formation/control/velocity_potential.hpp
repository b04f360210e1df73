#pragma once

#include <array>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "formation/control/controller.hpp"
#include "formation/control/local_map.hpp"
#include "formation/geometry/angle.hpp"

namespace formation::control {

/// Which velocity-potential navigator decides.
enum class NavigatorVariant {
  /// The velocity field steered by memory: what was sensed is kept in a
  /// local map, and when the way to the goal is blocked in it the field's
  /// attraction is toward a point 1-2 m ahead on the cheapest path over
  /// that map, with every vortex turning the way that path goes.
  memory,
  /// The thesis' navigator (eq. 4.53-4.71) with no memory but the flags
  /// below: each step decided from that step's readings alone.
  thesis,
};

/// Parameters of the velocity-potential navigator (thesis section 4.1.4).
/// Defaults are the Player values of appendix H.
struct VelocityPotentialParams {
  NavigatorVariant variant = NavigatorVariant::memory;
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
  // The memory variant's own (ignored by the thesis variant):
  /// Cell side of the local map [m].
  double map_cell = 0.05;
  /// Margin kept from what was sensed beyond the footprint's own radius [m]:
  /// paths avoid cells nearer than radius + this to a sensed point.
  double map_margin = 0.05;
  /// Readings farther than this clear the map but mark nothing: a beam's
  /// spread there makes its end too uncertain to place [m].
  double map_hit_range = 1.6;
  /// The attraction is toward the farthest point of the path this far
  /// ahead (along it) that is in line of sight over the map [m].
  double lookahead = 1.5;
  /// Readings nearer than this add their source and vortex: rho_OR of
  /// eq. 4.62 for the memory variant, which the path keeps clear of what
  /// is farther [m].
  double path_obstacle_radius = 0.5;
  /// The path is planned again at least this often while followed [s].
  double replan_period = 1.0;
  /// With the goal out of sight over the map, the path is followed only
  /// once the robot has gone this long without coming 0.15 m nearer its
  /// goal than it has been, and then until the goal is in sight again;
  /// until then the field alone steers toward the goal [s]. 0: a path
  /// whenever the goal is out of sight. In a crowd of sensed neighbours
  /// that a member keeps making headway through, it spares planning round
  /// every neighbour it saw.
  double plan_after_s = 0.0;
};

/// Velocity-potential navigation (thesis eq. 4.53-4.71): a uniform flow to
/// the goal, slowed inside the goal radius, plus a spiral vortex (source and
/// vortex, eq. 4.43) around the nearest sensed obstacle.
class VelocityPotential final : public Controller {
 public:
  /// With sensed_neighbours the robot has teammates it is not told of, so
  /// any reading may be of one (a swarm member that senses its neighbours).
  explicit VelocityPotential(const VelocityPotentialParams& p = {}, bool sensed_neighbours = false)
      : p_(p),
        sensed_neighbours_(sensed_neighbours),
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
  // What a reading is of, for the memory variant's field.
  enum class Sensed {
    obstacle,   // static: its vortex turns the path's way, weighted by the flow into it
    neighbour,  // a teammate: the thesis' vortex, in full
    unknown,    // either: the path's way, in full
  };

  VelocityPotentialParams p_;
  bool sensed_neighbours_;
  double view_half_angle_rad_;
  double front_half_angle_rad_;
  int committed_turn_ = 0;          // +1/-1 while turning on the spot toward a heading far off; else 0
  int side_ = 0;                    // +1: tangent at theta_n + pi/2; -1: at theta_n - pi/2; 0: not chosen
  double held_s_ = 0.0;             // how long the memory variant's cone brake has held it still, its way clear
  double stopped_s_ = 0.0;          // how long the memory variant's brakes have stopped it while it meant to move
  geometry::Vec2 anchor_{};         // where the memory variant last made headway from
  double stuck_s_ = 0.0;            // how long it has meant to move without leaving anchor_'s neighbourhood
  geometry::Vec2 progress_goal_{};  // with plan_after_s: the goal progress_m_ is measured to
  double progress_m_ = std::numeric_limits<double>::infinity();  // the nearest it has come to that goal
  double no_progress_s_ = 0.0;                                   // how long since it came 0.15 m nearer than before
  // With plan_after_s: on a path, from a stall until the goal is in sight
  // (kept when the path itself is dropped: a plan that failed, a way
  // found shut).
  bool planning_ = false;

  // The thesis' navigator.
  Command decide_thesis(const Observation& obs, std::span<const RangeObservation> extra);
  // The memory variant.
  Command decide_with_memory(const Observation& obs, std::span<const RangeObservation> extra);
  // The point the memory variant's attraction heads for.
  geometry::Vec2 carrot(const Observation& obs);
  // The speed and turn rate that steer toward `resultant` (eq. 4.67-4.71),
  // before braking.
  Command steer(const Observation& obs, geometry::Vec2 resultant, double turn_gain);

  // The nearest remembered points in the beams' blind sectors, as readings
  // within `reach` of the rim.
  std::span<const RangeObservation> remembered_readings(const Observation& obs, double reach);

  static constexpr std::size_t kMemorySectors = 16;
  // What the memory variant keeps, made at the first obstacle sensed, so a
  // robot in the open keeps one pointer.
  struct Memory {
    LocalMap map;
    std::vector<geometry::Vec2> path;                         // the path followed, from where it was planned
    std::size_t path_index = 0;                               // the path point nearest the robot, last step
    double planned_at_s = -1e300;                             // when path was planned
    std::array<RangeObservation, kMemorySectors> remembered;  // what remembered_readings returns
  };
  std::unique_ptr<Memory> memory_;
};

/// The nearest reading that counts as an obstacle: a hit closer than
/// max_range_m from a sensor within view_half_angle_rad of the nose.
/// Returns its index in obs.ranges, or -1.
int nearest_obstacle(const Observation& obs, double max_range_m, double view_half_angle_rad);

}  // namespace formation::control

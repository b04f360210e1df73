#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "formation/geometry/pose2.hpp"
#include "formation/geometry/shapes.hpp"

namespace formation::control {

/// One range reading as a controller sees it, in the robot frame.
struct RangeObservation {
  geometry::Vec2 mount;      ///< sensor position in the robot frame [m]
  double bearing_rad = 0.0;  ///< sensor axis in the robot frame [rad], CCW from forward
  double range_m = 0.0;      ///< measured range from the sensor [m]
  double max_range_m = 0.0;  ///< the sensor's maximum range [m]
  bool hit = false;          ///< false: nothing within max range
  double fov_rad = 0.0;      ///< the beam's full opening angle [rad]
  double min_range_m = 0.0;  ///< readings of anything nearer read as this [m]
};

/// Whether reading r is at its sensor's floor: anything nearer reads as
/// min_range_m, so what it saw may be as near as the mounting.
inline bool at_floor(const RangeObservation& r) { return r.hit && r.range_m <= r.min_range_m + 1e-9; }

/// What a formation follower is told each period: the robot it keeps its
/// place from (the leader, or its predecessor in the chain), as that robot
/// communicates it, and the place to keep (thesis section 4.2).
struct FormationTarget {
  geometry::Pose2 reference_pose;  ///< the reference robot's pose, world frame
  double reference_v = 0.0;        ///< its last forward speed [m/s] (v_L of eq. 4.104)
  double reference_omega = 0.0;    ///< its last turn rate [rad/s] (omega_L)
  double rho_d = 1.0;              ///< desired distance to it [m]; > 0
  double alpha_d = 0.0;            ///< desired bearing of it in the follower's frame [rad]
  /// The way the formation's leader came, oldest first (world frame [m]):
  /// a path that was free, for a follower whose slot lies out of its sight.
  std::span<const geometry::Vec2> trail;
  /// How many points the trail has dropped from its front so far: trail[k]
  /// is the (trail_dropped + k)-th point the leader left.
  std::size_t trail_dropped = 0;
  /// The leader is at its goal: the slots stand still, and a follower goes
  /// to its own as to a point.
  bool leader_arrived = false;
};

/// Everything a controller may know, as plain data: the simulator fills it
/// from its sensors, the hardware backend from its packets.
struct Observation {
  double time_s = 0.0;                       ///< time since the start [s]
  double dt_s = 0.1;                         ///< control period [s]; > 0
  geometry::Pose2 pose;                      ///< the robot's pose in the world frame
  std::optional<geometry::Vec2> goal;        ///< goal position [m], if it has one
  double goal_tolerance_m = 0.1;             ///< arrival distance [m]
  double radius_m = 0.19;                    ///< the robot's footprint radius [m]
  std::vector<RangeObservation> ranges;      ///< one per sensor
  std::optional<FormationTarget> formation;  ///< set for formation followers
  /// Footprints of the teammates whose poses are communicated (world frame).
  std::vector<geometry::Circle> teammates;
};

/// A unicycle command: forward speed [m/s] and turn rate [rad/s, CCW].
struct Command {
  double v = 0.0;
  double omega = 0.0;
};

/// The largest |v| [m/s] and |omega| [rad/s] a controller commands.
struct CommandLimits {
  double v_max_mps = 0.0;
  double omega_max_radps = 0.0;
};

/// A controller: an observation in, a command out. One instance per robot;
/// it may keep state between calls (a chosen turning side, say).
class Controller {
 public:
  virtual ~Controller() = default;
  /// The command for the coming control period.
  virtual Command decide(const Observation& obs) = 0;
  /// The controller's type name as in scenario files.
  virtual std::string_view type() const = 0;
  /// The bounds it keeps its commands within, from its parameters;
  /// nullopt when it has none of its own (the drive's limits apply).
  virtual std::optional<CommandLimits> limits() const { return std::nullopt; }
};

}  // namespace formation::control

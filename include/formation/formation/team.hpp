#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "formation/formation/shapes.hpp"
#include "formation/geometry/angle.hpp"
#include "formation/geometry/pose2.hpp"
#include "formation/geometry/shapes.hpp"

namespace formation::formation {

enum class ShapeKind { platoon, v, custom };
/// The scenario name of a shape.
std::string_view to_string(ShapeKind k);

/// Whom a follower keeps its place from: the leader (the thesis) or the
/// robot ahead of it in its arm of the shape.
enum class Reference { leader, predecessor };

/// Parameters of a formation (thesis chapter 9); a scenario's `formation`
/// section maps onto them one to one.
struct FormationParams {
  ShapeKind shape = ShapeKind::v;
  double spacing_m = 0.75;                        ///< rho_d between neighbours [m] (9.1.4: 0.75 m); > 0
  double angle_rad = geometry::deg_to_rad(30.0);  ///< alpha_d of the V [rad] (9.2.4: 30 deg); in [0, 90 deg)
  /// custom: one slot per follower. With Reference::leader each is relative
  /// to the leader; with predecessor, to the previous slot's robot.
  std::vector<Slot> custom;
  Reference reference = Reference::leader;
  /// Adapt the shape to the corridor the leader measures (section 9.2).
  bool reconfigure = true;
  /// Below this V angle the team becomes a platoon [rad] (appendix I.4.5's
  /// min_alpha). 20 deg keeps the first pair of X80s at 0.75 m spacing
  /// 1.5 sin(20 deg) = 0.51 m apart, more than their 0.38 m diameter.
  double min_angle_rad = geometry::deg_to_rad(20.0);
  /// The V angle only narrows by at least this much at a time [rad], so a
  /// width measured a little differently each step is not an event each step.
  double angle_step_rad = geometry::deg_to_rad(5.0);
  /// The leader's hits this far ahead of it and behind it count toward the
  /// corridor [m] (X80 sonars reach 2.55 m).
  double view_ahead_m = 2.0;
  double view_behind_m = 0.5;
  /// Hits farther than this to the side are not part of the corridor [m].
  double view_side_m = 2.0;
  /// The shape widens again only after the leader has travelled this far
  /// with a wider corridor [m]; <= 0: the depth of the team in single file,
  /// (followers) * spacing, so the last robot is clear of what narrowed it.
  double reopen_distance_m = 0.0;
  /// Formation errors count from this time [s]; >= 0.
  double settle_time_s = 0.0;
};

/// The free corridor around the leader, in its own frame (x ahead, y left):
/// the least lateral distance of the hits on each side within the window.
struct Corridor {
  std::optional<double> left_m;   ///< nearest hit with y >= 0, as y
  std::optional<double> right_m;  ///< nearest hit with y < 0, as -y
  /// Both sides seen: left + right. One: twice that side (the leader is
  /// taken as centred). None: nullopt, open terrain.
  std::optional<double> width() const;
};

/// The corridor from hit points in the robot's frame: those with x in
/// [-behind, ahead] and |y| <= side count.
Corridor measure_corridor(std::span<const geometry::Vec2> hits, double ahead_m, double behind_m, double side_m);

/// A shape as it stands: a V's angle, or a platoon, or the custom slots.
struct ShapeState {
  ShapeKind kind = ShapeKind::v;
  double angle_rad = 0.0;  ///< V only
  bool operator==(const ShapeState&) const = default;
};

/// One change of shape, for metrics.json.
struct Reconfiguration {
  double time_s = 0.0;
  ShapeState from;
  ShapeState to;
  std::string why;
};

/// What one follower is to do now: keep rho_d, alpha_d from `reference`
/// (a robot id).
struct FollowerTarget {
  std::size_t reference = 0;
  double rho_d_m = 0.0;
  double alpha_d_rad = 0.0;
};

/// A leader and its followers: who holds which slot, the shape as the
/// terrain allows it, and the changes of shape. Pure decisions, no sensing:
/// the caller hands in the leader's hit points.
class Team {
 public:
  /// Slots are given out nearest first from the robots' starting poses.
  /// Precondition: followers are distinct ids < poses.size(), none the
  /// leader; custom shapes have a slot per follower.
  Team(const FormationParams& p, std::size_t leader, std::vector<std::size_t> followers,
       std::span<const geometry::Pose2> poses);

  /// Takes the robots' poses now: the trails a chained platoon follows
  /// grow from them. Call once per step, before target().
  void record(std::span<const geometry::Pose2> poses);

  /// With the leader at its goal: where a follower is nearer the leader by
  /// more than kRerankMarginM than the one ranked just ahead of it (in the
  /// row ahead, in a V), the two trade ranks, so followers that came through
  /// a passage in another order fill the slots from the front instead of
  /// standing in each other's way. Call once per step.
  void rerank_from_front(std::span<const geometry::Pose2> poses);
  static constexpr double kRerankMarginM = 0.3;

  /// Reconsiders the shape at time t from the leader's hit points (its own
  /// frame, sensed from the pose last recorded) and its odometer (distance
  /// travelled so far, for reopening).
  void update(double time_s, double leader_travel_m, std::span<const geometry::Vec2> leader_hits);

  /// Keeps what the leader sensed, for settle(): each hit in the world frame
  /// as a disc within which what made it lies (a beam's half-width at its
  /// range). Call once per step.
  void remember(std::span<const geometry::Circle> leader_hits);

  /// With the leader at its goal, the heading the shape stands at, chosen
  /// once as the leader arrives: the leader's own, unless a slot there, or
  /// the way to it from the slot ahead of it in its file or arm, surely
  /// overlaps a footprint [m] with what was remembered; then the nearest
  /// heading (in steps of kRestStep) at which all are surely a footprint
  /// and a margin [m] clear of it; the leader's own when none is. Hits
  /// within a footprint of the leader's way, where nothing was, are left
  /// out. So a leader that turned on its last metres does not point its
  /// file into the wall beside the goal. Shapes whose followers keep their
  /// place from their predecessor stand as they are. Call once per step.
  void settle(bool leader_arrived, double footprint_m, double margin_m);
  static constexpr double kRestStep = geometry::deg_to_rad(5.0);
  /// The heading the shape stands at, while the leader is at its goal.
  std::optional<double> rest_heading() const { return rest_heading_; }

  std::size_t leader() const { return leader_; }
  const std::vector<std::size_t>& followers() const { return followers_; }
  const FormationParams& params() const { return p_; }
  /// The shape now.
  const ShapeState& shape() const { return shape_; }
  /// Follower `robot`'s target now, from the poses last recorded (or the
  /// starting ones). In a platoon with Reference::predecessor it is the
  /// point of the predecessor's trail spacing back along its path, so the
  /// chain goes where the robot ahead went, not where it now faces.
  /// Precondition: it is a follower.
  FollowerTarget target(std::size_t robot) const;
  /// Where follower `robot` should be, given every robot's pose.
  geometry::Vec2 slot_point(std::size_t robot, std::span<const geometry::Pose2> poses) const;
  /// The corridor measured at the last update.
  const Corridor& corridor() const { return corridor_; }
  const std::vector<Reconfiguration>& reconfigurations() const { return events_; }
  /// The leader's way so far, oldest first: a point each kPathStep, the last
  /// kPathKept of them.
  std::span<const geometry::Vec2> leader_path() const { return leader_path_; }
  /// How many points leader_path() has dropped from its front.
  std::size_t leader_path_dropped() const { return leader_path_dropped_; }
  static constexpr double kPathStep = 0.05;       ///< [m]
  static constexpr std::size_t kPathKept = 4000;  ///< points (200 m)

 private:
  ShapeState nominal() const;
  /// The shape a corridor of this width allows, and why.
  ShapeState fit(std::optional<double> width) const;
  /// True when `a` is narrower than `b` (platoon narrowest).
  static bool narrower(const ShapeState& a, const ShapeState& b);
  /// The place spacing back along robot `ahead`'s trail, as a target.
  FollowerTarget on_trail(std::size_t ahead) const;
  /// The target of the follower of rank r as the shape is, before settle().
  FollowerTarget target_of_rank(std::size_t r) const;
  /// With the shape standing at `heading`: whether some slot's way in
  /// surely comes nearer than `clearance_m` to a disc of `seen` (`surely`
  /// true), or may (false).
  bool slots_blocked(double heading, double clearance_m, std::span<const geometry::Circle> seen, bool surely) const;

  FormationParams p_;
  std::size_t leader_;
  std::vector<std::size_t> followers_;
  std::vector<std::size_t> rank_;           // by robot id: 1-based slot rank, 0 for non-members
  std::vector<std::size_t> robot_of_rank_;  // by rank: the robot holding it (0: the leader)
  ShapeState shape_;
  Corridor corridor_;
  double wider_since_m_ = -1.0;  // leader odometer when the corridor first allowed a wider shape; < 0: not
  double custom_half_width_m_ = 0.0;
  std::vector<Reconfiguration> events_;
  std::vector<geometry::Pose2> poses_;               // as last recorded, by robot id
  std::vector<std::vector<geometry::Vec2>> trails_;  // by robot id, oldest first; members only
  std::vector<geometry::Vec2> leader_path_;          // oldest first
  std::size_t leader_path_dropped_ = 0;
  std::vector<geometry::Circle> seen_;                      // the leader's hits, one a kSeenCell cell
  std::unordered_map<std::uint64_t, std::size_t> seen_at_;  // cell -> its hit in seen_
  std::optional<double> rest_heading_;
};

}  // namespace formation::formation

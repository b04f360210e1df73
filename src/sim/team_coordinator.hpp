#pragma once

// The formation's coordinator: between sensing and deciding, it turns the
// leader's readings into the terrain its team adapts to, reshapes the team
// (formation::Team) and gives each follower its target; after the step it
// records the trails and measures the formation error. sim's own: the
// simulation loop holds one when a formation runs.

#include <cstddef>
#include <span>
#include <vector>

#include "formation/control/controller.hpp"
#include "formation/formation/team.hpp"
#include "formation/robot/kinematics.hpp"
#include "formation/robot/robot_model.hpp"
#include "formation/sim/metrics.hpp"

namespace formation::sim::detail {

/// What the coordinator reads of the loop each step, by robot id.
struct TeamState {
  double time_s = 0.0;
  std::span<const geometry::Pose2> poses;
  std::span<const robot::Twist> executed;  ///< over the last step
  std::span<const robot::RangeReading> leader_readings;
  bool leader_arrived = false;
  double leader_travel_m = 0.0;  ///< the leader's odometer
};

class TeamCoordinator {
 public:
  /// The team of `leader` and every other robot of `models` (by id), in
  /// the formation `params` describes, slots given out from `poses`.
  TeamCoordinator(const formation::FormationParams& params, std::size_t leader,
                  std::span<const robot::RobotModel* const> models, std::span<const geometry::Pose2> poses);

  const formation::Team& team() const { return team_; }
  std::size_t leader() const { return team_.leader(); }
  /// Whether `id` (a robot of the team) is one of the followers.
  bool follows(std::size_t id) const { return id != team_.leader(); }

  /// Between sensing and deciding: the leader's hits on the terrain (not
  /// on its own followers, whose poses it is told) reshape the team, and
  /// every follower's target is set from the poses now.
  void coordinate(const TeamState& now);
  /// Follower id's target, as coordinate() set it.
  const control::FormationTarget& target(std::size_t id) const { return targets_[id]; }
  /// What follower id is told of its team, appended to out: every other
  /// member's disc, as the thesis' central controller knew them all.
  void teammates(std::size_t id, std::span<const geometry::Pose2> poses, std::vector<geometry::Circle>& out) const;

  /// After a step, with the poses it reached at time t: the trails grow,
  /// and the formation error is measured into f (from the settle time on).
  void after_step(double t, std::span<const geometry::Pose2> poses, FormationMetrics& f);

 private:
  formation::Team team_;
  std::vector<robot::RangeSensorSpec> leader_sensors_;
  std::vector<double> radius_;                     // by robot id
  double max_radius_ = 0.0;                        // of any member [m]
  std::vector<control::FormationTarget> targets_;  // by robot id; followers' only
  std::vector<geometry::Vec2> hits_;               // the leader's hits on the terrain, its own frame
  std::vector<geometry::Circle> seen_;             // the same, world frame, with their beams' spread
};

}  // namespace formation::sim::detail

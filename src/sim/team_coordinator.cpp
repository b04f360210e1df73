#include "sim/team_coordinator.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace formation::sim::detail {

using geometry::Circle;
using geometry::Pose2;
using geometry::Vec2;

namespace {
// A leader's reading this near a follower's footprint is taken as a hit on it [m].
constexpr double kMemberHitMargin = 0.05;
// A formation at rest turns its slots until each keeps this much more than
// a footprint from what the leader sensed [m], so a follower stopped a
// little off its slot is still clear of the wall.
constexpr double kRestMargin = 0.05;
// What the leader sensed, for that, is its hits placed within this [m]
// (a beam's half-width at the range: an X80 sonar's up to 1.1 m away, any
// of its infrared ones); a farther echo of a corner may lie well inside a
// gap.
constexpr double kRestSpreadMax = 0.1;

std::vector<std::size_t> all_but(std::size_t leader, std::size_t n) {
  assert(leader < n);
  std::vector<std::size_t> followers;
  for (std::size_t id = 0; id < n; ++id)
    if (id != leader) followers.push_back(id);
  return followers;
}
}  // namespace

TeamCoordinator::TeamCoordinator(const formation::FormationParams& params, std::size_t leader,
                                 std::span<const robot::RobotModel* const> models, std::span<const Pose2> poses)
    : team_(params, leader, all_but(leader, models.size()), poses),
      leader_sensors_(models[leader]->sensors),
      targets_(models.size()) {
  assert(models.size() == poses.size());
  radius_.reserve(models.size());
  for (const robot::RobotModel* m : models) {
    radius_.push_back(m->radius_m);
    max_radius_ = std::max(max_radius_, m->radius_m);
  }
  hits_.reserve(leader_sensors_.size());
  seen_.reserve(leader_sensors_.size());
}

void TeamCoordinator::coordinate(const TeamState& now) {
  const std::size_t leader = team_.leader();
  assert(now.leader_readings.size() == leader_sensors_.size());
  // With the leader in, followers out of rank order trade ranks (docs/controllers.md).
  if (now.leader_arrived) team_.rerank_from_front(now.poses);
  // The leader's hit points in its own frame: it measures the corridor
  // across its heading (section 9.2, without the thesis' world-y fault).
  const Pose2& lp = now.poses[leader];
  hits_.clear();
  seen_.clear();
  for (std::size_t k = 0; k < now.leader_readings.size(); ++k) {
    const robot::RangeReading& r = now.leader_readings[k];
    if (!r.hit) continue;
    const Pose2& mount = leader_sensors_[k].mount;
    const Vec2 local = mount.position + r.range_m * geometry::unit(mount.theta);
    const Vec2 world = lp.position + rotate(local, lp.theta);
    // Hits on its own followers, whose poses it is told, are not terrain.
    const bool on_member = std::any_of(team_.followers().begin(), team_.followers().end(), [&](std::size_t id) {
      const double reach = radius_[id] + kMemberHitMargin;
      return norm2(world - now.poses[id].position) <= reach * reach;
    });
    if (on_member) continue;
    hits_.push_back(local);
    // What made the echo lies within the beam's half-width at its range;
    // a far one places it too loosely to tell where a slot may stand.
    const double spread = r.range_m * std::tan(0.5 * leader_sensors_[k].fov_rad);
    if (spread <= kRestSpreadMax) seen_.push_back({world, spread});
  }
  team_.remember(seen_);
  team_.update(now.time_s, now.leader_travel_m, hits_);
  team_.settle(now.leader_arrived, max_radius_, kRestMargin);
  for (std::size_t id : team_.followers()) {
    const formation::FollowerTarget t = team_.target(id);
    targets_[id] = control::FormationTarget{.reference_pose = now.poses[t.reference],
                                            .reference_v = now.executed[t.reference].v,
                                            .reference_omega = now.executed[t.reference].omega,
                                            .rho_d = t.rho_d_m,
                                            .alpha_d = t.alpha_d_rad,
                                            .trail = team_.leader_path(),
                                            .trail_dropped = team_.leader_path_dropped(),
                                            .leader_arrived = now.leader_arrived};
  }
}

void TeamCoordinator::teammates(std::size_t id, std::span<const Pose2> poses, std::vector<Circle>& out) const {
  const std::size_t leader = team_.leader();
  out.push_back({poses[leader].position, radius_[leader]});
  for (std::size_t other : team_.followers()) {
    if (other != id) out.push_back({poses[other].position, radius_[other]});
  }
}

void TeamCoordinator::after_step(double t, std::span<const Pose2> poses, FormationMetrics& f) {
  // The poses after the step: trails and the targets coordinate() reads next.
  team_.record(poses);
  const bool settled = t >= team_.params().settle_time_s - 1e-9;
  f.final_error_m = 0.0;
  for (std::size_t id : team_.followers()) {
    const double e = distance(poses[id].position, team_.slot_point(id, poses));
    f.final_error_m = std::max(f.final_error_m, e);
    if (!settled) continue;
    f.sum_squared_error_m2 += e * e;
    ++f.samples;
    f.max_error_m = std::max(f.max_error_m, e);
  }
}

}  // namespace formation::sim::detail

#include "formation/sim/simulation.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <limits>

namespace formation::sim {

using geometry::Circle;
using geometry::Pose2;
using geometry::Vec2;

namespace {
// A leader's reading this near a follower's footprint is taken as a hit on it [m].
constexpr double kMemberHitMargin = 0.05;
}  // namespace

std::string_view to_string(StopCondition s) {
  switch (s) {
    case StopCondition::all_arrived:
      return "all_arrived";
    case StopCondition::first_arrived:
      return "first_arrived";
    case StopCondition::leader_arrived:
      return "leader_arrived";
    case StopCondition::max_time:
      return "max_time";
  }
  return "max_time";
}

Simulation::Simulation(world::World world, std::vector<RobotSetup> robots, const SimConfig& config)
    : world_(std::move(world)), config_(config) {
  assert(config_.dt_s > 0.0 && config_.max_time_s > 0.0);
  // Compare ticks, not accumulated times: max_time / dt steps, rounded
  // (clamped in double first, so the cast cannot overflow).
  max_ticks_ = static_cast<std::int64_t>(std::clamp(std::round(config_.max_time_s / config_.dt_s), 0.0, 4.0e18));
  const std::size_t n = robots.size();
  static_.reserve(n);
  std::size_t offset = 0;
  for (std::size_t id = 0; id < n; ++id) {
    RobotSetup& r = robots[id];
    poses_.push_back({r.pose.position, geometry::wrap_angle(r.pose.theta)});
    discs_.push_back({r.pose.position, r.model.radius_m});
    noise_.emplace_back(config_.seed, id, static_cast<std::uint64_t>(sensing::StreamPurpose::range_noise));
    reading_offset_.push_back(offset);
    offset += r.model.sensors.size();
    control::Observation obs;
    obs.dt_s = config_.dt_s;
    obs.radius_m = r.model.radius_m;
    for (const auto& s : r.model.sensors) {
      obs.ranges.push_back({s.mount.position, s.mount.theta, s.max_range_m, s.max_range_m, false, s.fov_rad,
                            s.min_range_m});
    }
    if (r.goal) {
      obs.goal = r.goal->position;
      obs.goal_tolerance_m = r.goal->tolerance_m;
    }
    observations_.push_back(std::move(obs));
    static_.push_back({std::move(r.name), std::move(r.role), std::move(r.model), r.goal, std::move(r.controller)});
  }
  readings_.resize(offset);
  previous_poses_ = poses_;
  commands_.assign(n, {});
  executed_.assign(n, {});
  obstacle_contact_.assign(n, 0);
  robot_contact_.assign(n, 0);
  metrics_.robots.assign(n, {});
  if (config_.formation && config_.leader < n) {
    std::vector<std::size_t> followers;
    for (std::size_t id = 0; id < n; ++id)
      if (id != config_.leader) followers.push_back(id);
    team_.emplace(*config_.formation, config_.leader, std::move(followers), poses_);
    leader_hits_.reserve(static_[config_.leader].model.sensors.size());
    metrics_.formation.emplace();
  }
  measure();
  update_stop();
}

std::string_view Simulation::controller_type() const {
  if (team_) return "leader_follower";
  for (const Static& s : static_) {
    if (s.controller) return s.controller->type();
  }
  return "none";
}

std::span<const sensing::RangeReading> Simulation::readings(std::size_t id) const {
  return std::span<const sensing::RangeReading>(readings_).subspan(reading_offset_[id],
                                                                   static_[id].model.sensors.size());
}

void Simulation::step() {
  assert(!done());
  sense();
  reshape();
  decide();
  act();
  ++tick_;
  measure();
  update_stop();
}

bool Simulation::active(std::size_t id) const {
  // An arrived robot stops, unless it is a follower: the formation goes on.
  const bool follower = team_ && id != team_->leader();
  return static_[id].controller && (follower || !metrics_.robots[id].arrived);
}

void Simulation::sense() {
  // Every robot senses the same snapshot: discs_ holds the poses at the step's start.
  for (std::size_t id = 0; id < poses_.size(); ++id) discs_[id].center = poses_[id].position;
  const sensing::RobotDiscs others{discs_, 0};
  for (std::size_t id = 0; id < poses_.size(); ++id) {
    if (!active(id)) continue;
    const Static& s = static_[id];
    const auto out = std::span<sensing::RangeReading>(readings_).subspan(reading_offset_[id], s.model.sensors.size());
    rays_cast_ += sensing::read_sensors(world_, {others.discs, id}, poses_[id], s.model, noise_[id], out);
    control::Observation& obs = observations_[id];
    obs.time_s = time();
    obs.pose = poses_[id];
    for (std::size_t k = 0; k < out.size(); ++k) {
      obs.ranges[k].range_m = out[k].range_m;
      obs.ranges[k].hit = out[k].hit;
    }
  }
}

void Simulation::reshape() {
  if (!team_) return;
  // The leader's hit points in its own frame: it measures the corridor
  // across its heading (section 9.2, without the thesis' world-y fault).
  const std::size_t leader = team_->leader();
  // Hits on its own followers, whose poses it is told, are not terrain.
  const Pose2& lp = poses_[leader];
  leader_hits_.clear();
  for (const control::RangeObservation& r : observations_[leader].ranges) {
    if (!r.hit) continue;
    const Vec2 local = r.mount + r.range_m * geometry::unit(r.bearing_rad);
    const Vec2 world = lp.position + rotate(local, lp.theta);
    const bool on_member = std::any_of(team_->followers().begin(), team_->followers().end(), [&](std::size_t id) {
      const double reach = static_[id].model.radius_m + kMemberHitMargin;
      return norm2(world - poses_[id].position) <= reach * reach;
    });
    if (!on_member) leader_hits_.push_back(local);
  }
  team_->update(time(), metrics_.robots[leader].path_length_m, leader_hits_);
  for (std::size_t id : team_->followers()) {
    // Every member's pose is shared with the followers, as the thesis'
    // central controller knew them all.
    std::vector<Circle>& mates = observations_[id].teammates;
    mates.clear();
    mates.push_back({poses_[leader].position, static_[leader].model.radius_m});
    for (std::size_t other : team_->followers()) {
      if (other != id) mates.push_back({poses_[other].position, static_[other].model.radius_m});
    }
    const formation::FollowerTarget t = team_->target(id);
    observations_[id].formation = control::FormationTarget{poses_[t.reference], executed_[t.reference].v,
                                                           executed_[t.reference].omega, t.rho_d_m, t.alpha_d_rad};
  }
}

void Simulation::decide() {
  for (std::size_t id = 0; id < poses_.size(); ++id) {
    if (!active(id)) {
      commands_[id] = {};
      continue;
    }
    const Static& s = static_[id];
    const control::Command c = s.controller->decide(observations_[id]);
    const bool finite = std::isfinite(c.v) && std::isfinite(c.omega);
    assert(finite);
    commands_[id] =
        finite ? robot::clamp_twist({c.v, c.omega}, s.model.v_max_mps, s.model.omega_max_radps) : robot::Twist{};
  }
}

bool Simulation::blocked_by_world(const Circle& disc, Vec2 from) const {
  // Check the end, and points along the way when a step is long enough to
  // jump a thin wall.
  const double len = distance(from, disc.center);
  const int pieces = std::max(1, static_cast<int>(std::ceil(len / (0.5 * disc.radius))));
  for (int k = 1; k <= pieces; ++k) {
    const Vec2 c = from + (disc.center - from) * (static_cast<double>(k) / pieces);
    if (world_.clearance({c, disc.radius}, disc.radius) < 0.0) return true;
  }
  return false;
}

std::optional<std::size_t> Simulation::blocking_robot(std::size_t id, const Circle& disc, Vec2 from) const {
  // The whole way, not just the end: two robots meeting head-on at a large
  // dt must not pass through each other. The arc is taken as its chord.
  const geometry::Segment path{from, disc.center};
  for (std::size_t j = 0; j < poses_.size(); ++j) {
    if (j == id) continue;
    const double reach = disc.radius + static_[j].model.radius_m;
    if (norm2(geometry::closest_point(path, poses_[j].position) - poses_[j].position) < reach * reach) return j;
  }
  return std::nullopt;
}

void Simulation::act() {
  previous_poses_ = poses_;
  // Sequential in id order against the poses already carried out, so no two
  // footprints ever overlap and the outcome does not depend on threads.
  for (std::size_t id = 0; id < poses_.size(); ++id) {
    const robot::Twist cmd = commands_[id];
    const Pose2 from = poses_[id];
    Pose2 to = robot::integrate_arc(from, cmd, config_.dt_s);
    const Circle disc{to.position, static_[id].model.radius_m};
    bool hit_obstacle = false;
    bool hit_robot = false;
    if (cmd.v != 0.0) {
      hit_obstacle = blocked_by_world(disc, from.position);
      hit_robot = !hit_obstacle && blocking_robot(id, disc, from.position).has_value();
    }
    if (hit_obstacle || hit_robot) {
      // Stalled, as in Stage: the translation is not carried out.
      to = {from.position, geometry::wrap_angle(from.theta + cmd.omega * config_.dt_s)};
      executed_[id] = {0.0, cmd.omega};
    } else {
      executed_[id] = cmd;
    }
    RobotMetrics& m = metrics_.robots[id];
    if (hit_obstacle && !obstacle_contact_[id]) {
      ++m.obstacle_collisions;
      ++metrics_.obstacle_collisions;
    }
    if (hit_robot && !robot_contact_[id]) {
      ++m.robot_collisions;
      ++metrics_.robot_collisions;
    }
    obstacle_contact_[id] = hit_obstacle;
    robot_contact_[id] = hit_robot;
    poses_[id] = to;
  }
}

void Simulation::measure() {
  const double t = time();
  if (team_) {
    // The poses after the step: trails and the targets reshape() reads next.
    team_->record(poses_);
    FormationMetrics& f = *metrics_.formation;
    const bool settled = t >= team_->params().settle_time_s - 1e-9;
    f.final_error_m = 0.0;
    for (std::size_t id : team_->followers()) {
      const double e = distance(poses_[id].position, team_->slot_point(id, poses_));
      f.final_error_m = std::max(f.final_error_m, e);
      if (!settled) continue;
      f.sum_squared_error_m2 += e * e;
      ++f.samples;
      f.max_error_m = std::max(f.max_error_m, e);
    }
  }
  const world::World& w = world_;
  const bool has_geometry = !w.polygons().empty() || !w.circles().empty() || w.bounds() || w.map();
  const geometry::Rect ext = w.extent();
  const double diag = distance(ext.min, ext.max);
  const Vec2 mid = (ext.min + ext.max) * 0.5;
  for (std::size_t id = 0; id < poses_.size(); ++id) {
    RobotMetrics& m = metrics_.robots[id];
    m.path_length_m += distance(previous_poses_[id].position, poses_[id].position);
    const Static& s = static_[id];
    if (s.goal && !m.arrived && distance(poses_[id].position, s.goal->position) <= s.goal->tolerance_m) {
      m.arrived = true;
      m.arrival_time_s = t;
      ++metrics_.arrived_count;
    }
    if (has_geometry) {
      // Only the least clearance is reported, so search no farther than it.
      const double cap = metrics_.min_obstacle_clearance_m ? *metrics_.min_obstacle_clearance_m
                                                           : distance(poses_[id].position, mid) + diag + 1.0;
      const double c = w.clearance({poses_[id].position, s.model.radius_m}, cap);
      if (!metrics_.min_obstacle_clearance_m || c < *metrics_.min_obstacle_clearance_m)
        metrics_.min_obstacle_clearance_m = c;
    }
  }
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    for (std::size_t j = i + 1; j < poses_.size(); ++j) {
      const double sep =
          distance(poses_[i].position, poses_[j].position) - static_[i].model.radius_m - static_[j].model.radius_m;
      if (!metrics_.min_robot_separation_m || sep < *metrics_.min_robot_separation_m)
        metrics_.min_robot_separation_m = sep;
    }
  }
}

double FormationMetrics::rms_error_m() const {
  return samples > 0 ? std::sqrt(sum_squared_error_m2 / static_cast<double>(samples)) : 0.0;
}

void Simulation::update_stop() {
  const std::size_t n = poses_.size();
  std::size_t with_goal = 0;
  for (std::size_t id = 0; id < n; ++id) with_goal += static_[id].goal.has_value();
  const std::size_t arrived = metrics_.arrived_count;
  switch (config_.stop) {
    case StopCondition::all_arrived:
      if (with_goal > 0 && arrived == with_goal) stop_reason_ = "all_arrived";
      break;
    case StopCondition::first_arrived:
      if (arrived > 0) stop_reason_ = "first_arrived";
      break;
    case StopCondition::leader_arrived:
      if (config_.leader < n && metrics_.robots[config_.leader].arrived) stop_reason_ = "leader_arrived";
      break;
    case StopCondition::max_time:
      break;
  }
  if (!stop_reason_ && tick_ >= max_ticks_) stop_reason_ = "max_time";
}

std::uint64_t Simulation::state_hash() const {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
  auto feed = [&h](std::uint64_t v) {
    for (int b = 0; b < 8; ++b) {
      h ^= (v >> (8 * b)) & 0xff;
      h *= 1099511628211ULL;
    }
  };
  feed(static_cast<std::uint64_t>(tick_));
  for (const Pose2& p : poses_) {
    feed(std::bit_cast<std::uint64_t>(p.position.x));
    feed(std::bit_cast<std::uint64_t>(p.position.y));
    feed(std::bit_cast<std::uint64_t>(p.theta));
  }
  return h;
}

}  // namespace formation::sim

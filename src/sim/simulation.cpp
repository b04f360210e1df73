#include "formation/sim/simulation.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <limits>

#include "sim/simulated_plant.hpp"
#include "sim/team_coordinator.hpp"
#include "sim/worker_pool.hpp"
#include "world/disc_index.hpp"
#include "world/separation.hpp"

namespace formation::sim {

using geometry::Circle;
using geometry::Pose2;
using geometry::Vec2;

namespace {
// Robots a worker takes at a time: enough to outweigh the hand-over.
constexpr std::size_t kGrain = 256;
// The robot index's cells [m]: about a robot's sensing reach in three.
constexpr double kIndexCell = 1.0;
// Before any separation is known, pairs are first sought this near [m].
constexpr double kFirstSeparationCap = 4.0;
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
    case StopCondition::team_arrived:
      return "team_arrived";
  }
  return "max_time";
}

std::string_view to_string(StopReason r) {
  switch (r) {
    case StopReason::all_arrived:
      return "all_arrived";
    case StopReason::first_arrived:
      return "first_arrived";
    case StopReason::leader_arrived:
      return "leader_arrived";
    case StopReason::team_arrived:
      return "team_arrived";
    case StopReason::max_time:
      return "max_time";
    case StopReason::interrupted:
      return "interrupted";
    case StopReason::link_lost:
      return "link_lost";
  }
  return "max_time";
}

Simulation::Simulation(world::World world, std::vector<RobotSetup> robots, const SimConfig& config)
    : Simulation(std::move(world), std::move(robots), config, nullptr) {}

Simulation::Simulation(world::World world, std::vector<RobotSetup> robots, const SimConfig& config,
                       std::unique_ptr<plant::Plant> plant)
    : world_(std::move(world)),
      config_(config),
      index_(std::make_unique<world::DiscIndex>()),
      pool_(std::make_unique<detail::WorkerPool>(config.threads)),
      plant_(std::move(plant)) {
  assert(config_.dt_s > 0.0 && config_.max_time_s > 0.0 && config_.communication_radius_m >= 0.0);
  // Compare ticks, not accumulated times: max_time / dt steps, rounded
  // (clamped in double first, so the cast cannot overflow).
  max_ticks_ = static_cast<std::int64_t>(std::clamp(std::round(config_.max_time_s / config_.dt_s), 0.0, 4.0e18));
  const std::size_t n = robots.size();
  static_.reserve(n);
  poses_.reserve(n);
  std::uint32_t offset = 0;
  for (std::size_t id = 0; id < n; ++id) {
    RobotSetup& r = robots[id];
    const robot::RobotModel& m = r.shared_model ? *r.shared_model : r.model;
    poses_.push_back({r.pose.position, geometry::wrap_angle(r.pose.theta)});
    reading_offset_.push_back(offset);
    offset += static_cast<std::uint32_t>(m.sensors.size());
    max_radius_ = std::max(max_radius_, m.radius_m);
    model_of_.push_back(static_cast<std::uint32_t>(model_index(m)));
    static_.push_back({std::move(r.name), r.role, r.goal, std::move(r.controller)});
  }
  readings_.resize(offset);
  for (std::size_t id = 0; id < n; ++id) {
    const robot::RobotModel& m = model(id);
    for (std::size_t k = 0; k < m.sensors.size(); ++k)
      readings_[reading_offset_[id] + k] = {m.sensors[k].max_range_m, false};
  }
  previous_poses_ = poses_;
  commands_.assign(n, {});
  executed_.assign(n, {});
  contacts_.assign(n, {});
  in_contact_.assign(n, {});
  centers_.resize(n);
  metrics_.robots.assign(n, {});
  scratch_.resize(static_cast<std::size_t>(pool_->threads()));
  if (!plant_) {
    // The plant reads these arrays, which keep their size from here on.
    auto sim = std::make_unique<detail::SimulatedPlant>(
        world_, detail::SimulatedRobots{models_, model_of_, poses_, index_.get()}, config_.seed, *pool_);
    simulated_ = sim.get();
    plant_ = std::move(sim);
  }
  if (config_.formation && config_.leader < n) {
    std::vector<const robot::RobotModel*> models(n);
    for (std::size_t id = 0; id < n; ++id) models[id] = &model(id);
    team_ = std::make_unique<detail::TeamCoordinator>(*config_.formation, config_.leader, models, poses_);
    metrics_.formation.emplace();
  }
  measure();
  update_stop();
}

Simulation::~Simulation() = default;

std::size_t Simulation::model_index(const robot::RobotModel& m) {
  for (std::size_t i = 0; i < models_.size(); ++i) {
    if (models_[i] == m) return i;
  }
  models_.push_back(m);
  return models_.size() - 1;
}

const formation::Team* Simulation::team() const { return team_ ? &team_->team() : nullptr; }

std::string_view Simulation::controller_type() const {
  if (team_) return "leader_follower";
  for (const Static& s : static_) {
    if (s.controller) return s.controller->type();
  }
  return "none";
}

std::span<const robot::RangeReading> Simulation::readings(std::size_t id) const {
  return std::span<const robot::RangeReading>(readings_).subspan(reading_offset_[id], model(id).sensors.size());
}

std::uint64_t Simulation::rays_cast() const { return simulated_ ? simulated_->rays_cast() : 0; }

void Simulation::step() {
  assert(!done());
  // Every robot senses the same snapshot: the poses at the step's start,
  // indexed by the last measure().
  if (team_) {
    // The leader's readings reshape the team between sensing and deciding.
    sense_all();
    const std::size_t leader = team_->leader();
    team_->coordinate({.time_s = time(),
                       .poses = poses_,
                       .executed = executed_,
                       .leader_readings = readings(leader),
                       .leader_arrived = metrics_.robots[leader].arrived,
                       .leader_travel_m = metrics_.robots[leader].path_length_m});
    pool_->for_chunks(poses_.size(), kGrain, [this](std::size_t b, std::size_t e, int slot) {
      for (std::size_t id = b; id < e; ++id) decide_robot(id, scratch_[static_cast<std::size_t>(slot)]);
    });
  } else {
    // Each robot senses and decides at once, in the index's order, so
    // robots near one another are sensed one after another and share what
    // is in the cache (the map around them, their neighbours); each writes
    // only its own slots, so the order changes nothing else.
    const std::span<const world::DiscIndex::Entry> order = index_->entries();
    assert(order.size() == poses_.size());
    pool_->for_chunks(order.size(), kGrain, [this, order](std::size_t b, std::size_t e, int slot) {
      Scratch& s = scratch_[static_cast<std::size_t>(slot)];
      for (std::size_t k = b; k < e; ++k) {
        const std::size_t id = order[k].id;
        sense_robot(id, slot);
        decide_robot(id, s);
      }
    });
  }
  act();
  ++tick_;
  measure();
  update_stop();
  if (done()) plant_->stop();
}

void Simulation::sense_all() {
  const std::span<const world::DiscIndex::Entry> order = index_->entries();
  pool_->for_chunks(order.size(), kGrain, [this, order](std::size_t b, std::size_t e, int slot) {
    for (std::size_t k = b; k < e; ++k) {
      sense_robot(order[k].id, slot);
    }
  });
}

void Simulation::sense_robot(std::size_t id, int slot) {
  if (active(id)) plant_->sense(id, readings_span(id), slot);
}

bool Simulation::active(std::size_t id) const {
  // An arrived robot stops, unless it is a follower: the formation goes on.
  const bool follower = team_ && team_->follows(id);
  return static_[id].controller && (follower || !metrics_.robots[id].arrived);
}

void Simulation::decide_robot(std::size_t id, Scratch& s) {
  if (!active(id)) {
    commands_[id] = {};
    return;
  }
  const robot::RobotModel& m = model(id);
  const Static& st = static_[id];
  control::Observation& obs = s.obs;
  obs.time_s = time();
  obs.dt_s = config_.dt_s;
  obs.pose = poses_[id];
  obs.radius_m = m.radius_m;
  obs.goal.reset();
  if (st.goal) {
    obs.goal = st.goal->position;
    obs.goal_tolerance_m = st.goal->tolerance_m;
  }
  const auto r = readings(id);
  obs.ranges.resize(r.size());
  for (std::size_t k = 0; k < r.size(); ++k) {
    const robot::RangeSensorSpec& spec = m.sensors[k];
    obs.ranges[k] = {.mount = spec.mount.position,
                     .bearing_rad = spec.mount.theta,
                     .range_m = r[k].range_m,
                     .max_range_m = spec.max_range_m,
                     .hit = r[k].hit,
                     .fov_rad = spec.fov_rad,
                     .min_range_m = spec.min_range_m};
  }
  obs.formation.reset();
  obs.teammates.clear();
  if (team_ && team_->follows(id)) {
    obs.formation = team_->target(id);
    team_->teammates(id, poses_, obs.teammates);
  } else if (config_.communication_radius_m > 0.0) {
    const double radius = config_.communication_radius_m;
    const Vec2 p = poses_[id].position;
    index_->visit_near(p, radius, [&](const world::DiscIndex::Entry& e) {
      if (e.id != id && norm2(e.center - p) <= radius * radius)
        obs.teammates.push_back({e.center, models_[model_of_[e.id]].radius_m});
    });
  }
  const control::Command c = st.controller->decide(obs);
  const bool finite = std::isfinite(c.v) && std::isfinite(c.omega);
  assert(finite);
  commands_[id] = finite ? robot::clamp_twist({c.v, c.omega}, m.v_max_mps, m.omega_max_radps) : robot::Twist{};
}

void Simulation::act() {
  previous_poses_ = poses_;
  plant_->act(commands_, config_.dt_s, {poses_, executed_, contacts_});
  if (!simulated_) check_reported();
  if (!plant_->reports_contacts()) judge_contacts();
  for (std::size_t id = 0; id < poses_.size(); ++id) count_contacts(id, contacts_[id]);
}

void Simulation::check_reported() {
  // What real robots report comes from outside: a number that is not
  // finite would poison the index and every measure after it. The run
  // ends there, as when a link fails, with every robot stopped.
  for (std::size_t id = 0; id < poses_.size(); ++id) {
    Pose2& p = poses_[id];
    const robot::Twist& t = executed_[id];
    if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y) || !std::isfinite(p.theta) ||
        !std::isfinite(t.v) || !std::isfinite(t.omega)) {
      plant_->stop();
      throw plant::LinkLost("robot " + name(id) + " reported a pose or twist that is not a finite number");
    }
    p.theta = geometry::wrap_angle(p.theta);
  }
}

void Simulation::judge_contacts() {
  // The robots moved themselves: a contact is a footprint, where the plant
  // says it is, overlapping an obstacle or another robot.
  const std::size_t n = poses_.size();
  for (std::size_t id = 0; id < n; ++id) {
    const Circle disc{poses_[id].position, model(id).radius_m};
    plant::Contact& c = contacts_[id];
    c.obstacle = world_.clearance(disc, disc.radius) < 0.0;
    c.robot = false;
    // A handful of real robots: every pair.
    for (std::size_t other = 0; other < n && !c.robot; ++other) {
      if (other == id) continue;
      const double reach = disc.radius + model(other).radius_m;
      c.robot = norm2(poses_[other].position - disc.center) < reach * reach;
    }
  }
}

void Simulation::count_contacts(std::size_t id, plant::Contact c) {
  // An event when a contact begins, not every step it lasts.
  RobotMetrics& m = metrics_.robots[id];
  plant::Contact& before = in_contact_[id];
  if (c.obstacle && !before.obstacle) {
    ++m.obstacle_collisions;
    ++metrics_.obstacle_collisions;
  }
  if (c.robot && !before.robot) {
    ++m.robot_collisions;
    ++metrics_.robot_collisions;
  }
  before = c;
}

double Simulation::nearest_separation(std::size_t id, double cap) const {
  // Pairs are counted from their lower id, and only nearer than cap matter.
  const Vec2 p = poses_[id].position;
  const double r = model(id).radius_m;
  double best = cap;
  index_->visit_near(p, cap + r + max_radius_, [&](const world::DiscIndex::Entry& e) {
    if (e.id <= id) return;
    best = std::min(best, std::sqrt(norm2(e.center - p)) - r - models_[model_of_[e.id]].radius_m);
  });
  return best;
}

void Simulation::measure() {
  const std::size_t n = poses_.size();
  const double t = time();
  for (std::size_t id = 0; id < n; ++id) centers_[id] = poses_[id].position;
  index_->rebuild(centers_, kIndexCell);
  if (team_) team_->after_step(t, poses_, *metrics_.formation);
  for (std::size_t id = 0; id < n; ++id) {
    RobotMetrics& m = metrics_.robots[id];
    m.path_length_m += distance(previous_poses_[id].position, poses_[id].position);
    const Static& s = static_[id];
    if (s.goal && !m.arrived && distance(poses_[id].position, s.goal->position) <= s.goal->tolerance_m) {
      m.arrived = true;
      m.arrival_time_s = t;
      ++metrics_.arrived_count;
    }
  }
  if (team_) {
    // The team is in: its leader at the goal, every follower in its slot
    // (as near as the leader must come to the goal).
    FormationMetrics& f = *metrics_.formation;
    const std::size_t leader = team_->leader();
    const std::optional<Goal>& g = static_[leader].goal;
    if (!f.team_arrival_time_s && g && metrics_.robots[leader].arrived && f.final_error_m <= g->tolerance_m) {
      f.team_arrival_time_s = t;
    }
  }
  // The least clearance and separation: each robot searches no farther than
  // the least found so far, so the cost is that of its neighbourhood. Mins
  // are exact whatever the order, so the threads cannot change them.
  const world::World& w = world_;
  const bool has_geometry = !w.polygons().empty() || !w.circles().empty() || w.bounds() || w.map();
  const geometry::Rect ext = w.extent();
  const double diag = distance(ext.min, ext.max);
  const Vec2 mid = (ext.min + ext.max) * 0.5;
  std::optional<double> clearance0 = metrics_.min_obstacle_clearance_m;
  if (has_geometry && !clearance0 && n > 0) {
    // The first measure: one robot's clearance, found the long way, caps
    // everyone else's search (else each would search the whole world).
    const double r = model(0).radius_m;
    const double cap = distance(poses_[0].position, mid) + diag + 1.0;
    const double d = w.signed_distance(poses_[0].position, cap + r);
    if (d < cap + r) clearance0 = d - r;
  }
  const double separation_cap = metrics_.min_robot_separation_m.value_or(kFirstSeparationCap);
  for (Scratch& s : scratch_) {
    s.clearance = std::numeric_limits<double>::infinity();
    s.separation = std::numeric_limits<double>::infinity();
  }
  // In the index's order, as in sensing: neighbours one after another.
  const std::span<const world::DiscIndex::Entry> order = index_->entries();
  pool_->for_chunks(n, kGrain, [&](std::size_t b, std::size_t e, int slot) {
    Scratch& s = scratch_[static_cast<std::size_t>(slot)];
    for (std::size_t k = b; k < e; ++k) {
      const std::size_t id = order[k].id;
      const double r = model(id).radius_m;
      if (has_geometry) {
        const double cap = clearance0 ? *clearance0 : distance(poses_[id].position, mid) + diag + 1.0;
        // Only a distance found below the cap is a measurement; the cap
        // itself, less a rounding, is not.
        const double d = w.signed_distance(poses_[id].position, cap + r);
        if (d < cap + r) s.clearance = std::min(s.clearance, d - r);
      }
      s.separation = std::min(s.separation, nearest_separation(id, separation_cap));
    }
  });
  // The first robot's own clearance is the cap, and found by no search below it.
  double clearance =
      clearance0 && !metrics_.min_obstacle_clearance_m ? *clearance0 : std::numeric_limits<double>::infinity();
  double separation = std::numeric_limits<double>::infinity();
  for (const Scratch& s : scratch_) {
    clearance = std::min(clearance, s.clearance);
    separation = std::min(separation, s.separation);
  }
  if (clearance < std::numeric_limits<double>::infinity() &&
      (!metrics_.min_obstacle_clearance_m || clearance < *metrics_.min_obstacle_clearance_m))
    metrics_.min_obstacle_clearance_m = clearance;
  if (n >= 2) {
    if (!metrics_.min_robot_separation_m && !(separation < separation_cap)) {
      // No two robots within the first cap of each other: they are sparse,
      // and the exact least separation needs a search of its own, this once.
      std::vector<double> radii(n);
      for (std::size_t id = 0; id < n; ++id) radii[id] = model(id).radius_m;
      separation = world::LeastSeparation{}(centers_, radii);
    }
    if (!metrics_.min_robot_separation_m || separation < *metrics_.min_robot_separation_m)
      metrics_.min_robot_separation_m = separation;
  }
}

double FormationMetrics::rms_error_m() const {
  return samples > 0 ? std::sqrt(sum_squared_error_m2 / static_cast<double>(samples)) : 0.0;
}

void Simulation::interrupt(bool link_lost) {
  plant_->stop();
  if (!stop_reason_) stop_reason_ = link_lost ? StopReason::link_lost : StopReason::interrupted;
}

void Simulation::update_stop() {
  const std::size_t n = poses_.size();
  std::size_t with_goal = 0;
  for (std::size_t id = 0; id < n; ++id) with_goal += static_[id].goal.has_value();
  const std::size_t arrived = metrics_.arrived_count;
  switch (config_.stop) {
    case StopCondition::all_arrived:
      if (with_goal > 0 && arrived == with_goal) stop_reason_ = StopReason::all_arrived;
      break;
    case StopCondition::first_arrived:
      if (arrived > 0) stop_reason_ = StopReason::first_arrived;
      break;
    case StopCondition::leader_arrived:
      if (config_.leader < n && metrics_.robots[config_.leader].arrived) stop_reason_ = StopReason::leader_arrived;
      break;
    case StopCondition::team_arrived:
      if (metrics_.formation && metrics_.formation->team_arrival_time_s) stop_reason_ = StopReason::team_arrived;
      break;
    case StopCondition::max_time:
      break;
  }
  if (!stop_reason_ && tick_ >= max_ticks_) stop_reason_ = StopReason::max_time;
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

#include "sim/simulated_plant.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "formation/robot/kinematics.hpp"

namespace formation::sim::detail {

using geometry::Circle;
using geometry::Pose2;
using geometry::Vec2;

namespace {
// Robots a worker takes at a time: enough to outweigh the hand-over.
constexpr std::size_t kGrain = 256;
}  // namespace

SimulatedPlant::SimulatedPlant(const world::World& world, const SimulatedRobots& robots, std::uint64_t seed,
                               WorkerPool& pool)
    : world_(world), robots_(robots), pool_(pool), scratch_(static_cast<std::size_t>(pool.threads())) {
  assert(robots_.index && robots_.model_of.size() == robots_.poses.size());
  for (const robot::RobotModel& m : robots_.models) max_radius_ = std::max(max_radius_, m.radius_m);
  // Each model's rig culls for the largest robot there is.
  rigs_.reserve(robots_.models.size());
  for (const robot::RobotModel& m : robots_.models) rigs_.emplace_back(m, max_radius_);
  const std::size_t n = robots_.poses.size();
  noise_.reserve(n);
  for (std::size_t id = 0; id < n; ++id)
    noise_.emplace_back(seed, id, static_cast<std::uint64_t>(random::Purpose::range_noise));
  proposed_.assign(n, {});
  proposed_blocked_.assign(n, 0);
}

std::uint64_t SimulatedPlant::rays_cast() const {
  std::uint64_t rays = 0;
  for (const Scratch& s : scratch_) rays += s.rays;
  return rays;
}

void SimulatedPlant::sense(std::size_t id, std::span<robot::RangeReading> out, int worker) {
  Scratch& s = scratch_[static_cast<std::size_t>(worker)];
  const sensing::SensorRig& rig = rigs_[robots_.model_of[id]];
  assert(out.size() == rig.sensor_count());
  const Pose2& pose = robots_.poses[id];
  s.nearby.clear();
  robots_.index->visit_near(pose.position, rig.reach() + max_radius_, [&](const world::DiscIndex::Entry& e) {
    if (e.id != id) s.nearby.push_back({e.center, radius(e.id)});
  });
  s.rays +=
      sensing::read_sensors(world_, rig, s.nearby, static_cast<std::size_t>(-1), pose, noise_[id], s.sensing, out);
}

bool SimulatedPlant::blocked_by_world(const Circle& disc, Vec2 from) const {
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

bool SimulatedPlant::blocked_by_robot(std::size_t id, const Circle& disc, Vec2 from, double reach,
                                      std::span<const Pose2> poses) const {
  // The whole way, not just the end: two robots meeting head-on at a large
  // dt must not pass through each other. The arc is taken as its chord.
  // The index holds the poses at the step's start; `reach` covers how far
  // any robot can have moved since.
  const geometry::Segment path{from, disc.center};
  bool blocked = false;
  robots_.index->visit_near(from, reach, [&](const world::DiscIndex::Entry& e) {
    if (blocked || e.id == id) return;
    const Vec2 q = poses[e.id].position;
    const double r = disc.radius + radius(e.id);
    if (norm2(geometry::closest_point(path, q) - q) < r * r) blocked = true;
  });
  return blocked;
}

void SimulatedPlant::act(std::span<const robot::Twist> commands, double dt, const plant::Motion& motion) {
  const std::span<Pose2> poses = motion.poses;
  const std::size_t n = poses.size();
  assert(commands.size() == n && motion.executed.size() == n && motion.contacts.size() == n && proposed_.size() == n);
  // Where each robot would go, and whether the static world lets it: each
  // robot on its own, in parallel.
  pool_.for_chunks(n, kGrain, [&](std::size_t b, std::size_t e, int) {
    for (std::size_t id = b; id < e; ++id) {
      const robot::Twist cmd = commands[id];
      const Pose2& from = poses[id];
      proposed_[id] = robot::integrate_arc(from, cmd, dt);
      proposed_blocked_[id] = cmd.v != 0.0 && blocked_by_world({proposed_[id].position, radius(id)}, from.position);
    }
  });
  double max_move = 0.0;
  for (std::size_t id = 0; id < n; ++id)
    max_move = std::max(max_move, norm2(proposed_[id].position - poses[id].position));
  max_move = std::sqrt(max_move);
  // Then sequentially in id order against the poses already carried out, so
  // no two footprints ever overlap and the outcome does not depend on threads.
  for (std::size_t id = 0; id < n; ++id) {
    const robot::Twist cmd = commands[id];
    const Pose2 from = poses[id];
    Pose2 to = proposed_[id];
    const Circle disc{to.position, radius(id)};
    const bool hit_obstacle = proposed_blocked_[id] != 0;
    bool hit_robot = false;
    if (cmd.v != 0.0 && !hit_obstacle) {
      const double reach = 2.0 * max_move + disc.radius + max_radius_;
      hit_robot = blocked_by_robot(id, disc, from.position, reach, poses);
    }
    if (hit_obstacle || hit_robot) {
      // Stalled, as in Stage: the translation is not carried out.
      to = {from.position, geometry::wrap_angle(from.theta + cmd.omega * dt)};
      motion.executed[id] = {0.0, cmd.omega};
    } else {
      motion.executed[id] = cmd;
    }
    motion.contacts[id] = {hit_obstacle, hit_robot};
    poses[id] = to;
  }
}

}  // namespace formation::sim::detail

#include "formation/sim/recording.hpp"

#include <algorithm>
#include <cmath>

namespace formation::sim {

std::size_t Recording::frame_at(double t) const {
  if (times.empty()) return 0;
  const auto it = std::upper_bound(times.begin(), times.end(), t + 1e-9);
  return it == times.begin() ? 0 : static_cast<std::size_t>(it - times.begin()) - 1;
}

Recorder::Recorder(const Simulation& sim, int keep_every) : keep_every_(keep_every) {
  rec_.dt_s = sim.config().dt_s;
  for (std::size_t id = 0; id < sim.robot_count(); ++id) {
    rec_.robots.push_back({sim.name(id), sim.role(id), sim.model(id), sim.goal(id)});
  }
  if (keep_every_ < 1) {
    const double steps = std::ceil(sim.config().max_time_s / sim.config().dt_s);
    const double entries = steps * static_cast<double>(std::max<std::size_t>(sim.robot_count(), 1));
    keep_every_ = static_cast<int>(std::clamp(std::ceil(entries / static_cast<double>(kMaxEntries)), 1.0, 1e9));
  }
}

void Recorder::add_frame(double t, std::span<const geometry::Pose2> poses, std::span<const robot::Twist> twists) {
  rec_.times.push_back(t);
  rec_.poses.insert(rec_.poses.end(), poses.begin(), poses.end());
  rec_.twists.insert(rec_.twists.end(), twists.begin(), twists.end());
}

void Recorder::after_step(const Simulation& sim) {
  const std::int64_t started = sim.tick() - 1;
  if (started % keep_every_ != 0) return;
  add_frame(static_cast<double>(started) * sim.config().dt_s, sim.previous_poses(), sim.executed());
}

void Recorder::finish(const Simulation& sim) {
  const std::vector<robot::Twist> zero(sim.robot_count());
  add_frame(sim.time(), sim.poses(), zero);
}

}  // namespace formation::sim

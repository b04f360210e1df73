#include "formation/sim/recording.hpp"

#include <algorithm>
#include <cmath>

namespace formation::sim {

std::uint8_t quantise(const robot::RangeReading& r, double max_range_m) {
  if (!r.hit || !(max_range_m > 0.0) || !std::isfinite(r.range_m)) return kNoHit;
  const double q = std::round(r.range_m / max_range_m * 255.0);
  return static_cast<std::uint8_t>(std::clamp(q, 0.0, 254.0));
}

robot::RangeReading dequantise(std::uint8_t q, double max_range_m) {
  if (q == kNoHit) return {max_range_m, false};
  return {static_cast<double>(q) / 255.0 * max_range_m, true};
}

std::size_t Recording::frame_at(double t) const {
  if (times.empty()) return 0;
  const auto it = std::upper_bound(times.begin(), times.end(), t + 1e-9);
  return it == times.begin() ? 0 : static_cast<std::size_t>(it - times.begin()) - 1;
}

Recorder::Recorder(const Simulation& sim, std::size_t max_entries)
    : max_entries_(std::max<std::size_t>(max_entries, 4 * std::max<std::size_t>(sim.robot_count(), 1))) {
  rec_.dt_s = sim.config().dt_s;
  std::size_t sensors = 0;
  for (std::size_t id = 0; id < sim.robot_count(); ++id) {
    rec_.robots.push_back({sim.name(id), sim.role(id), sim.model(id), sim.goal(id)});
    rec_.reading_offsets.push_back(sensors);
    sensors += sim.model(id).sensors.size();
  }
  rec_.reading_offsets.push_back(sensors);
}

void Recorder::halve() {
  // Frames sit at multiples of keep_every ticks from tick 0; the even ones
  // are the multiples of twice that.
  const std::size_t n = rec_.robot_count();
  const std::size_t s = rec_.reading_offsets.back();
  std::size_t kept = 0;
  for (std::size_t f = 0; f < rec_.frame_count(); f += 2, ++kept) {
    rec_.times[kept] = rec_.times[f];
    std::copy_n(rec_.poses.begin() + static_cast<std::ptrdiff_t>(f * n), n,
                rec_.poses.begin() + static_cast<std::ptrdiff_t>(kept * n));
    std::copy_n(rec_.twists.begin() + static_cast<std::ptrdiff_t>(f * n), n,
                rec_.twists.begin() + static_cast<std::ptrdiff_t>(kept * n));
    std::copy_n(rec_.readings.begin() + static_cast<std::ptrdiff_t>(f * s), s,
                rec_.readings.begin() + static_cast<std::ptrdiff_t>(kept * s));
  }
  rec_.times.resize(kept);
  rec_.poses.resize(kept * n);
  rec_.twists.resize(kept * n);
  rec_.readings.resize(kept * s);
  keep_every_ *= 2;
}

void Recorder::add_frame(double t, const Simulation& sim, std::span<const geometry::Pose2> poses,
                         std::span<const robot::Twist> twists) {
  rec_.times.push_back(t);
  rec_.poses.insert(rec_.poses.end(), poses.begin(), poses.end());
  rec_.twists.insert(rec_.twists.end(), twists.begin(), twists.end());
  // What the controllers decided on: sim.readings() after a step are those
  // sensed at its start, the poses of this frame.
  for (std::size_t id = 0; id < sim.robot_count(); ++id) {
    const auto& sensors = sim.model(id).sensors;
    const auto r = sim.readings(id);
    for (std::size_t k = 0; k < r.size(); ++k) rec_.readings.push_back(quantise(r[k], sensors[k].max_range_m));
  }
}

void Recorder::after_step(const Simulation& sim) {
  const std::int64_t started = sim.tick() - 1;
  if (started % keep_every_ != 0) return;
  add_frame(static_cast<double>(started) * sim.config().dt_s, sim, sim.previous_poses(), sim.executed());
  if (rec_.poses.size() > max_entries_) halve();
}

void Recorder::finish(const Simulation& sim) {
  const std::vector<robot::Twist> zero(sim.robot_count());
  // No one has sensed at the final poses: the last readings got stand there.
  add_frame(sim.time(), sim, sim.poses(), zero);
}

}  // namespace formation::sim

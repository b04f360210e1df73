#include "render/scene_builder.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "formation/sim/recording.hpp"
#include "sensing/range_sensing.hpp"

namespace formation::render {

namespace {

void add_beam(const geometry::Pose2& pose, const robot::RangeSensorSpec& sensor, const robot::RangeReading& r,
              std::size_t id, Scene& scene) {
  const geometry::Pose2 mount = pose.compose(sensor.mount);
  scene.beams.push_back(
      {mount.position, mount.position + r.range_m * geometry::unit(mount.theta), r.hit, id, sensor.fov_rad});
}

// The beams as the controllers got them: the recorded readings.
void add_recorded_beams(const sim::Recording& rec, std::size_t frame, Scene& scene) {
  const auto poses = rec.frame_poses(frame);
  const auto readings = rec.frame_readings(frame);
  for (std::size_t id = 0; id < poses.size(); ++id) {
    const auto& sensors = rec.robots[id].model.sensors;
    const std::size_t first = rec.reading_offsets[id];
    for (std::size_t k = 0; k < sensors.size(); ++k) {
      add_beam(poses[id], sensors[k], sim::dequantise(readings[first + k], sensors[k].max_range_m), id, scene);
    }
  }
}

// A recording without readings (read back from trajectory.csv): the beams
// cast again, without noise, from the recorded poses.
void add_beams(const world::World& world, const sim::Recording& rec, std::size_t frame, Scene& scene) {
  if (rec.has_readings()) {
    add_recorded_beams(rec, frame, scene);
    return;
  }
  const auto poses = rec.frame_poses(frame);
  std::vector<geometry::Circle> discs;
  discs.reserve(poses.size());
  for (std::size_t id = 0; id < poses.size(); ++id)
    discs.push_back({poses[id].position, rec.robots[id].model.radius_m});
  random::Stream silent;  // never drawn from: the copies below have no noise
  std::vector<sensing::RangeReading> readings;
  for (std::size_t id = 0; id < poses.size(); ++id) {
    robot::RobotModel model = rec.robots[id].model;
    for (auto& s : model.sensors) s.noise_sd_m = 0.0;
    readings.resize(model.sensors.size());
    sensing::read_sensors(world, {discs, id}, poses[id], model, silent, readings);
    for (std::size_t k = 0; k < model.sensors.size(); ++k)
      add_beam(poses[id], model.sensors[k], readings[k], id, scene);
  }
}

}  // namespace

Scene scene_at(const world::World& world, const sim::Recording& rec, std::size_t frame, const std::string& title,
               const SceneOptions& opt) {
  assert(rec.frame_count() > 0);
  frame = std::min(frame, rec.frame_count() - 1);
  Scene scene;
  scene.world = &world;
  scene.title = title;
  scene.time_s = rec.times[frame];
  const double t0 = scene.time_s - opt.trail_window_s;
  const std::size_t first = rec.frame_at(t0);
  const std::size_t span = frame - first + 1;
  const std::size_t step =
      std::max<std::size_t>(1, (span + opt.max_trail_points - 1) / std::max<std::size_t>(opt.max_trail_points, 1));
  const std::size_t n = rec.robot_count();
  for (std::size_t id = 0; id < n; ++id) {
    const sim::RobotInfo& info = rec.robots[id];
    RobotTrack track{info.name, info.role, info.model.radius_m, {}};
    track.poses.reserve(span / step + 2);
    for (std::size_t f = first; f < frame; f += step) track.poses.push_back(rec.poses[f * n + id]);
    track.poses.push_back(rec.poses[frame * n + id]);  // always end at the frame itself
    scene.robots.push_back(std::move(track));
    if (info.goal) {
      const bool seen = std::any_of(scene.goals.begin(), scene.goals.end(), [&](const GoalMark& g) {
        return g.position == info.goal->position && g.tolerance_m == info.goal->tolerance_m;
      });
      if (!seen) scene.goals.push_back({info.goal->position, info.goal->tolerance_m});
    }
  }
  // The thesis draws the formation as lines from the leader to each follower.
  const auto leader =
      std::find_if(rec.robots.begin(), rec.robots.end(), [](const auto& r) { return r.role == sim::Role::leader; });
  if (leader != rec.robots.end()) {
    const auto l = static_cast<std::size_t>(leader - rec.robots.begin());
    for (std::size_t id = 0; id < n; ++id) {
      if (rec.robots[id].role == sim::Role::follower) scene.links.emplace_back(l, id);
    }
  }
  if (opt.beams) add_beams(world, rec, frame, scene);
  return scene;
}

}  // namespace formation::render

#include "formation/sensing/range_sensing.hpp"

#include <algorithm>
#include <cassert>

namespace formation::sensing {

using geometry::Ray;
using geometry::Vec2;

std::optional<double> cast_ray(const world::World& world, const RobotDiscs& robots, const Ray& ray) {
  double best = ray.max_range;
  bool found = false;
  if (auto hit = world.cast_ray(ray)) {
    best = hit->distance;
    found = true;
  }
  for (std::size_t i = 0; i < robots.discs.size(); ++i) {
    if (i == robots.self) continue;
    const geometry::Circle& c = robots.discs[i];
    // Cheap reject: a disc farther than the current best cannot be nearer.
    const Vec2 d = c.center - ray.origin;
    const double reach = best + c.radius;
    if (norm2(d) > reach * reach) continue;
    const Ray shortened{ray.origin, ray.direction, best};
    if (auto t = geometry::cast_ray(shortened, c); t && (!found || *t < best)) {
      best = *t;
      found = true;
    }
  }
  if (!found) return std::nullopt;
  return best;
}

RangeReading read_sensor(const world::World& world, const RobotDiscs& robots, const geometry::Pose2& pose,
                         const robot::RangeSensorSpec& sensor, NoiseStream& noise) {
  assert(sensor.rays >= 1);
  const geometry::Pose2 mount = pose.compose(sensor.mount);
  double nearest = sensor.max_range_m;
  bool hit = false;
  for (int k = 0; k < sensor.rays; ++k) {
    // Rays at the centre for one ray; spread edge to edge for more.
    const double frac = sensor.rays == 1 ? 0.0 : static_cast<double>(k) / (sensor.rays - 1) - 0.5;
    const double angle = mount.theta + frac * sensor.fov_rad;
    const Ray ray{mount.position, geometry::unit(angle), sensor.max_range_m};
    if (auto t = cast_ray(world, robots, ray); t && *t < nearest) {
      nearest = *t;
      hit = true;
    } else if (t && !hit) {
      hit = true;  // a hit exactly at max range still counts as seen
    }
  }
  if (!hit) return {sensor.max_range_m, false};
  if (sensor.noise_sd_m > 0.0) nearest += sensor.noise_sd_m * noise.gaussian();
  return {std::clamp(nearest, sensor.min_range_m, sensor.max_range_m), true};
}

std::size_t read_sensors(const world::World& world, const RobotDiscs& robots, const geometry::Pose2& pose,
                         const robot::RobotModel& model, NoiseStream& noise, std::span<RangeReading> out) {
  assert(out.size() == model.sensors.size());
  std::size_t rays = 0;
  for (std::size_t i = 0; i < model.sensors.size(); ++i) {
    out[i] = read_sensor(world, robots, pose, model.sensors[i], noise);
    rays += static_cast<std::size_t>(model.sensors[i].rays);
  }
  return rays;
}

}  // namespace formation::sensing

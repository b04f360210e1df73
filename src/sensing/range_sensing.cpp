#include "formation/sensing/range_sensing.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace formation::sensing {

using geometry::Circle;
using geometry::Ray;
using geometry::Vec2;

namespace {
// Culling margin [m]: a disc this close to a beam's edge is still tried,
// so rounding in the cheap tests can never drop a real hit.
constexpr double kCullMargin = 1e-9;
// Distance bands the discs near a robot are sorted into.
constexpr std::size_t kBands = 16;
// Beams spanning more than this are not culled by angle [rad].
constexpr double kWideBeamRad = 160.0 * geometry::kPi / 180.0;

Vec2 rotate_by(Vec2 v, double c, double s) { return {c * v.x - s * v.y, s * v.x + c * v.y}; }

// The nearest of a sensor's hits, noised and clamped as a reading is.
RangeReading finish_reading(std::optional<double> nearest, double min_range, double max_range, double noise_sd,
                            NoiseStream& noise) {
  if (!nearest) return {max_range, false};
  double r = *nearest;
  if (noise_sd > 0.0) r += noise_sd * noise.gaussian();
  return {std::clamp(r, min_range, max_range), true};
}
}  // namespace

std::optional<double> cast_ray(const world::World& world, const RobotDiscs& robots, const Ray& ray) {
  double best = ray.max_range;
  bool found = false;
  if (auto hit = world.cast_ray(ray)) {
    best = hit->distance;
    found = true;
  }
  for (std::size_t i = 0; i < robots.discs.size(); ++i) {
    if (i == robots.self) continue;
    const Circle& c = robots.discs[i];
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
  std::optional<double> nearest;
  for (int k = 0; k < sensor.rays; ++k) {
    // Rays at the centre for one ray; spread edge to edge for more.
    const double frac = sensor.rays == 1 ? 0.0 : static_cast<double>(k) / (sensor.rays - 1) - 0.5;
    const double angle = mount.theta + frac * sensor.fov_rad;
    const Ray ray{mount.position, geometry::unit(angle), sensor.max_range_m};
    // A hit exactly at max range still counts as seen.
    if (auto t = cast_ray(world, robots, ray); t && (!nearest || *t < *nearest)) nearest = t;
  }
  return finish_reading(nearest, sensor.min_range_m, sensor.max_range_m, sensor.noise_sd_m, noise);
}

SensorRig::SensorRig(const robot::RobotModel& model) {
  for (const robot::RangeSensorSpec& spec : model.sensors) {
    assert(spec.rays >= 1);
    Sensor s;
    s.mount = spec.mount.position;
    s.axis = geometry::unit(spec.mount.theta);
    // With one ray the beam is its axis; with more, they span the field of view.
    const double half = spec.rays == 1 ? 0.0 : 0.5 * spec.fov_rad;
    s.cos_half = std::cos(half);
    s.sin_half = std::sin(half);
    s.wide = 2.0 * half >= kWideBeamRad;
    s.min_range_m = spec.min_range_m;
    s.max_range_m = spec.max_range_m;
    s.noise_sd_m = spec.noise_sd_m;
    s.mount_offset_m = norm(s.mount);
    s.reach_m = s.mount_offset_m + spec.max_range_m;
    s.first_ray = static_cast<std::uint32_t>(directions_.size());
    s.ray_count = static_cast<std::uint32_t>(spec.rays);
    for (int k = 0; k < spec.rays; ++k) {
      const double frac = spec.rays == 1 ? 0.0 : static_cast<double>(k) / (spec.rays - 1) - 0.5;
      directions_.push_back(geometry::unit(spec.mount.theta + frac * spec.fov_rad));
    }
    reach_ = std::max(reach_, s.reach_m);
    sensors_.push_back(s);
  }
}

void SensorRig::rays(std::size_t sensor, const geometry::Pose2& pose, std::span<Ray> out) const {
  const Sensor& s = sensors_[sensor];
  assert(out.size() == s.ray_count);
  const double c = std::cos(pose.theta);
  const double sn = std::sin(pose.theta);
  const Vec2 origin = pose.position + rotate_by(s.mount, c, sn);
  for (std::uint32_t k = 0; k < s.ray_count; ++k) {
    out[k] = {origin, rotate_by(directions_[s.first_ray + k], c, sn), s.max_range_m};
  }
}

std::size_t read_sensors(const world::World& world, const SensorRig& rig, std::span<const Circle> others,
                         std::size_t skip, const geometry::Pose2& pose, NoiseStream& noise, SensingScratch& scratch,
                         std::span<RangeReading> out) {
  assert(out.size() == rig.sensor_count());
  const double c = std::cos(pose.theta);
  const double sn = std::sin(pose.theta);
  // The discs any beam can reach, bucketed by distance into bands of equal
  // area (a counting sort, O(n)): a beam looks at the nearest bands first
  // and stops once its rays have all hit something nearer than the next.
  double max_radius = 0.0;
  scratch.unsorted.clear();
  for (std::size_t i = 0; i < others.size(); ++i) {
    if (i == skip) continue;
    const Circle& d = others[i];
    const double d2 = norm2(d.center - pose.position);
    const double reach = rig.reach() + d.radius + kCullMargin;
    if (d2 > reach * reach) continue;
    scratch.unsorted.push_back({d.center, d.radius, d2});
    max_radius = std::max(max_radius, d.radius);
  }
  const double outer = rig.reach() + max_radius + kCullMargin;
  const double band_area = outer * outer / kBands;  // in distance squared
  scratch.band_start.assign(kBands + 1, 0);
  auto band_of = [&](double d2) { return std::min(static_cast<std::size_t>(d2 / band_area), kBands - 1); };
  for (const SensingScratch::Near& d : scratch.unsorted) ++scratch.band_start[band_of(d.distance2) + 1];
  for (std::size_t k = 1; k <= kBands; ++k) scratch.band_start[k] += scratch.band_start[k - 1];
  scratch.near.resize(scratch.unsorted.size());
  {
    // Filled in the order given, behind each band's cursor.
    std::uint32_t cursor[kBands];
    std::copy_n(scratch.band_start.begin(), kBands, cursor);
    for (const SensingScratch::Near& d : scratch.unsorted) scratch.near[cursor[band_of(d.distance2)]++] = d;
  }
  // How near to the robot's centre a disc of each band can come [m].
  double band_near[kBands];
  for (std::size_t band = 0; band < kBands; ++band)
    band_near[band] = std::sqrt(static_cast<double>(band) * band_area) - max_radius;

  // Far from everything static (the usual case in open space) no ray
  // needs the world at all; near it, each sensor asks from its own mount.
  const bool clear_of_world = world.free_radius(pose.position) >= rig.reach();
  std::size_t rays = 0;
  for (std::size_t i = 0; i < rig.sensor_count(); ++i) {
    const SensorRig::Sensor& s = rig.sensor(i);
    const Vec2 origin = pose.position + rotate_by(s.mount, c, sn);
    const Vec2 axis = rotate_by(s.axis, c, sn);
    scratch.directions.resize(s.ray_count);
    scratch.nearest.assign(s.ray_count, std::numeric_limits<double>::infinity());
    for (std::uint32_t k = 0; k < s.ray_count; ++k) scratch.directions[k] = rotate_by(rig.direction(i, k), c, sn);
    // The farthest any of this beam's rays can still see [m].
    double farthest = s.max_range_m;
    for (std::size_t band = 0; band < kBands; ++band) {
      // A disc in this band is at least band_near from the robot's centre,
      // so at least that less the mount's offset from the sensor.
      if (band_near[band] - s.mount_offset_m > farthest + kCullMargin) break;
      for (std::uint32_t k = scratch.band_start[band]; k < scratch.band_start[band + 1]; ++k) {
        const SensingScratch::Near& d = scratch.near[k];
        // Can it meet one of the rays: within range of the mount, not
        // behind it, and not farther than its radius outside the wedge the
        // rays span?
        const Vec2 rel = d.center - origin;
        const double r = d.radius + kCullMargin;
        const double range = farthest + r;
        if (norm2(rel) > range * range) continue;
        const double along = dot(rel, axis);
        if (along < -r) continue;
        if (!s.wide && std::abs(cross(axis, rel)) * s.cos_half - along * s.sin_half > r) continue;
        const Circle disc{d.center, d.radius};
        farthest = 0.0;
        for (std::uint32_t ray = 0; ray < s.ray_count; ++ray) {
          double& best = scratch.nearest[ray];
          const Ray shortened{origin, scratch.directions[ray], std::min(best, s.max_range_m)};
          if (auto t = geometry::cast_ray(shortened, disc); t && *t < best) best = *t;
          farthest = std::max(farthest, std::min(best, s.max_range_m));
        }
      }
    }
    // The static world only up to the nearest robot: shorter walks.
    if (!clear_of_world) {
      scratch.limits.resize(s.ray_count);
      for (std::uint32_t ray = 0; ray < s.ray_count; ++ray)
        scratch.limits[ray] = std::min(scratch.nearest[ray], s.max_range_m);
      world.cast_fan(origin, scratch.directions, scratch.limits);
      for (std::uint32_t ray = 0; ray < s.ray_count; ++ray)
        scratch.nearest[ray] = std::min(scratch.nearest[ray], scratch.limits[ray]);
    }
    std::optional<double> nearest;
    for (std::uint32_t ray = 0; ray < s.ray_count; ++ray) {
      // A hit exactly at max range still counts as seen.
      if (scratch.nearest[ray] <= s.max_range_m && (!nearest || scratch.nearest[ray] < *nearest))
        nearest = scratch.nearest[ray];
    }
    out[i] = finish_reading(nearest, s.min_range_m, s.max_range_m, s.noise_sd_m, noise);
    rays += s.ray_count;
  }
  return rays;
}

std::size_t read_sensors(const world::World& world, const RobotDiscs& robots, const geometry::Pose2& pose,
                         const robot::RobotModel& model, NoiseStream& noise, std::span<RangeReading> out) {
  assert(out.size() == model.sensors.size());
  const SensorRig rig(model);
  SensingScratch scratch;
  return read_sensors(world, rig, robots.discs, robots.self, pose, noise, scratch, out);
}

}  // namespace formation::sensing

#include "sensing/range_sensing.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <limits>

namespace formation::sensing {

using geometry::Circle;
using geometry::Ray;
using geometry::Vec2;

namespace {
// Culling margin [m]: a disc this much nearer a ray than its radius is
// still tried, so rounding in the frame change can never drop a real hit.
constexpr double kCullMargin = 1e-6;
// The cull grid's cells [m]: finer culls more and costs more memory.
constexpr double kCullCell = 0.1;
// At most this many cells along a side of the cull grid (long-range
// sensors get coarser cells, not megabytes of masks).
constexpr double kMaxCullCells = 128.0;
// Rays of one sensor handed to the world at a time.
constexpr std::size_t kFanRays = 16;

Vec2 rotate_by(Vec2 v, double c, double s) { return {c * v.x - s * v.y, s * v.x + c * v.y}; }

// The nearest of a sensor's hits, noised and clamped as a reading is.
RangeReading finish_reading(std::optional<double> nearest, double min_range, double max_range, double noise_sd,
                            random::Stream& noise) {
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
                         const robot::RangeSensorSpec& sensor, random::Stream& noise) {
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

SensorRig::SensorRig(const robot::RobotModel& model, double disc_radius_m) : disc_radius_(disc_radius_m) {
  assert(disc_radius_m >= 0.0 || disc_radius_m == kNoCullGrid);
  for (const robot::RangeSensorSpec& spec : model.sensors) {
    assert(spec.rays >= 1);
    Sensor s;
    s.mount = spec.mount.position;
    s.min_range_m = spec.min_range_m;
    s.max_range_m = spec.max_range_m;
    s.noise_sd_m = spec.noise_sd_m;
    s.first_ray = static_cast<std::uint32_t>(directions_.size());
    s.ray_count = static_cast<std::uint32_t>(spec.rays);
    for (int k = 0; k < spec.rays; ++k) {
      // Rays at the centre for one ray; spread edge to edge for more.
      const double frac = spec.rays == 1 ? 0.0 : static_cast<double>(k) / (spec.rays - 1) - 0.5;
      directions_.push_back(geometry::unit(spec.mount.theta + frac * spec.fov_rad));
      sensor_of_.push_back(static_cast<std::uint32_t>(sensors_.size()));
    }
    s.reach_m = norm(s.mount) + spec.max_range_m;
    reach_ = std::max(reach_, s.reach_m);
    sensors_.push_back(s);
  }
  build_cull_grid();
}

void SensorRig::build_cull_grid() {
  words_ = (directions_.size() + 63) / 64;
  if (disc_radius_ < 0.0) {
    // No grid: only the all-rays mask, for every disc.
    cells_ = 0;
    masks_.assign(words_, 0);
    for (std::size_t k = 0; k < directions_.size(); ++k) masks_[k / 64] |= std::uint64_t{1} << (k % 64);
    return;
  }
  // Every point of every ray is within reach_ of the centre, so a disc
  // centred outside this square meets none.
  half_extent_ = reach_ + disc_radius_ + kCullMargin;
  cells_ = static_cast<int>(std::clamp(std::ceil(2.0 * half_extent_ / kCullCell), 1.0, kMaxCullCells));
  cell_ = 2.0 * half_extent_ / cells_;
  inv_cell_ = 1.0 / cell_;
  const std::size_t n_cells = static_cast<std::size_t>(cells_) * static_cast<std::size_t>(cells_);
  masks_.assign((n_cells + 1) * words_, 0);
  // A disc centred anywhere in a cell is at least the half-diagonal nearer
  // to a ray than the cell's centre is: the cell keeps every ray its
  // centre is within disc radius plus half-diagonal of.
  const double keep = disc_radius_ + 0.5 * std::sqrt(2.0) * cell_ + kCullMargin;
  for (int row = 0; row < cells_; ++row) {
    for (int col = 0; col < cells_; ++col) {
      const Vec2 q{-half_extent_ + (col + 0.5) * cell_, -half_extent_ + (row + 0.5) * cell_};
      std::uint64_t* mask = &masks_[(static_cast<std::size_t>(row) * static_cast<std::size_t>(cells_) + col) * words_];
      for (std::size_t k = 0; k < directions_.size(); ++k) {
        const Sensor& s = sensors_[sensor_of_[k]];
        const geometry::Segment ray{s.mount, s.mount + directions_[k] * s.max_range_m};
        if (norm2(q - geometry::closest_point(ray, q)) <= keep * keep) mask[k / 64] |= std::uint64_t{1} << (k % 64);
      }
    }
  }
  std::uint64_t* all = &masks_[n_cells * words_];
  for (std::size_t k = 0; k < directions_.size(); ++k) all[k / 64] |= std::uint64_t{1} << (k % 64);
}

const std::uint64_t* SensorRig::rays_near(Vec2 local, double radius) const {
  if (radius > disc_radius_) {
    const double reach = reach_ + radius + kCullMargin;
    if (norm2(local) > reach * reach) return nullptr;
    return &masks_[static_cast<std::size_t>(cells_) * static_cast<std::size_t>(cells_) * words_];
  }
  // Compared in double before the int cast: a far (or NaN) point is out.
  const double fx = (local.x + half_extent_) * inv_cell_;
  const double fy = (local.y + half_extent_) * inv_cell_;
  const double n = static_cast<double>(cells_);
  if (!(fx >= 0.0 && fx < n && fy >= 0.0 && fy < n)) return nullptr;
  const auto col = static_cast<std::size_t>(fx);
  const auto row = static_cast<std::size_t>(fy);
  return &masks_[(row * static_cast<std::size_t>(cells_) + col) * words_];
}

void SensorRig::rays(std::size_t sensor, const geometry::Pose2& pose, std::span<Ray> out) const {
  const Sensor& s = sensors_[sensor];
  assert(out.size() == s.ray_count);
  const double c = std::cos(pose.theta);
  const double sn = std::sin(pose.theta);
  // The same arithmetic as read_sensors, so the two cast the same rays.
  const Vec2 origin = pose.position + rotate_by(s.mount, c, sn);
  for (std::uint32_t k = 0; k < s.ray_count; ++k) {
    out[k] = {origin, rotate_by(directions_[s.first_ray + k], c, sn), s.max_range_m};
  }
}

std::size_t read_sensors(const world::World& world, const SensorRig& rig, std::span<const Circle> others,
                         std::size_t skip, const geometry::Pose2& pose, random::Stream& noise, SensingScratch& scratch,
                         std::span<RangeReading> out) {
  assert(out.size() == rig.sensor_count());
  const double c = std::cos(pose.theta);
  const double sn = std::sin(pose.theta);
  scratch.origins.resize(rig.sensor_count());
  scratch.directions.resize(rig.ray_count());
  scratch.nearest.assign(rig.ray_count(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < rig.sensor_count(); ++i) {
    const SensorRig::Sensor& s = rig.sensor(i);
    scratch.origins[i] = pose.position + rotate_by(s.mount, c, sn);
    for (std::uint32_t k = 0; k < s.ray_count; ++k)
      scratch.directions[s.first_ray + k] = rotate_by(rig.direction(i, k), c, sn);
  }
  // Each disc, in the robot's frame, is tried exactly (in the world frame,
  // as the rays are cast) against only the rays the rig's grid says it may
  // meet; the nearest hit per ray is the same in any order.
  for (std::size_t j = 0; j < others.size(); ++j) {
    if (j == skip) continue;
    const Circle& disc = others[j];
    const Vec2 rel = disc.center - pose.position;
    const std::uint64_t* mask = rig.rays_near({c * rel.x + sn * rel.y, c * rel.y - sn * rel.x}, disc.radius);
    if (mask == nullptr) continue;
    for (std::size_t w = 0; w < rig.mask_words(); ++w) {
      for (std::uint64_t bits = mask[w]; bits != 0; bits &= bits - 1) {
        const std::size_t k = w * 64 + static_cast<std::size_t>(std::countr_zero(bits));
        const std::size_t i = rig.sensor_of_ray(k);
        double& best = scratch.nearest[k];
        const Ray shortened{scratch.origins[i], scratch.directions[k], std::min(best, rig.sensor(i).max_range_m)};
        if (auto t = geometry::cast_ray(shortened, disc); t && *t < best) best = *t;
      }
    }
  }

  // A sensor whose reach from the robot's centre is within the centre's
  // free radius needs the world not at all (every sensor, in open space;
  // the short infrared ones often, near walls); the others ask from their
  // own mounts, only up to the nearest robot each ray met: shorter walks.
  const double free_radius = world.free_radius(pose.position);
  std::size_t rays = 0;
  for (std::size_t i = 0; i < rig.sensor_count(); ++i) {
    const SensorRig::Sensor& s = rig.sensor(i);
    const std::span<double> nearest = std::span<double>(scratch.nearest).subspan(s.first_ray, s.ray_count);
    if (free_radius < s.reach_m) {
      // cast_fan answers kNoHit (infinity) where nothing is within the limit.
      std::array<double, kFanRays> limits;
      const std::span<const Vec2> dirs = std::span<const Vec2>(scratch.directions).subspan(s.first_ray, s.ray_count);
      for (std::size_t k0 = 0; k0 < s.ray_count; k0 += kFanRays) {
        const std::size_t n = std::min<std::size_t>(kFanRays, s.ray_count - k0);
        for (std::size_t k = 0; k < n; ++k) limits[k] = std::min(nearest[k0 + k], s.max_range_m);
        world.cast_fan(scratch.origins[i], dirs.subspan(k0, n), std::span<double>(limits.data(), n));
        for (std::size_t k = 0; k < n; ++k) nearest[k0 + k] = std::min(nearest[k0 + k], limits[k]);
      }
    }
    std::optional<double> seen;
    for (std::uint32_t k = 0; k < s.ray_count; ++k) {
      // A hit exactly at max range still counts as seen.
      if (nearest[k] <= s.max_range_m && (!seen || nearest[k] < *seen)) seen = nearest[k];
    }
    out[i] = finish_reading(seen, s.min_range_m, s.max_range_m, s.noise_sd_m, noise);
    rays += s.ray_count;
  }
  return rays;
}

std::size_t read_sensors(const world::World& world, const RobotDiscs& robots, const geometry::Pose2& pose,
                         const robot::RobotModel& model, random::Stream& noise, std::span<RangeReading> out) {
  assert(out.size() == model.sensors.size());
  // Laid out for this one read: no cull grid, which would cost more to
  // build than it saves.
  const SensorRig rig(model, SensorRig::kNoCullGrid);
  SensingScratch scratch;
  return read_sensors(world, rig, robots.discs, robots.self, pose, noise, scratch, out);
}

}  // namespace formation::sensing

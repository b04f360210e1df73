#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "formation/geometry/pose2.hpp"
#include "formation/geometry/shapes.hpp"
#include "formation/robot/robot_model.hpp"
#include "formation/sensing/noise.hpp"
#include "formation/world/world.hpp"

namespace formation::sensing {

/// One sensor's reading.
struct RangeReading {
  double range_m = 0.0;  ///< nearest hit over the sensor's rays, or its max range
  bool hit = false;      ///< whether anything was within range
};

/// The other robots a sensor can see, as discs; `self` is skipped.
struct RobotDiscs {
  std::span<const geometry::Circle> discs;
  std::size_t self = static_cast<std::size_t>(-1);
};

/// Casts one ray against the static world and the other robots, nearest
/// hit, by brute force over the discs: the reference the fast path of
/// read_sensors is tested against.
std::optional<double> cast_ray(const world::World& world, const RobotDiscs& robots, const geometry::Ray& ray);

/// Reads one sensor of a robot at `pose`: its rays spread evenly over the
/// field of view, the nearest hit within [min, max] range, Gaussian noise
/// on hits when the sensor has any (drawn from `noise`), clamped to range.
/// Brute force over the discs, for tests and one-off reads.
RangeReading read_sensor(const world::World& world, const RobotDiscs& robots, const geometry::Pose2& pose,
                         const robot::RangeSensorSpec& sensor, NoiseStream& noise);

/// A robot model's sensors laid out for casting, computed once per model:
/// each sensor's mount and its rays' directions in the robot frame, so a
/// read costs one rotation per ray and no trigonometry, and how far each
/// sensor reaches, so only the discs within reach of its beam are tried.
class SensorRig {
 public:
  explicit SensorRig(const robot::RobotModel& model);

  std::size_t sensor_count() const { return sensors_.size(); }
  /// Rays over all sensors.
  std::size_t ray_count() const { return directions_.size(); }
  /// The farthest any ray reaches from the robot's centre [m].
  double reach() const { return reach_; }
  /// The rays sensor i casts for a robot at pose (world frame), in order;
  /// out.size() == that sensor's ray count.
  void rays(std::size_t sensor, const geometry::Pose2& pose, std::span<geometry::Ray> out) const;
  std::size_t rays_of(std::size_t sensor) const { return sensors_[sensor].ray_count; }

  /// One sensor as laid out.
  struct Sensor {
    geometry::Vec2 mount;      // robot frame
    geometry::Vec2 axis;       // robot frame, unit
    double cos_half = 1.0;     // of half the angle the rays span
    double sin_half = 0.0;
    bool wide = false;         // rays span 160 degrees or more: no cone test
    double min_range_m = 0.0;
    double max_range_m = 0.0;
    double noise_sd_m = 0.0;
    double mount_offset_m = 0.0;  // of the mount from the robot's centre
    double reach_m = 0.0;         // from the robot's centre
    std::uint32_t first_ray = 0;
    std::uint32_t ray_count = 0;
  };
  const Sensor& sensor(std::size_t i) const { return sensors_[i]; }
  /// Ray k of sensor i's direction in the robot frame.
  geometry::Vec2 direction(std::size_t i, std::size_t k) const { return directions_[sensors_[i].first_ray + k]; }

 private:
  std::vector<Sensor> sensors_;
  std::vector<geometry::Vec2> directions_;  // robot frame, unit, by sensor then ray
  double reach_ = 0.0;
};

/// Buffers read_sensors reuses, one per thread: once grown, reading
/// allocates nothing.
struct SensingScratch {
  struct Near {
    geometry::Vec2 center;
    double radius = 0.0;
    double distance2 = 0.0;  // from the robot's centre, squared [m^2]
  };
  std::vector<Near> unsorted;
  std::vector<Near> near;                 // by distance band, nearest band first
  std::vector<std::uint32_t> band_start;  // into near, one more than bands
  std::vector<geometry::Vec2> directions;  // one sensor's rays, world frame
  std::vector<double> nearest;             // per ray of that sensor, so far
  std::vector<double> limits;              // per ray, for the static world
};

/// Reads every sensor of a robot at `pose` against the world and the discs
/// `others` (the other robots, or any superset of those within the rig's
/// reach; index `skip` is left out: pass the robot's own index when it is
/// among them) into out (out.size() == rig.sensor_count()), exactly as
/// read_sensor would with the rig's rays. Returns the number of rays cast.
std::size_t read_sensors(const world::World& world, const SensorRig& rig, std::span<const geometry::Circle> others,
                         std::size_t skip, const geometry::Pose2& pose, NoiseStream& noise, SensingScratch& scratch,
                         std::span<RangeReading> out);

/// Reads every sensor of `model` into out (out.size() == model.sensors.size()),
/// building the rig and buffers for this one read. Returns the number of rays cast.
std::size_t read_sensors(const world::World& world, const RobotDiscs& robots, const geometry::Pose2& pose,
                         const robot::RobotModel& model, NoiseStream& noise, std::span<RangeReading> out);

}  // namespace formation::sensing

#pragma once

#include <span>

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

/// Casts one ray against the static world and the other robots, nearest hit.
std::optional<double> cast_ray(const world::World& world, const RobotDiscs& robots, const geometry::Ray& ray);

/// Reads one sensor of a robot at `pose`: its rays spread evenly over the
/// field of view, the nearest hit within [min, max] range, Gaussian noise
/// on hits when the sensor has any (drawn from `noise`), clamped to range.
RangeReading read_sensor(const world::World& world, const RobotDiscs& robots, const geometry::Pose2& pose,
                         const robot::RangeSensorSpec& sensor, NoiseStream& noise);

/// Reads every sensor of `model` into out (out.size() == model.sensors.size()).
/// Returns the number of rays cast.
std::size_t read_sensors(const world::World& world, const RobotDiscs& robots, const geometry::Pose2& pose,
                         const robot::RobotModel& model, NoiseStream& noise, std::span<RangeReading> out);

}  // namespace formation::sensing

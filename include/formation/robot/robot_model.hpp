#pragma once

#include <string>
#include <vector>

#include "formation/geometry/pose2.hpp"

namespace formation::robot {

/// What kind of range sensor a mounting is; it changes nothing in how it is
/// simulated, only how it is named and drawn.
enum class SensorKind { sonar, infrared };

/// One range sensor on a robot.
struct RangeSensorSpec {
  SensorKind kind = SensorKind::sonar;
  geometry::Pose2 mount;     ///< pose in the robot frame [m, rad]
  double min_range_m = 0.0;  ///< readings below this read as min_range_m
  double max_range_m = 1.0;  ///< nothing within range reads max_range_m
  double fov_rad = 0.0;      ///< full opening angle of the beam [rad]
  int rays = 1;              ///< rays sampling the field of view (>= 1)
  double noise_sd_m = 0.0;   ///< standard deviation of Gaussian range noise [m]

  friend bool operator==(const RangeSensorSpec&, const RangeSensorSpec&) = default;
};

/// One range sensor's reading: what a simulated sensor reads and a real
/// robot reports alike.
struct RangeReading {
  double range_m = 0.0;  ///< nearest hit over the sensor's rays, or its max range
  bool hit = false;      ///< whether anything was within range
};

/// A differential-drive robot: disc footprint, drive limits, sensors.
struct RobotModel {
  std::string name = "x80";
  double radius_m = 0.19;        ///< footprint radius [m]; > 0
  double v_max_mps = 1.0;        ///< forward/backward speed limit [m/s]; > 0
  double omega_max_radps = 3.0;  ///< turn-rate limit [rad/s]; > 0
  std::vector<RangeSensorSpec> sensors;

  friend bool operator==(const RobotModel&, const RobotModel&) = default;
};

/// The Dr Robot X80 (thesis tables 7.3-7.6, appendix M): a 0.38 m disc with
/// 6 sonars (0.08-2.55 m, 10 deg) and 7 infrared rangers (0.1-0.8 m, 5 deg).
/// Sonar beams are sampled by 3 rays, infrared by 2.
RobotModel x80();

/// Index of the first infrared sensor in x80().sensors (the sonars come first).
inline constexpr int kX80FirstInfrared = 6;

}  // namespace formation::robot

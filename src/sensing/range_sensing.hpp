#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "formation/geometry/pose2.hpp"
#include "formation/geometry/shapes.hpp"
#include "formation/robot/robot_model.hpp"
#include "formation/world/world.hpp"
#include "random/stream.hpp"

namespace formation::sensing {

/// What sensing fills in: the robot's reading type (robot_model.hpp).
using robot::RangeReading;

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
                         const robot::RangeSensorSpec& sensor, random::Stream& noise);

/// A robot model's sensors laid out for casting, computed once per model:
/// each sensor's mount and its rays' directions in the robot frame, so a
/// read costs one rotation per ray and no trigonometry, and a grid over the
/// robot frame telling, for a disc whose centre falls in a cell, which rays
/// it could possibly meet, so a neighbour costs a rotation, a look-up and
/// exact tests against those rays only.
class SensorRig {
 public:
  /// Discs up to disc_radius_m [m] are culled through the grid; larger
  /// ones are tried against every ray. kNoCullGrid lays out no grid (every
  /// disc within reach is tried against every ray): for a rig used once.
  explicit SensorRig(const robot::RobotModel& model, double disc_radius_m = kDefaultDiscRadius);

  /// The radius the cull grid is laid out for, unless told [m]: more than
  /// any robot the project models.
  static constexpr double kDefaultDiscRadius = 0.5;
  static constexpr double kNoCullGrid = -1.0;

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
    geometry::Vec2 mount;  // robot frame
    double min_range_m = 0.0;
    double max_range_m = 0.0;
    double noise_sd_m = 0.0;
    double reach_m = 0.0;  // from the robot's centre
    std::uint32_t first_ray = 0;
    std::uint32_t ray_count = 0;
  };
  const Sensor& sensor(std::size_t i) const { return sensors_[i]; }
  /// Ray k of sensor i's direction in the robot frame.
  geometry::Vec2 direction(std::size_t i, std::size_t k) const { return directions_[sensors_[i].first_ray + k]; }
  /// The sensor rig ray k (counted over all sensors) belongs to.
  std::size_t sensor_of_ray(std::size_t k) const { return sensor_of_[k]; }

  /// Words of 64 ray bits in a cull mask (bit k of word k / 64: rig ray k,
  /// counted over all sensors in order).
  std::size_t mask_words() const { return words_; }
  /// The rays a disc centred at `local` (robot frame) of radius `radius`
  /// may meet, as mask_words() words: a superset of those it meets. Null
  /// when it meets none (beyond every ray's reach); a disc larger than the
  /// grid is laid out for gets every ray.
  const std::uint64_t* rays_near(geometry::Vec2 local, double radius) const;

 private:
  void build_cull_grid();

  std::vector<Sensor> sensors_;
  std::vector<geometry::Vec2> directions_;  // robot frame, unit, by sensor then ray
  std::vector<std::uint32_t> sensor_of_;    // by rig ray
  double reach_ = 0.0;
  double disc_radius_ = 0.0;
  // The cull grid: cells_ x cells_ square cells of cell_ [m] centred on
  // the robot, mask_words() words each, then one all-rays mask.
  double half_extent_ = 0.0;
  double cell_ = 0.0;
  double inv_cell_ = 0.0;
  int cells_ = 0;
  std::size_t words_ = 0;
  std::vector<std::uint64_t> masks_;
};

/// Buffers read_sensors reuses, one per thread: once grown, reading
/// allocates nothing.
struct SensingScratch {
  std::vector<geometry::Vec2> origins;     // per sensor, world frame
  std::vector<geometry::Vec2> directions;  // per rig ray, world frame
  std::vector<double> nearest;             // per rig ray, so far
};

/// Reads every sensor of a robot at `pose` against the world and the discs
/// `others` (the other robots, or any superset of those within the rig's
/// reach; index `skip` is left out: pass the robot's own index when it is
/// among them) into out (out.size() == rig.sensor_count()), exactly as
/// read_sensor would with the rig's rays. Returns the number of rays cast.
std::size_t read_sensors(const world::World& world, const SensorRig& rig, std::span<const geometry::Circle> others,
                         std::size_t skip, const geometry::Pose2& pose, random::Stream& noise, SensingScratch& scratch,
                         std::span<RangeReading> out);

/// Reads every sensor of `model` into out (out.size() == model.sensors.size()),
/// building the rig and buffers for this one read. Returns the number of rays cast.
std::size_t read_sensors(const world::World& world, const RobotDiscs& robots, const geometry::Pose2& pose,
                         const robot::RobotModel& model, random::Stream& noise, std::span<RangeReading> out);

}  // namespace formation::sensing

#pragma once

// The emulated PMS5005 board of one X80 and the robot it drives: the
// protocol's answers, the wheels, encoders and watchdog, and the sonars
// and infrared sensors read through the simulator's range sensing.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "formation/emulator/x80_emulator.hpp"
#include "formation/geometry/pose2.hpp"
#include "formation/geometry/shapes.hpp"
#include "formation/hardware/x80_physics.hpp"
#include "formation/hardware/x80_protocol.hpp"
#include "formation/robot/robot_model.hpp"
#include "formation/world/world.hpp"
#include "random/stream.hpp"
#include "sensing/range_sensing.hpp"

namespace formation::emulator {

/// One emulated robot and its board. Not thread-safe; time is whatever the
/// caller says (seconds, non-decreasing), so it runs as well in a test as
/// against the clock.
class X80Board {
 public:
  X80Board(std::shared_ptr<const world::World> world, const geometry::Pose2& start, BoardOptions options = {});

  /// A frame from the host at time now; replies go to out.
  void receive(const x80::Frame& frame, double now, std::vector<x80::Frame>& out);
  /// Moves the robot on to now and appends the feedback due. `others` are
  /// the other robots' footprints: obstacles to this one and to its sensors.
  void advance(double now, std::vector<x80::Frame>& out, std::span<const geometry::Circle> others = {});

  const geometry::Pose2& pose() const { return pose_; }
  double radius() const { return model_.radius_m; }
  /// The wheels' forward speeds [m/s] now.
  x80::WheelSpeeds wheels() const { return {wheel_[0], wheel_[1]}; }
  bool moving() const { return wheel_[0] != 0.0 || wheel_[1] != 0.0; }

  const BoardStats& stats() const { return stats_; }

 private:
  void apply(const x80::Command& c);
  void set_wheel(x80::Wheel w, double forward_mps);
  void step(double dt, std::span<const geometry::Circle> others);
  void emit(std::vector<x80::Frame>& out, std::span<const geometry::Circle> others);

  std::shared_ptr<const world::World> world_;
  robot::RobotModel model_;
  BoardOptions options_;
  geometry::Pose2 pose_;
  double now_ = 0.0;
  double last_heard_ = 0.0;
  double next_feedback_ = 0.0;
  bool heard_ = false;
  bool watchdog_tripped_ = false;
  double wheel_[2] = {0.0, 0.0};  // forward speed [m/s], left and right
  std::int8_t polarity_[2] = {1, 1};
  double travel_ticks_[2] = {0.0, 0.0};  // not yet counted fractions of a tick
  std::uint16_t count_[2] = {0, 0};      // the encoder counters
  double speed_ticks_[2] = {0.0, 0.0};
  bool stream_motor_ = false;
  bool stream_custom_ = false;
  bool stream_sensor_ = false;
  random::Stream noise_;
  sensing::SensorRig rig_;  // culls for other X80s
  sensing::SensingScratch scratch_;
  std::vector<sensing::RangeReading> readings_;
  BoardStats stats_;
};

}  // namespace formation::emulator

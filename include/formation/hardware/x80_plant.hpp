#pragma once

// X80s as the simulation's plant: each step the controllers' commands go
// to the robots as wheel velocities, the plant waits out the step on the
// steady clock while it reads their feedback, and it reports the poses
// their odometry gives. Every robot is stopped when the run ends, when the
// plant is destroyed (any error, any exit), and at once when one link falls
// silent for longer than its timeout.

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "formation/hardware/x80_robot.hpp"
#include "formation/robot/robot_model.hpp"
#include "formation/sim/plant.hpp"

namespace formation::hardware {

/// One robot of the run: its name (for messages), its link and where its
/// odometry starts (the scenario's pose).
struct PlantRobot {
  std::string name;
  LinkAddress address;
  geometry::Pose2 start;
};

class X80Plant final : public sim::Plant {
 public:
  /// Connects to every robot, sets each up and waits up to ready_timeout
  /// for all of them to report; throws LinkError naming those that did not
  /// (after stopping all).
  X80Plant(const std::vector<PlantRobot>& robots, const X80RobotOptions& options,
           std::chrono::milliseconds ready_timeout = std::chrono::milliseconds(3000));
  ~X80Plant() override;

  void read(std::span<sensing::RangeReading> readings) override;
  void act(std::span<const robot::Twist> commands, double dt, std::span<geometry::Pose2> poses) override;
  void stop() noexcept override;

  /// Steps whose end the plant found already past (the host fell behind).
  std::uint64_t late_steps() const { return late_steps_; }
  const X80Robot& robot(std::size_t i) const { return *robots_[i]; }

 private:
  void poll_all(std::chrono::steady_clock::time_point until);
  void check_links();

  std::vector<std::string> names_;
  std::vector<std::unique_ptr<X80Robot>> robots_;
  robot::RobotModel model_ = robot::x80();
  std::chrono::steady_clock::time_point next_tick_;
  bool started_ = false;
  std::uint64_t late_steps_ = 0;
};

}  // namespace formation::hardware

#pragma once

// X80s as the simulation's plant: each step the controllers' commands go
// to the robots as wheel velocities, the plant waits out the step on the
// steady clock while it reads their feedback, and it reports the poses
// their odometry gives. Every robot is stopped when the run ends, when the
// plant is destroyed (any error, any exit), and at once when one link falls
// silent for longer than its timeout or its feedback cannot be true. A
// stop is sent again and again until each robot's encoders report it
// standing still, for at most kStopTries tries.

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "formation/hardware/x80_robot.hpp"
#include "formation/plant/plant.hpp"
#include "formation/robot/robot_model.hpp"

namespace formation::hardware {

/// One robot of the run: its name (for messages), its link and where its
/// odometry starts (the scenario's pose).
struct PlantRobot {
  std::string name;
  LinkAddress address;
  geometry::Pose2 start;
};

/// The wait for the robots to report at start was cut short by a signal.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How often the stop goes out before a robot that does not report
/// standing still is given up on, and how far apart.
inline constexpr int kStopTries = 10;
inline constexpr std::chrono::milliseconds kStopRetry{100};

class X80Plant final : public plant::Plant {
 public:
  /// Connects to every robot, sets each up and waits up to ready_timeout
  /// for all of them to report; throws LinkError naming those that did not
  /// (after stopping all), AddressError for an address that cannot be a
  /// robot's, Interrupted when `interrupt` is set meanwhile.
  X80Plant(const std::vector<PlantRobot>& robots, const X80RobotOptions& options,
           std::chrono::milliseconds ready_timeout = std::chrono::milliseconds(3000),
           const std::atomic<bool>* interrupt = nullptr);
  ~X80Plant() override;

  void sense(std::size_t id, std::span<robot::RangeReading> out, int worker) override;
  /// The poses are the robots' odometry; the twists carried out, the arcs
  /// between the poses reported (a robot lags, slips, or misses a message).
  void act(std::span<const robot::Twist> commands, double dt, const plant::Motion& motion) override;
  void stop() noexcept override;
  std::string unconfirmed_stop() const override { return unconfirmed_; }

  /// Sends every robot a stop, from any thread, for as long as the action
  /// lives (it keeps the links open): what a second Ctrl-C does.
  std::function<void()> emergency_stop() const;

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
  std::string unconfirmed_;
};

/// Stops the robots and waits for each to report standing still, sending
/// the stop again every kStopRetry, kStopTries times at most. Returns the
/// robots that never did (name: what was seen), empty when all did.
std::string stop_and_confirm(std::span<X80Robot* const> robots, std::span<const std::string> names) noexcept;

}  // namespace formation::hardware

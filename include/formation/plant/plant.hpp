#pragma once

// The robots a simulation drives when it does not simulate them: the one
// interface between the loop (sim) and real robots (hardware), in a layer
// of its own so that neither knows the other and the driver links nothing
// of the simulator.

#include <span>
#include <stdexcept>
#include <string>

#include "formation/geometry/pose2.hpp"
#include "formation/robot/kinematics.hpp"
#include "formation/robot/robot_model.hpp"

namespace formation::plant {

/// What Plant::act throws when a robot's link fails, after stopping every
/// robot: whoever runs the loop ends the run there (sim::StopReason::link_lost)
/// and keeps what was measured, without knowing which plant it drives.
class LinkLost : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Robots that are not simulated: real ones (or emulated ones on a
/// network), which sense and move by themselves. With a plant the
/// simulation only decides and measures: each step it takes the robots'
/// readings from the plant, its controllers decide, and the plant carries
/// the commands out for dt on its own clock and reports the poses reached.
/// The same scenarios, controllers, metrics and trajectory as in
/// simulation (DESIGN.md: the hardware backend replaces only the middle).
class Plant {
 public:
  virtual ~Plant();
  /// The robots' latest readings, robot by robot in id order, each robot's
  /// sensors in its model's order.
  virtual void read(std::span<robot::RangeReading> readings) = 0;
  /// Carries out commands[id] for dt seconds, returning at the step's end,
  /// and writes the poses then reached. Throws LinkLost when it cannot,
  /// after stopping every robot.
  virtual void act(std::span<const robot::Twist> commands, double dt, std::span<geometry::Pose2> poses) = 0;
  /// Stops every robot at once, and (real robots) waits a bounded time
  /// for each to report standing still. Never throws.
  virtual void stop() noexcept = 0;
  /// After stop(): the robots that did not report standing still, and
  /// what was seen; empty when every one did.
  virtual std::string unconfirmed_stop() const;
};

}  // namespace formation::plant

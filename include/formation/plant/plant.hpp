#pragma once

// The robots a simulation's loop drives: the one interface between the
// loop (sim) and whatever senses and moves, in a layer of its own so that
// neither side knows the other. Its two implementations are the simulated
// robots (sim's own) and real X80s (hardware), and the driver links
// nothing of the simulator.

#include <cstddef>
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

/// What a robot touched over a step: it would have overlapped an obstacle
/// or a wall, or another robot.
struct Contact {
  bool obstacle = false;
  bool robot = false;
};

/// The robots' state that Plant::act carries forward, by robot id.
struct Motion {
  /// In: the poses at the step's start (those act last reported, or the
  /// robots' start poses). Out: the poses reached at its end.
  std::span<geometry::Pose2> poses;
  /// Out: the twist each robot carried out over the step (what it did, not
  /// what it was told).
  std::span<robot::Twist> executed;
  /// Out, when reports_contacts(): what each robot touched over the step.
  std::span<Contact> contacts;
};

/// The robots of a run. Each step the loop takes the readings of the
/// robots it controls (sense), its controllers decide, and the plant
/// carries the commands out for dt (act): simulated robots at once, real
/// ones on their own clock, returning at the step's end. The same
/// scenarios, controllers, metrics and trajectory either way (DESIGN.md:
/// the hardware backend replaces only the middle).
class Plant {
 public:
  virtual ~Plant();
  /// Robot id's readings at the step's start, its sensors in its model's
  /// order. Called only between acts, for each robot the loop controls,
  /// from up to the loop's thread count of workers at once (worker is in
  /// [0, threads)); each robot is sensed by one worker.
  virtual void sense(std::size_t id, std::span<robot::RangeReading> out, int worker) = 0;
  /// Carries out commands[id] for dt seconds and updates `motion`. Throws
  /// LinkLost when it cannot, after stopping every robot. The loop wraps
  /// the headings reported, and ends the run (LinkLost, every robot
  /// stopped) at a pose or twist that is not finite.
  virtual void act(std::span<const robot::Twist> commands, double dt, const Motion& motion) = 0;
  /// Whether act() fills Motion::contacts. A plant that does not (real
  /// robots, which do not say what they touched) leaves the loop to judge
  /// contacts from the poses reported.
  virtual bool reports_contacts() const { return false; }
  /// Stops every robot at once, and (real robots) waits a bounded time
  /// for each to report standing still. Never throws.
  virtual void stop() noexcept = 0;
  /// After stop(): the robots that did not report standing still, and
  /// what was seen; empty when every one did.
  virtual std::string unconfirmed_stop() const;
};

}  // namespace formation::plant

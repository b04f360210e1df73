#pragma once

// A controller written in Python, in the simulation's loop: an object with
// decide(observation) -> (v, omega), called with the GIL held for the one
// robot it drives.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <atomic>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "formation/control/controller.hpp"

namespace formation::python {

/// What a Python controller is given each step: the C++ observation,
/// copied whole (the formation trail too), so that a controller may keep
/// it past the call.
class PyObservation {
 public:
  PyObservation(const control::Observation& obs, std::string robot);
  PyObservation(const PyObservation& other) : PyObservation(other.obs_, other.robot_) {}
  PyObservation& operator=(const PyObservation&) = delete;

  const control::Observation& obs() const { return obs_; }
  const std::string& robot() const { return robot_; }

 private:
  control::Observation obs_;
  std::vector<geometry::Vec2> trail_;  // obs_.formation->trail points here
  std::string robot_;
};

class PythonController final : public control::Controller {
 public:
  /// `target` has a decide method; `robot` names the robot in errors.
  /// `interrupted` is set when Ctrl-C reaches Python inside decide: the
  /// robot is then told to stand still, and whoever steps the simulation
  /// ends the run between steps.
  PythonController(pybind11::object target, std::string robot, std::shared_ptr<std::atomic<bool>> interrupted);
  ~PythonController() override;  // NOLINT(bugprone-exception-escape): see the definition
  PythonController(const PythonController&) = delete;
  PythonController& operator=(const PythonController&) = delete;

  /// Calls target.decide(observation) with the GIL held. Throws what it
  /// raised (but KeyboardInterrupt, see above), or ValueError when what it
  /// returned is no (v, omega) pair of finite numbers.
  control::Command decide(const control::Observation& obs) override;
  std::string_view type() const override { return "python"; }

 private:
  pybind11::object target_;
  pybind11::object decide_;
  std::string robot_;
  std::shared_ptr<std::atomic<bool>> interrupted_;
};

/// The command a Python controller returned: a pair (v, omega), or an
/// object with attributes v and omega. Throws ValueError naming `robot`
/// and the time when it is neither or a number is not finite.
control::Command to_command(const pybind11::handle& result, const std::string& robot, double time_s);

/// Points as an (n, 2) array of x, y [m] (a copy).
pybind11::array_t<double> points(std::span<const geometry::Vec2> pts);

/// Registers Observation, Sensor and FormationTarget in `m`.
void bind_observation(pybind11::module_& m);

}  // namespace formation::python

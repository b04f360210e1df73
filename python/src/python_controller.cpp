#include "python_controller.hpp"

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <utility>

namespace formation::python {

namespace py = pybind11;

PythonController::PythonController(py::object target, std::string robot, std::shared_ptr<std::atomic<bool>> interrupted)
    : target_(std::move(target)), robot_(std::move(robot)), interrupted_(std::move(interrupted)) {
  if (!py::hasattr(target_, "decide")) {
    throw py::type_error(fmt::format("the controller given for robot '{}' has no decide(observation) method", robot_));
  }
  decide_ = target_.attr("decide");
  if (!PyCallable_Check(decide_.ptr())) {
    throw py::type_error(fmt::format("the controller given for robot '{}': decide is not callable", robot_));
  }
}

// Taking the GIL throws only when the interpreter is gone, where ending is right.
// NOLINTNEXTLINE(bugprone-exception-escape)
PythonController::~PythonController() {
  // The simulation may be freed where the GIL is not held (a run's thread).
  py::gil_scoped_acquire gil;
  decide_ = py::object();
  target_ = py::object();
}

control::Command PythonController::decide(const control::Observation& obs) {
  py::gil_scoped_acquire gil;
  if (interrupted_->load()) return {};
  py::object result;
  try {
    result = decide_(py::cast(PyObservation(obs, robot_)));
  } catch (py::error_already_set& e) {
    // Python takes Ctrl-C in whatever Python code runs next: most often
    // here. The step goes on with this robot standing; the run ends after it.
    if (!e.matches(PyExc_KeyboardInterrupt)) throw;
    interrupted_->store(true);
    return {};
  }
  return to_command(result, robot_, obs.time_s);
}

PyObservation::PyObservation(const control::Observation& obs, std::string robot) : obs_(obs), robot_(std::move(robot)) {
  if (obs_.formation) {
    trail_.assign(obs.formation->trail.begin(), obs.formation->trail.end());
    obs_.formation->trail = trail_;
  }
}

control::Command to_command(const py::handle& result, const std::string& robot, double time_s) {
  const auto refuse = [&](const std::string& why) {
    return py::value_error(
        fmt::format("robot '{}', t = {:g} s: decide() returned {}; it must return (v, omega), "
                    "finite numbers in m/s and rad/s",
                    robot, time_s, why));
  };
  double v = 0.0;
  double omega = 0.0;
  if (py::isinstance<py::bool_>(result)) throw refuse(py::repr(result).cast<std::string>());
  try {
    if (py::hasattr(result, "v") && py::hasattr(result, "omega")) {
      v = py::cast<double>(result.attr("v"));
      omega = py::cast<double>(result.attr("omega"));
    } else {
      const auto pair = py::reinterpret_borrow<py::sequence>(result);
      if (!PySequence_Check(result.ptr()) || py::isinstance<py::str>(result) || pair.size() != 2) {
        throw refuse(py::repr(result).cast<std::string>());
      }
      if (py::isinstance<py::bool_>(pair[0]) || py::isinstance<py::bool_>(pair[1])) {
        throw refuse(py::repr(result).cast<std::string>());
      }
      v = py::cast<double>(pair[0]);
      omega = py::cast<double>(pair[1]);
    }
  } catch (const py::cast_error&) {
    throw refuse(py::repr(result).cast<std::string>());
  }
  if (!std::isfinite(v) || !std::isfinite(omega)) throw refuse(fmt::format("({}, {})", v, omega));
  return {v, omega};
}

py::array_t<double> points(std::span<const geometry::Vec2> pts) {
  py::array_t<double> a({static_cast<py::ssize_t>(pts.size()), py::ssize_t{2}});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < pts.size(); ++k) {
    w(static_cast<py::ssize_t>(k), 0) = pts[k].x;
    w(static_cast<py::ssize_t>(k), 1) = pts[k].y;
  }
  return a;
}

namespace {

py::tuple xy(geometry::Vec2 p) { return py::make_tuple(p.x, p.y); }
py::tuple pose(const geometry::Pose2& p) { return py::make_tuple(p.position.x, p.position.y, p.theta); }

// One field of every reading, as an array over the sensors.
template <class T, class Field>
py::array_t<T> per_sensor(const PyObservation& o, Field field) {
  const auto& ranges = o.obs().ranges;
  py::array_t<T> a(static_cast<py::ssize_t>(ranges.size()));
  auto w = a.template mutable_unchecked<1>();
  for (std::size_t k = 0; k < ranges.size(); ++k) w(static_cast<py::ssize_t>(k)) = ranges[k].*field;
  return a;
}

}  // namespace

void bind_observation(py::module_& m) {
  py::class_<control::RangeObservation>(m, "Sensor", "One range reading, in the robot frame.")
      .def_property_readonly(
          "mount", [](const control::RangeObservation& r) { return xy(r.mount); },
          "(x, y) of the sensor in the robot frame [m]")
      .def_readonly("bearing", &control::RangeObservation::bearing_rad, "sensor axis, CCW from forward [rad]")
      .def_readonly("range", &control::RangeObservation::range_m, "measured range from the sensor [m]")
      .def_readonly("max_range", &control::RangeObservation::max_range_m, "[m]")
      .def_readonly("min_range", &control::RangeObservation::min_range_m, "anything nearer reads as this [m]")
      .def_readonly("fov", &control::RangeObservation::fov_rad, "the beam's full opening angle [rad]")
      .def_readonly("hit", &control::RangeObservation::hit, "False: nothing within max_range")
      .def("__repr__", [](const control::RangeObservation& r) {
        return fmt::format("Sensor(bearing={:.3f}, range={:.3f}, hit={})", r.bearing_rad, r.range_m, r.hit);
      });

  py::class_<control::FormationTarget>(m, "FormationTarget",
                                       "A follower's reference robot and the place to keep from it.")
      .def_property_readonly(
          "reference_pose", [](const control::FormationTarget& t) { return pose(t.reference_pose); },
          "(x, y, theta) of the reference robot, world frame")
      .def_readonly("reference_v", &control::FormationTarget::reference_v, "its last forward speed [m/s]")
      .def_readonly("reference_omega", &control::FormationTarget::reference_omega, "its last turn rate [rad/s]")
      .def_readonly("rho_d", &control::FormationTarget::rho_d, "desired distance to it [m]")
      .def_readonly("alpha_d", &control::FormationTarget::alpha_d, "desired bearing of it [rad]")
      .def_readonly("leader_arrived", &control::FormationTarget::leader_arrived)
      .def_property_readonly(
          "trail", [](const control::FormationTarget& t) { return points(t.trail); },
          "the way the leader came, oldest first: an (n, 2) array [m]");

  py::class_<PyObservation>(m, "Observation", "Everything a controller may know this step.")
      .def_property_readonly(
          "robot", [](const PyObservation& o) { return o.robot(); }, "the robot's name")
      .def_property_readonly(
          "time", [](const PyObservation& o) { return o.obs().time_s; }, "[s]")
      .def_property_readonly(
          "dt", [](const PyObservation& o) { return o.obs().dt_s; }, "control period [s]")
      .def_property_readonly(
          "pose", [](const PyObservation& o) { return pose(o.obs().pose); }, "(x, y, theta), world frame [m, m, rad]")
      .def_property_readonly(
          "goal",
          [](const PyObservation& o) { return o.obs().goal ? py::object(xy(*o.obs().goal)) : py::object(py::none()); },
          "(x, y) [m], or None")
      .def_property_readonly(
          "goal_tolerance", [](const PyObservation& o) { return o.obs().goal_tolerance_m; }, "[m]")
      .def_property_readonly(
          "radius", [](const PyObservation& o) { return o.obs().radius_m; }, "footprint radius [m]")
      .def_property_readonly(
          "sensors", [](const PyObservation& o) { return o.obs().ranges; }, "one Sensor per range sensor")
      .def_property_readonly(
          "ranges", [](const PyObservation& o) { return per_sensor<double>(o, &control::RangeObservation::range_m); },
          "every sensor's range [m], as an array")
      .def_property_readonly(
          "bearings",
          [](const PyObservation& o) { return per_sensor<double>(o, &control::RangeObservation::bearing_rad); },
          "every sensor's axis in the robot frame [rad], as an array")
      .def_property_readonly(
          "hits", [](const PyObservation& o) { return per_sensor<bool>(o, &control::RangeObservation::hit); },
          "whether each sensor saw anything within its range")
      .def_property_readonly(
          "teammates",
          [](const PyObservation& o) {
            py::array_t<double> a({static_cast<py::ssize_t>(o.obs().teammates.size()), py::ssize_t{3}});
            auto w = a.mutable_unchecked<2>();
            for (std::size_t k = 0; k < o.obs().teammates.size(); ++k) {
              const auto i = static_cast<py::ssize_t>(k);
              w(i, 0) = o.obs().teammates[k].center.x;
              w(i, 1) = o.obs().teammates[k].center.y;
              w(i, 2) = o.obs().teammates[k].radius;
            }
            return a;
          },
          "footprints of the teammates it is told of: an (n, 3) array of x, y, radius [m]")
      .def_property_readonly(
          "formation",
          [](const PyObservation& o) -> const control::FormationTarget* {
            return o.obs().formation ? &*o.obs().formation : nullptr;
          },
          py::return_value_policy::reference_internal, "a follower's FormationTarget, or None")
      .def("__repr__", [](const PyObservation& o) {
        return fmt::format("Observation(robot='{}', time={:g}, pose=({:.3f}, {:.3f}, {:.3f}))", o.robot(),
                           o.obs().time_s, o.obs().pose.position.x, o.obs().pose.position.y, o.obs().pose.theta);
      });
}

}  // namespace formation::python

// The Python module formation._core: scenarios, simulations stepped from
// Python (with controllers of Python's own), runs into directories and
// sweeps, over the library's runner (docs/python.md). Long work releases
// the GIL, so runs on several Python threads proceed side by side.

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "formation/build_info.hpp"
#include "formation/io/file_error.hpp"
#include "formation/run/runner.hpp"
#include "formation/scenario/scenario.hpp"
#include "formation/sim/simulation.hpp"
#include "formation/study/spec.hpp"
#include "formation/study/sweep.hpp"
#include "formation/world/occupancy_map.hpp"
#include "python_controller.hpp"

namespace formation::python {
namespace {

namespace py = pybind11;
namespace fs = std::filesystem;

using ScenarioPtr = std::shared_ptr<scenario::Scenario>;

// `set`: a dict of dotted keys to values (a str as YAML text, as after
// --set KEY=, anything else as JSON), or a list of "KEY=VALUE" strings.
std::vector<scenario::Override> overrides_from(const py::object& set) {
  std::vector<scenario::Override> out;
  if (set.is_none()) return out;
  const py::module_ json = py::module_::import("json");
  if (py::isinstance<py::dict>(set)) {
    for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(set)) {
      const std::string k = py::str(key);
      const std::string v =
          py::isinstance<py::str>(value) ? value.cast<std::string>() : json.attr("dumps")(value).cast<std::string>();
      out.push_back({k, v, {}});
    }
    return out;
  }
  if (py::isinstance<py::str>(set) || py::isinstance<py::bytes>(set)) {
    throw py::type_error("set takes a dict of keys to values or a list of 'KEY=VALUE', not one string");
  }
  for (const py::handle item : set) {
    const std::string text = py::str(item);
    const std::optional<scenario::Override> o = scenario::parse_override(text);
    if (!o) throw py::value_error(fmt::format("override '{}' is not KEY=VALUE", text));
    out.push_back(*o);
  }
  return out;
}

fs::path scenarios_dir() { return py::module_::import("formation").attr("scenarios_dir")().cast<fs::path>(); }

// A scenario from a file, a bundled name or a dict.
ScenarioPtr load(const py::object& source, const py::object& set) {
  const std::vector<scenario::Override> overrides = overrides_from(set);
  if (py::isinstance<py::dict>(source)) {
    // JSON is YAML: the dict goes through the loader as a file would.
    std::string text = py::module_::import("json").attr("dumps")(source, py::arg("indent") = 1).cast<std::string>();
    py::gil_scoped_release release;
    return std::make_shared<scenario::Scenario>(scenario::load_text(std::move(text), "<dict>", overrides));
  }
  const std::string arg = py::str(source);
  const std::optional<fs::path> file = scenario::resolve(arg, scenarios_dir());
  if (!file) {
    throw py::value_error(
        fmt::format("no scenario '{}': no such file, and none of that name in {}", arg, scenarios_dir().string()));
  }
  py::gil_scoped_release release;
  return std::make_shared<scenario::Scenario>(scenario::load(*file, overrides));
}

ScenarioPtr parse(const std::string& text, const py::object& set, const std::string& name) {
  const std::vector<scenario::Override> overrides = overrides_from(set);
  py::gil_scoped_release release;
  return std::make_shared<scenario::Scenario>(scenario::load_text(text, name, overrides));
}

// Whether this is Python's main thread, the one that takes signals.
bool is_main_thread() {
  const py::object threading = py::module_::import("threading");
  return threading.attr("current_thread")().is(threading.attr("main_thread")());
}

// As the command line's --threads.
constexpr int kMostThreads = 1024;
// Ctrl-C is looked for between steps this many steps apart.
constexpr long kStepsBetweenSignalChecks = 64;

py::dict read_json(const fs::path& file) {
  const py::module_ io = py::module_::import("io");
  const py::object f = io.attr("open")(file.string(), "r", py::arg("encoding") = "utf-8");
  const py::object d = py::module_::import("json").attr("load")(f);
  f.attr("close")();
  return d.cast<py::dict>();
}

// A simulation of a scenario, perhaps with Python controllers in it.
class PySimulation {
 public:
  PySimulation(ScenarioPtr scn, const py::object& controllers, std::optional<int> threads) : scn_(std::move(scn)) {
    if (!scn_) throw py::type_error("a simulation needs a Scenario (formation.load makes one), not None");
    std::vector<sim::RobotSetup> robots = scenario::make_robots(*scn_);
    sim::SimConfig config = scenario::make_config(*scn_);
    bool python_controlled = false;
    if (!controllers.is_none()) {
      if (!py::isinstance<py::dict>(controllers)) {
        throw py::type_error("controllers must be a dict of robot names (or ids) to controllers");
      }
      std::vector<bool> given(robots.size(), false);
      for (const auto& [key, target] : py::reinterpret_borrow<py::dict>(controllers)) {
        const std::size_t id = robot_id(robots, key);
        if (given[id]) {
          throw py::value_error(
              fmt::format("robot '{}' is given two controllers (by name and by id)", robots[id].name));
        }
        given[id] = true;
        robots[id].controller = std::make_unique<PythonController>(py::reinterpret_borrow<py::object>(target),
                                                                   robots[id].name, interrupted_);
        python_controlled = true;
      }
    }
    if (threads) {
      if (*threads < 1 || *threads > kMostThreads) {
        throw py::value_error(fmt::format("threads must be from 1 to {}, not {}", kMostThreads, *threads));
      }
      config.threads = *threads;
    }
    // Python controllers take the GIL in turn; one thread keeps their
    // calls in the simulation's own order, so a run is reproducible.
    if (python_controlled && config.threads > 1) {
      if (threads) throw py::value_error("a simulation with Python controllers runs on one thread");
      config.threads = 1;
    }
    sim_ = std::make_unique<sim::Simulation>(scn_->make_world(), std::move(robots), config);
  }

  ScenarioPtr scenario_ptr() const { return scn_; }
  sim::Simulation& sim() {
    if (failed_) {
      throw std::runtime_error(
          fmt::format("this simulation stopped at t = {:g} s on an error in a step; make a new one", sim_->time()));
    }
    return *sim_;
  }
  // For reading: refused on another thread while one steps it (a decide of
  // its own controllers, on the stepping thread, may read it).
  const sim::Simulation& view() const {
    if (busy_ && busy_owner_ != std::this_thread::get_id()) {
      throw std::runtime_error("this simulation is being stepped by another thread");
    }
    return *sim_;
  }

  // Steps up to n times, stopping when done or at Ctrl-C (between steps,
  // raising what the signal's handler raised, KeyboardInterrupt for Ctrl-C);
  // an exception from within a step (a Python controller's) leaves the
  // simulation unusable.
  void step(long n) {
    if (n < 0) throw py::value_error(fmt::format("cannot take {} steps", n));
    sim::Simulation& s = sim();
    const Busy busy(*this);
    bool signalled = false;
    {
      py::gil_scoped_release release;
      for (long k = 0; k < n && !s.done() && !interrupted_->load(); ++k) {
        if (k > 0 && k % kStepsBetweenSignalChecks == 0) {
          const py::gil_scoped_acquire gil;
          if (PyErr_CheckSignals() != 0) {
            signalled = true;
            break;
          }
        }
        try {
          s.step();
        } catch (...) {
          failed_ = true;
          throw;
        }
      }
    }
    if (signalled) throw py::error_already_set();
    raise_if_interrupted();
  }

  // Runs to the end, through the library's runner: into out, if given.
  py::dict run(const run::RunSettings& base, const py::object& out, bool trajectory) {
    if (ran_) throw std::runtime_error("this simulation has been run; make a new one");
    if (sim().tick() != 0) throw std::runtime_error("run() runs a simulation from its start; this one has stepped");
    const Busy busy(*this);
    ran_ = true;
    run::RunSettings settings = base;
    if (!out.is_none()) settings.out = out.cast<fs::path>();
    settings.trajectory = trajectory;
    // Ctrl-C in Python ends the run, its files written up to then. Only the
    // main thread takes signals; it looks for them every so many steps (the
    // GIL taken each time), or hears of them from a Python controller.
    const bool main_thread = is_main_thread();
    std::optional<py::error_already_set> signalled;
    long calls = 0;
    settings.stop_requested = [&] {
      if (interrupted_->load()) return true;
      if (!main_thread || ++calls % kStepsBetweenSignalChecks != 0) return false;
      const py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) signalled.emplace();
      return signalled.has_value();
    };
    run::RunResult result;
    {
      py::gil_scoped_release release;
      run::Runner runner(*scn_, settings);
      try {
        result = runner.run(*sim_);
      } catch (...) {
        failed_ = true;
        throw;
      }
    }
    py::dict d;
    d["end"] = result.end == run::RunEnd::done ? "done" : "interrupted";
    d["stop_reason"] = stop_reason();
    d["run_id"] = result.run_id;
    d["wall_time"] = result.wall_time_s;
    d["written"] = result.written;
    d["notes"] = result.notes;
    // What metrics.json holds when one was written (its run id, its times).
    d["metrics"] = settings.out.empty() ? metrics(base, result.wall_time_s) : read_json(settings.out / "metrics.json");
    // The run's files are written; the interrupt is Python's to handle.
    if (signalled) throw *signalled;
    raise_if_interrupted();
    return d;
  }

  void interrupt() {
    sim::Simulation& s = sim();
    const Busy busy(*this);
    if (!s.done()) s.interrupt();
  }

  py::object stop_reason() const {
    const std::optional<sim::StopReason> r = view().stop_reason();
    return r ? py::object(py::str(std::string(sim::to_string(*r)))) : py::object(py::none());
  }

  py::dict metrics(const run::RunSettings& base, double wall_time_s = 0.0) const {
    const sim::Simulation& s = view();
    const io::RunInfo info = run::run_info(*scn_, s, base, wall_time_s);
    const std::string text = io::metrics_json_text(s, scn_->name, info);
    return py::module_::import("json").attr("loads")(text).cast<py::dict>();
  }

 private:
  static std::size_t robot_id(const std::vector<sim::RobotSetup>& robots, const py::handle& key) {
    if (py::isinstance<py::bool_>(key)) throw py::type_error("a robot is named by its name or its id, not a bool");
    if (py::isinstance<py::int_>(key)) {
      const long id = key.cast<long>();
      if (id < 0 || static_cast<std::size_t>(id) >= robots.size()) {
        throw py::key_error(fmt::format("no robot {}: the scenario has {} robots", id, robots.size()));
      }
      return static_cast<std::size_t>(id);
    }
    const std::string name = py::str(key);
    for (std::size_t id = 0; id < robots.size(); ++id) {
      if (robots[id].name == name) return id;
    }
    throw py::key_error(fmt::format("no robot named '{}' in the scenario", name));
  }

  // A Ctrl-C a Python controller took: the stepping ended after its step,
  // and KeyboardInterrupt goes to the caller.
  void raise_if_interrupted() {
    if (!interrupted_->exchange(false)) return;
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }

  // Marks the simulation in use for a call that releases the GIL: another
  // Python thread stepping it, or reading it through the module, meanwhile
  // is refused (numpy views already made are the reader's to leave alone).
  class Busy {
   public:
    explicit Busy(PySimulation& s) : s_(s) {
      if (s_.busy_.exchange(true)) throw std::runtime_error("this simulation is being stepped by another thread");
      s_.busy_owner_ = std::this_thread::get_id();
    }
    ~Busy() {
      s_.busy_owner_ = std::thread::id();
      s_.busy_ = false;
    }
    Busy(const Busy&) = delete;
    Busy& operator=(const Busy&) = delete;

   private:
    PySimulation& s_;
  };

  ScenarioPtr scn_;
  std::unique_ptr<sim::Simulation> sim_;
  std::atomic<bool> busy_{false};
  std::atomic<std::thread::id> busy_owner_{};
  std::shared_ptr<std::atomic<bool>> interrupted_ = std::make_shared<std::atomic<bool>>(false);
  std::atomic<bool> failed_{false};
  bool ran_ = false;
};

// A read-only array over `data`, kept alive by `owner`.
template <class T>
py::array view(const T* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides, py::handle owner) {
  py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides), data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

// The readings of every robot as an (n, sensors) array of one field: a view
// when every robot has as many sensors and they lie one robot after the
// other, else a copy padded with NaN (or False).
template <class T, class Field>
py::array readings_array(const PySimulation& self, py::handle owner, Field field, T pad) {
  const sim::Simulation& s = self.view();
  const std::size_t n = s.robot_count();
  std::size_t most = 0;
  bool regular = n > 0;
  for (std::size_t id = 0; id < n; ++id) {
    const auto r = s.readings(id);
    most = std::max(most, r.size());
    regular = regular && r.size() == s.readings(0).size() && r.data() == s.readings(0).data() + id * r.size();
  }
  constexpr auto kStride = static_cast<py::ssize_t>(sizeof(robot::RangeReading));
  if (regular && most > 0) {
    const auto* base = reinterpret_cast<const std::byte*>(s.readings(0).data());
    const auto* first = reinterpret_cast<const T*>(base + field);
    return view(first, {static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(most)},
                {kStride * static_cast<py::ssize_t>(most), kStride}, owner);
  }
  py::array_t<T> a({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(most)});
  auto w = a.template mutable_unchecked<2>();
  for (std::size_t id = 0; id < n; ++id) {
    const auto r = s.readings(id);
    for (std::size_t k = 0; k < most; ++k) {
      const auto i = static_cast<py::ssize_t>(id);
      const auto j = static_cast<py::ssize_t>(k);
      if (k < r.size()) {
        w(i, j) = *reinterpret_cast<const T*>(reinterpret_cast<const std::byte*>(&r[k]) + field);
      } else {
        w(i, j) = pad;
      }
    }
  }
  return a;
}

// A robot's name or role, of every robot by id.
template <class Of>
std::vector<std::string> per_robot(const PySimulation& self, Of of) {
  std::vector<std::string> out;
  for (std::size_t id = 0; id < self.view().robot_count(); ++id) out.emplace_back(of(self.view(), id));
  return out;
}

run::RunSettings settings_of_build() {
  run::RunSettings s;
  s.version = std::string(app::version());
  s.commit = std::string(app::commit());
  return s;
}

run::OutputOptions outputs_from(bool pictures, bool plots, bool replay) {
  run::OutputOptions o;
  o.final_picture = pictures;
  o.plots = plots;
  o.replay = replay;
  return o;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "formation: teams of differential-drive robots through cluttered terrain (docs/python.md)";
  m.attr("__version__") = std::string(app::version());
  m.attr("commit") = std::string(app::commit());

  static py::exception<scenario::ScenarioError> scenario_error(m, "ScenarioError", PyExc_ValueError);
  static py::exception<io::FileError> file_error(m, "FileError", PyExc_OSError);
  static py::exception<world::MapError> map_error(m, "MapError", PyExc_OSError);
  static py::exception<study::SweepError> sweep_error(m, "SweepError", PyExc_ValueError);
  // pybind11 takes a translator of this very signature, by value.
  // NOLINTNEXTLINE(performance-unnecessary-value-param)
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const scenario::ScenarioError& e) {
      scenario_error(e.what());
    } catch (const io::FileError& e) {
      file_error(e.what());
    } catch (const world::MapError& e) {
      map_error(e.what());
    } catch (const study::SweepError& e) {
      sweep_error(e.what());
    }
  });

  bind_observation(m);

  py::class_<scenario::Scenario, ScenarioPtr>(m, "Scenario", "A validated scenario (formation.load makes one).")
      .def_readonly("name", &scenario::Scenario::name)
      .def_readonly("description", &scenario::Scenario::description)
      .def_readonly("file", &scenario::Scenario::file)
      .def_readonly("seed", &scenario::Scenario::seed)
      .def_readonly("yaml", &scenario::Scenario::effective_yaml, "the document as run, overrides applied")
      .def_property_readonly("controller",
                             [](const scenario::Scenario& s) { return std::string(to_string(s.controller.type)); })
      .def_property_readonly(
          "dt", [](const scenario::Scenario& s) { return s.sim.dt_s; }, "[s]")
      .def_property_readonly(
          "max_time", [](const scenario::Scenario& s) { return s.sim.max_time_s; }, "[s]")
      .def_property_readonly(
          "polygons",
          [](const scenario::Scenario& s) {
            std::vector<py::array_t<double>> out;
            for (const geometry::Polygon& poly : s.polygons) out.push_back(points(poly.vertices()));
            return out;
          },
          "the polygon obstacles, each a (k, 2) array of its vertices [m]")
      .def_property_readonly(
          "circles",
          [](const scenario::Scenario& s) {
            py::array_t<double> a({static_cast<py::ssize_t>(s.circles.size()), py::ssize_t{3}});
            auto w = a.mutable_unchecked<2>();
            for (std::size_t k = 0; k < s.circles.size(); ++k) {
              const auto i = static_cast<py::ssize_t>(k);
              w(i, 0) = s.circles[k].center.x;
              w(i, 1) = s.circles[k].center.y;
              w(i, 2) = s.circles[k].radius;
            }
            return a;
          },
          "the circle obstacles, an (n, 3) array of x, y, radius [m]")
      .def_property_readonly(
          "bounds",
          [](const scenario::Scenario& s) {
            return s.bounds
                       ? py::object(py::make_tuple(s.bounds->min.x, s.bounds->min.y, s.bounds->max.x, s.bounds->max.y))
                       : py::object(py::none());
          },
          "(min x, min y, max x, max y) of the walls around the world [m], or None")
      .def_property_readonly(
          "goal",
          [](const scenario::Scenario& s) {
            return s.goal ? py::object(py::make_tuple(s.goal->position.x, s.goal->position.y)) : py::object(py::none());
          },
          "the scenario's goal (x, y) [m], or None")
      .def_property_readonly("robot_names",
                             [](const scenario::Scenario& s) {
                               std::vector<std::string> names;
                               for (const auto& r : s.robots) names.push_back(r.name);
                               return names;
                             })
      .def_property_readonly("warnings",
                             [](const scenario::Scenario& s) {
                               std::vector<std::string> out;
                               for (const auto& w : s.warnings) out.push_back(scenario::format(w, "warning"));
                               return out;
                             })
      .def("__repr__", [](const scenario::Scenario& s) {
        return fmt::format("Scenario('{}', {} robots, controller {})", s.name, s.robots.size(),
                           to_string(s.controller.type));
      });

  m.def("load", &load, py::arg("source"), py::arg("set") = py::none(),
        "A scenario from a file, a bundled name ('thesis/ch8-concave') or a dict, with overrides `set` "
        "(a dict of dotted keys, or a list of 'KEY=VALUE'). Raises ScenarioError listing every problem.");
  m.def("parse", &parse, py::arg("text"), py::arg("set") = py::none(), py::arg("name") = "<text>",
        "A scenario from the text of a scenario file; `name` names it in errors.");
  m.def(
      "bundled",
      [] {
        std::vector<std::pair<std::string, std::string>> out;
        for (const auto& b : scenario::list_bundled(scenarios_dir())) out.emplace_back(b.name, b.description);
        return out;
      },
      "The bundled scenarios: (name, description) pairs, sorted by name.");

  py::class_<PySimulation>(m, "Simulation", "A simulation of a scenario, stepped from Python.")
      .def(py::init<ScenarioPtr, py::object, std::optional<int>>(), py::arg("scenario"),
           py::arg("controllers") = py::none(), py::arg("threads") = py::none(),
           "`controllers`: a dict of robot names (or ids) to objects with decide(observation) -> (v, omega), "
           "which drive those robots instead of the scenario's controller.")
      .def_property_readonly("scenario", &PySimulation::scenario_ptr)
      .def("step", &PySimulation::step, py::arg("n") = 1, "Takes up to n steps (fewer once done).")
      .def(
          "run",
          [](PySimulation& self, const py::object& out, bool trajectory, bool pictures, bool plots, bool replay) {
            run::RunSettings s = settings_of_build();
            s.outputs = outputs_from(pictures, plots, replay);
            return self.run(s, out, trajectory);
          },
          py::arg("out") = py::none(), py::arg("trajectory") = true, py::arg("pictures") = true,
          py::arg("plots") = false, py::arg("replay") = false,
          "Runs from the start to the end through the library's runner, writing the run directory `out` if "
          "given (as `formation run` does). Returns the result, with the metrics.")
      .def("interrupt", &PySimulation::interrupt, "Ends the run now: stop_reason 'interrupted'.")
      .def_property_readonly("done", [](const PySimulation& self) { return self.view().done(); })
      .def_property_readonly("stop_reason", &PySimulation::stop_reason, "why it ended, or None while it runs")
      .def_property_readonly("tick", [](const PySimulation& self) { return self.view().tick(); })
      .def_property_readonly(
          "time", [](const PySimulation& self) { return self.view().time(); }, "[s]")
      .def_property_readonly(
          "dt", [](const PySimulation& self) { return self.view().config().dt_s; }, "[s]")
      .def_property_readonly("threads", [](const PySimulation& self) { return self.view().config().threads; })
      .def("__len__", [](const PySimulation& self) { return self.view().robot_count(); })
      .def_property_readonly("names",
                             [](const PySimulation& self) {
                               return per_robot(self,
                                                [](const sim::Simulation& s, std::size_t id) { return s.name(id); });
                             })
      .def_property_readonly(
          "roles",
          [](const PySimulation& self) {
            return per_robot(self, [](const sim::Simulation& s, std::size_t id) { return sim::to_string(s.role(id)); });
          })
      .def_property_readonly(
          "poses",
          [](const py::object& self) {
            const sim::Simulation& s = self.cast<const PySimulation&>().view();
            static_assert(sizeof(geometry::Pose2) == 3 * sizeof(double));
            return view(&s.poses().data()->position.x, {static_cast<py::ssize_t>(s.robot_count()), 3},
                        {sizeof(geometry::Pose2), sizeof(double)}, self);
          },
          "(n, 3) read-only view of x, y [m] and theta [rad] by robot id")
      .def_property_readonly(
          "twists",
          [](const py::object& self) {
            const sim::Simulation& s = self.cast<const PySimulation&>().view();
            static_assert(sizeof(robot::Twist) == 2 * sizeof(double));
            return view(&s.executed().data()->v, {static_cast<py::ssize_t>(s.robot_count()), 2},
                        {sizeof(robot::Twist), sizeof(double)}, self);
          },
          "(n, 2) read-only view of v [m/s] and omega [rad/s] carried out over the last step")
      .def_property_readonly(
          "ranges",
          [](const py::object& self) {
            return readings_array<double>(self.cast<const PySimulation&>(), self,
                                          offsetof(robot::RangeReading, range_m),
                                          std::numeric_limits<double>::quiet_NaN());
          },
          "(n, sensors) read-only view of the last readings [m], as the controllers got them")
      .def_property_readonly(
          "hits",
          [](const py::object& self) {
            return readings_array<bool>(self.cast<const PySimulation&>(), self, offsetof(robot::RangeReading, hit),
                                        false);
          },
          "(n, sensors) read-only view: whether each reading saw anything")
      .def_property_readonly(
          "goals",
          [](const PySimulation& self) {
            const sim::Simulation& s = self.view();
            py::list out;
            for (std::size_t id = 0; id < s.robot_count(); ++id) {
              const auto& g = s.goal(id);
              out.append(g ? py::object(py::make_tuple(g->position.x, g->position.y)) : py::object(py::none()));
            }
            return out;
          })
      .def(
          "metrics", [](const PySimulation& self) { return self.metrics(settings_of_build()); },
          "metrics.json's fields for the run as it stands, as a dict")
      .def_property_readonly(
          "state_hash", [](const PySimulation& self) { return self.view().state_hash(); },
          "a hash of the exact state, for determinism checks")
      .def_property_readonly("rays_cast", [](const PySimulation& self) { return self.view().rays_cast(); });

  m.def(
      "run",
      [](ScenarioPtr scn, const py::object& out, const py::object& controllers, bool trajectory, bool pictures,
         bool plots, bool replay) {
        PySimulation sim(std::move(scn), controllers, std::nullopt);
        run::RunSettings s = settings_of_build();
        s.outputs = outputs_from(pictures, plots, replay);
        return sim.run(s, out, trajectory);
      },
      py::arg("scenario"), py::arg("out") = py::none(), py::arg("controllers") = py::none(),
      py::arg("trajectory") = true, py::arg("pictures") = true, py::arg("plots") = false, py::arg("replay") = false,
      "Runs a scenario to its end (as `formation run`), into `out` if given; releases the GIL while it runs.");

  m.def(
      "sweep",
      [](const fs::path& spec_file, const fs::path& out, std::size_t jobs) {
        if (jobs < 1 || jobs > static_cast<std::size_t>(kMostThreads)) {
          throw py::value_error(fmt::format("jobs must be from 1 to {}, not {}", kMostThreads, jobs));
        }
        // Ctrl-C (on the main thread) stops the sweep as it does
        // `formation sweep`'s: no run is started, what finished is kept.
        const bool main_thread = is_main_thread();
        std::atomic<bool> stop{false};
        std::optional<py::error_already_set> signalled;
        study::SweepResult r;
        {
          py::gil_scoped_release release;
          const study::SweepSpec spec = study::load_spec(spec_file);
          study::SweepOptions options;
          options.out = out;
          options.jobs = jobs;
          options.stop = &stop;
          options.progress = [&](const study::SweepProgress&) {
            if (!main_thread || signalled) return;
            const py::gil_scoped_acquire gil;
            if (PyErr_CheckSignals() != 0) {
              signalled.emplace();
              stop = true;
            }
          };
          r = study::run_sweep(spec, options);
        }
        if (signalled) throw *signalled;
        py::dict d;
        d["total"] = r.total;
        d["resumed"] = r.resumed;
        d["ran"] = r.ran;
        d["successes"] = r.successes;
        d["wall_time"] = r.wall_time_s;
        d["run_time"] = r.run_time_s;
        d["written"] = r.written;
        return d;
      },
      py::arg("spec"), py::arg("out"), py::arg("jobs") = 1,
      "Runs a study file's sweep into `out` on `jobs` threads (as `formation sweep`), resuming what is there.");
}

}  // namespace formation::python

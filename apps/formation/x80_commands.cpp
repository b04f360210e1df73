#include "formation/x80_commands.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "formation/hardware/x80_plant.hpp"
#include "formation/scenario/scenario.hpp"
#include "formation/stop_on_signal.hpp"
#include "formation/usage_error.hpp"

namespace formation::app {

namespace {

void check_probability(double p, const char* what) {
  if (!(p >= 0.0 && p <= 1.0)) throw UsageError{fmt::format("--{} must be a probability in [0, 1] (got {})", what, p)};
}

}  // namespace

void add_backend_options(CLI::App* run, BackendOptions& o) {
  run->add_option("--backend", o.backend, "sim (default) | x80: drive real (or emulated) X80s in real time")
      ->check(CLI::IsMember({"sim", "x80"}));
  run->add_option("--robot", o.robots,
                  "NAME=HOST:PORT (UDP) or NAME=/dev/DEVICE (serial): where the scenario's robot NAME is (repeatable)");
  run->add_option("--link-timeout", o.link_timeout_s, "stop everything when a robot is silent this long [s]")
      ->check(CLI::Range(0.05, 60.0));
  run->add_option("--ready-timeout", o.ready_timeout_s, "how long to wait for every robot to report at start [s]")
      ->check(CLI::Range(0.1, 600.0));
  run->add_option("--sonar-filter", o.sonar_filter, "low-pass smoothing factor of the sonars, (0, 1]; 1: none")
      ->check(CLI::Range(1e-6, 1.0));
  run->add_option("--ir-filter", o.infrared_filter, "low-pass smoothing factor of the infrared sensors, (0, 1]")
      ->check(CLI::Range(1e-6, 1.0));
}

std::unique_ptr<sim::Plant> make_plant(const scenario::Scenario& scn, const BackendOptions& o) {
  if (o.backend == "sim") {
    if (!o.robots.empty()) throw UsageError{"--robot maps robots to X80s: it needs --backend x80"};
    return nullptr;
  }
  std::vector<hardware::PlantRobot> robots;
  for (const scenario::RobotSpec& r : scn.robots) robots.push_back({r.name, {}, r.pose});
  std::vector<bool> mapped(robots.size(), false);
  for (const std::string& m : o.robots) {
    const std::size_t eq = m.find('=');
    if (eq == std::string::npos) throw UsageError{fmt::format("--robot {}: want NAME=HOST:PORT or NAME=/dev/...", m)};
    const std::string name = m.substr(0, eq);
    const auto it = std::find_if(robots.begin(), robots.end(), [&](const auto& r) { return r.name == name; });
    if (it == robots.end()) throw UsageError{fmt::format("--robot {}: the scenario has no robot '{}'", m, name)};
    const auto i = static_cast<std::size_t>(it - robots.begin());
    if (mapped[i]) throw UsageError{fmt::format("--robot {}: robot '{}' is mapped twice", m, name)};
    std::string why;
    const auto address = hardware::parse_link_address(m.substr(eq + 1), &why);
    if (!address) throw UsageError{fmt::format("--robot {}: {}", m, why)};
    it->address = *address;
    mapped[i] = true;
  }
  std::string missing;
  for (std::size_t i = 0; i < robots.size(); ++i)
    if (!mapped[i]) missing += (missing.empty() ? "" : ", ") + robots[i].name;
  if (!missing.empty()) throw UsageError{fmt::format("--backend x80: no --robot NAME=ADDRESS for {}", missing)};
  hardware::X80RobotOptions link;
  link.link_timeout_s = o.link_timeout_s;
  link.sonar_filter = o.sonar_filter;
  link.infrared_filter = o.infrared_filter;
  return std::make_unique<hardware::X80Plant>(
      robots, link, std::chrono::milliseconds(static_cast<long>(o.ready_timeout_s * 1000.0)));
}

CLI::App* add_emulator_command(CLI::App& app, EmulatorOptions& o) {
  auto* cmd = app.add_subcommand("x80-emulator", "answer like Dr Robot X80s on the network, from the simulator");
  cmd->add_option("--listen", o.listen, "HOST:PORT of the first robot; the next ones on the ports after it (port 0: any free)");
  cmd->add_option("--scenario", o.scenario, "play the robots of this scenario, in its world (default: one robot on an open floor)");
  cmd->add_option("--robot", o.robots, "play only this robot of the scenario (repeatable)");
  cmd->add_option("--loss", o.faults.loss, "probability a datagram is lost, each way");
  cmd->add_option("--corrupt", o.faults.corrupt, "probability a datagram has a bit flipped");
  cmd->add_option("--duplicate", o.faults.duplicate, "probability a datagram arrives twice");
  cmd->add_option("--reorder", o.faults.reorder, "probability a datagram is held back behind later ones");
  cmd->add_option("--delay", o.faults.delay_s, "every datagram this late [s]")->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--fault-seed", o.faults.seed, "seed of the faults");
  cmd->add_option("--watchdog", o.watchdog_s, "the board stops the motors after this long without a frame [s]")
      ->check(CLI::Range(0.01, 60.0));
  cmd->add_option("--feedback-hz", o.feedback_hz, "how often each requested stream is sent [Hz]")
      ->check(CLI::Range(1.0, 1000.0));
  cmd->add_flag("--quiet", o.quiet, "print only the ports");
  return cmd;
}

int emulator_command(const EmulatorOptions& o) {
  check_probability(o.faults.loss, "loss");
  check_probability(o.faults.corrupt, "corrupt");
  check_probability(o.faults.duplicate, "duplicate");
  check_probability(o.faults.reorder, "reorder");
  // HOST:0 asks for any free port, which a robot's address never has.
  const bool any_port = o.listen.ends_with(":0");
  std::string why;
  const auto at = hardware::parse_link_address(any_port ? o.listen.substr(0, o.listen.size() - 2) : o.listen, &why);
  if (!at || at->kind != hardware::LinkAddress::Kind::udp) {
    throw UsageError{fmt::format("--listen {}: {}", o.listen, at ? "want HOST:PORT, not a device" : why)};
  }
  hardware::EmulatorConfig config;
  config.host = at->host;
  config.port = any_port ? 0 : at->port;
  config.faults = o.faults;
  config.board.watchdog_s = o.watchdog_s;
  config.board.feedback_period_s = 1.0 / o.feedback_hz;
  if (o.scenario) {
    const auto file = scenario::resolve(*o.scenario);
    if (!file) throw UsageError{fmt::format("--scenario {}: no such file, nor a bundled scenario", *o.scenario)};
    const scenario::Scenario scn = scenario::load(*file);
    config.world = std::make_shared<const world::World>(scn.make_world());
    for (const std::string& name : o.robots) {
      const bool known = std::any_of(scn.robots.begin(), scn.robots.end(), [&](const auto& r) { return r.name == name; });
      if (!known) throw UsageError{fmt::format("--robot {}: the scenario has no robot of that name", name)};
    }
    for (const scenario::RobotSpec& r : scn.robots) {
      if (o.robots.empty() || std::find(o.robots.begin(), o.robots.end(), r.name) != o.robots.end())
        config.robots.push_back({r.name, r.pose});
    }
  } else {
    if (!o.robots.empty()) throw UsageError{"--robot picks robots of a --scenario"};
    config.world = std::make_shared<const world::World>(std::vector<geometry::Polygon>{},
                                                        std::vector<geometry::Circle>{}, std::nullopt, std::nullopt);
    config.robots.push_back({"x80", {{0.0, 0.0}, 0.0}});
  }
  StopOnSignal stop;
  hardware::Emulator emulator(std::move(config));
  for (std::size_t i = 0; i < emulator.robots(); ++i) {
    fmt::print("x80-emulator: {} on udp://{}:{}\n", emulator.name(i), at->host, emulator.port(i));
  }
  if (!o.quiet) fmt::print("x80-emulator: serving until Ctrl-C\n");
  std::fflush(stdout);
  emulator.serve(stop.flag());
  if (!o.quiet) {
    for (std::size_t i = 0; i < emulator.robots(); ++i) {
      const auto s = emulator.snapshot(i);
      fmt::print(
          "x80-emulator: {} frames {} ignored {} watchdog stops {} dropped bytes {} bad crc {} wheels {:.3f} {:.3f} "
          "pose {:.3f} {:.3f} {:.3f}\n",
          emulator.name(i), s.board.frames, s.board.ignored, s.board.watchdog_trips, s.link.dropped_bytes,
          s.link.bad_crc, s.wheels.left_mps, s.wheels.right_mps, s.pose.position.x, s.pose.position.y, s.pose.theta);
    }
  }
  return 0;
}

}  // namespace formation::app

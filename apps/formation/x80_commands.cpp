#include "formation/x80_commands.hpp"

#include <fmt/format.h>
#include <pthread.h>

#include <atomic>
#include <csignal>
#include <thread>

#include "formation/scenario/scenario.hpp"
#include "formation/usage_error.hpp"

namespace formation::app {

namespace {

// Blocks SIGINT and SIGTERM in every thread started after it, and sets the
// flag from a thread that waits for them: no handler, no global.
class StopOnSignal {
 public:
  StopOnSignal() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
    waiter_ = std::thread([this] {
      int sig = 0;
      sigwait(&set_, &sig);
      stop_ = true;
    });
  }
  ~StopOnSignal() {
    // Wake the waiter if no signal came (the work ended on its own).
    if (!stop_) pthread_kill(waiter_.native_handle(), SIGTERM);
    waiter_.join();
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  const std::atomic<bool>& flag() const { return stop_; }

 private:
  sigset_t set_{};
  sigset_t old_{};
  std::atomic<bool> stop_{false};
  std::thread waiter_;
};

void check_probability(double p, const char* what) {
  if (!(p >= 0.0 && p <= 1.0)) throw UsageError{fmt::format("--{} must be a probability in [0, 1] (got {})", what, p)};
}

}  // namespace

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
      fmt::print("x80-emulator: {} frames {} ignored {} watchdog stops {} dropped bytes {} bad crc {}\n",
                 emulator.name(i), s.board.frames, s.board.ignored, s.board.watchdog_trips, s.link.dropped_bytes,
                 s.link.bad_crc);
    }
  }
  return 0;
}

}  // namespace formation::app

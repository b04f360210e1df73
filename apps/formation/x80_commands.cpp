#include "formation/x80_commands.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>

#include "formation/geometry/angle.hpp"
#include "formation/hardware/x80_plant.hpp"
#include "formation/hardware/x80_robot.hpp"
#include "formation/scenario/scenario.hpp"
#include "formation/stop_on_signal.hpp"
#include "formation/usage_error.hpp"

namespace formation::app {

namespace {

// The address `text` given with `option` ("--robot a=HOST:PORT"); UsageError
// saying both when it is not one.
hardware::LinkAddress address_of(const std::string& text, const std::string& option) {
  try {
    return hardware::parse_link_address(text);
  } catch (const hardware::AddressError& e) {
    throw UsageError{fmt::format("{}: {}", option, e.what())};
  }
}

// The terminal in raw mode (no line buffering, no echo) while in scope.
class RawTerminal {
 public:
  explicit RawTerminal(int fd) : fd_(fd) {
    if (!::isatty(fd_) || ::tcgetattr(fd_, &saved_) != 0) return;
    termios raw = saved_;
    raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    active_ = ::tcsetattr(fd_, TCSANOW, &raw) == 0;
  }
  ~RawTerminal() {
    if (active_) ::tcsetattr(fd_, TCSANOW, &saved_);
  }
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;

 private:
  int fd_;
  termios saved_{};
  bool active_ = false;
};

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

namespace {

// The scenario's robots with the addresses --robot gives them, every one
// mapped once. Throws UsageError otherwise.
std::vector<hardware::PlantRobot> mapped_robots(const scenario::Scenario& scn, const BackendOptions& o) {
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
    const hardware::LinkAddress address = address_of(m.substr(eq + 1), "--robot " + m);
    // One robot a link: a second host on one X80 would fight the first
    // for it (and the emulator answers only one).
    for (std::size_t j = 0; j < robots.size(); ++j) {
      if (mapped[j] && hardware::to_string(robots[j].address) == hardware::to_string(address))
        throw UsageError{
            fmt::format("--robot {}: robot '{}' is already at {}", m, robots[j].name, hardware::to_string(address))};
    }
    it->address = address;
    mapped[i] = true;
  }
  std::string missing;
  for (std::size_t i = 0; i < robots.size(); ++i)
    if (!mapped[i]) missing += (missing.empty() ? "" : ", ") + robots[i].name;
  if (!missing.empty()) throw UsageError{fmt::format("--backend x80: no --robot NAME=ADDRESS for {}", missing)};
  return robots;
}

}  // namespace

std::vector<std::string> robot_addresses(const scenario::Scenario& scn, const BackendOptions& o) {
  std::vector<std::string> out;
  if (o.backend == "sim") return out;
  for (const hardware::PlantRobot& r : mapped_robots(scn, o)) out.push_back(hardware::to_string(r.address));
  return out;
}

std::unique_ptr<plant::Plant> make_plant(const scenario::Scenario& scn, const BackendOptions& o,
                                         StopOnSignal* interrupt) {
  if (o.backend == "sim") {
    if (!o.robots.empty()) throw UsageError{"--robot maps robots to X80s: it needs --backend x80"};
    return nullptr;
  }
  const std::vector<hardware::PlantRobot> robots = mapped_robots(scn, o);
  hardware::X80RobotOptions link;
  link.link_timeout_s = o.link_timeout_s;
  link.sonar_filter = o.sonar_filter;
  link.infrared_filter = o.infrared_filter;
  auto plant = std::make_unique<hardware::X80Plant>(
      robots, link, std::chrono::milliseconds(static_cast<long>(o.ready_timeout_s * 1000.0)),
      interrupt ? &interrupt->flag() : nullptr);
  if (interrupt) interrupt->on_force(plant->emergency_stop());
  return plant;
}

CLI::App* add_teleop_command(CLI::App& app, TeleopCliOptions& o) {
  auto* cmd = app.add_subcommand("teleop", "drive an X80 by joystick (hold the dead-man button) or keyboard");
  cmd->add_option("--robot", o.robot, "NAME=HOST:PORT, HOST:PORT or /dev/DEVICE of the robot")->required();
  cmd->add_option("--joystick", o.joystick,
                  "a Linux joystick device, /dev/input/js0 (default: the keyboard: w a s d, space, q)");
  cmd->add_option("--deadman", o.teleop.deadman_button, "the joystick button to hold for the robot to move")
      ->check(CLI::Range(0, 255));
  cmd->add_option("--speed-axis", o.teleop.speed_axis, "joystick axis of the speed (forward reads negative)")
      ->check(CLI::Range(0, 255));
  cmd->add_option("--turn-axis", o.teleop.turn_axis, "joystick axis of the turn")->check(CLI::Range(0, 255));
  cmd->add_option("--max-speed", o.teleop.max_speed_mps, "speed at full stick [m/s]")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--max-turn", o.teleop.max_turn_radps, "turn rate at full stick [rad/s]")
      ->check(CLI::Range(0.0, 6.0));
  cmd->add_option("--key-timeout", o.teleop.key_timeout_s, "keyboard: stop this long after the last key [s]")
      ->check(CLI::Range(0.05, 10.0));
  cmd->add_option("--rate", o.rate_hz, "commands per second")->check(CLI::Range(1.0, 100.0));
  cmd->add_option("--ready-timeout", o.ready_timeout_s, "how long to wait for the robot to report [s]")
      ->check(CLI::Range(0.1, 600.0));
  cmd->add_option("--input-timeout", o.input_timeout_s,
                  "joystick input silent this long stops the robot [s] (default: 0.5 for a FIFO or file, off for a "
                  "joystick device)")
      ->check(CLI::Range(0.05, 3600.0));
  cmd->add_flag("--quiet", o.quiet, "print only errors");
  return cmd;
}

int teleop_command(const TeleopCliOptions& o) {
  const std::size_t eq = o.robot.find('=');
  const std::string text = eq == std::string::npos ? o.robot : o.robot.substr(eq + 1);
  const hardware::LinkAddress address = address_of(text, "--robot " + o.robot);

  // The input first: a joystick FIFO's open waits for its writer.
  hardware::FileDescriptor input;
  double input_timeout_s = 0.0;  // 0: none
  if (o.joystick) {
    input = hardware::FileDescriptor(::open(o.joystick->c_str(), O_RDONLY | O_CLOEXEC));
    if (!input.valid())
      throw UsageError{fmt::format("--joystick {}: cannot open: {}", *o.joystick, std::strerror(errno))};
    struct stat st {};
    if (::fstat(input.get(), &st) != 0 || S_ISDIR(st.st_mode))
      throw UsageError{fmt::format("--joystick {}: not a joystick device, a FIFO or a file", *o.joystick)};
    input_timeout_s = o.input_timeout_s.value_or(S_ISCHR(st.st_mode) ? 0.0 : 0.5);
    ::fcntl(input.get(), F_SETFL, ::fcntl(input.get(), F_GETFL) | O_NONBLOCK);
  }
  const int in_fd = o.joystick ? input.get() : STDIN_FILENO;
  const RawTerminal raw(STDIN_FILENO);
  StopOnSignal stop;

  hardware::X80Robot robot(hardware::open_link(address), {{0.0, 0.0}, 0.0});
  stop.on_force([link = robot.shared_link()] { hardware::send_stop(*link); });
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  robot.start();
  while (!robot.ready() && seconds() < o.ready_timeout_s && !stop.flag()) robot.poll(std::chrono::milliseconds(20));
  if (stop.flag()) {
    robot.stop();
    if (!o.quiet) fmt::print("teleop: interrupted before {} reported; robot stopped\n", robot.describe());
    return 130;
  }
  if (!robot.ready())
    throw hardware::LinkError(fmt::format("no feedback within {} s from {}", o.ready_timeout_s, robot.describe()));
  if (!o.quiet) {
    fmt::print("teleop: {} ready; {}\n", robot.describe(),
               o.joystick ? fmt::format("hold button {} to move", o.teleop.deadman_button)
                          : std::string("w a s d to move, space to stop, q to quit"));
    std::fflush(stdout);
  }

  hardware::JoystickTeleop joystick(o.teleop);
  hardware::KeyboardTeleop keyboard(o.teleop);
  hardware::JoystickStream events;
  const double period = 1.0 / o.rate_hz;
  double next_tick = seconds();
  double next_status = seconds() + 1.0;
  double last_input = seconds();
  bool ended = false;
  bool silent = false;
  std::string why_ended = "stopped";
  auto stop_robot = [&](const std::string& context) {
    const std::array<hardware::X80Robot*, 1> robots{&robot};
    const std::array<std::string, 1> names{robot.describe()};
    const std::string unconfirmed = hardware::stop_and_confirm(robots, names);
    if (!unconfirmed.empty()) throw hardware::LinkError(context + "; " + unconfirmed);
  };
  while (!stop.flag() && !ended) {
    const double wait = std::max(0.0, next_tick - seconds());
    pollfd p{in_fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(wait * 1000.0));
    if (ready > 0) {
      std::array<std::uint8_t, 256> buf{};
      const ssize_t n = ::read(in_fd, buf.data(), buf.size());
      if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
        // The device went away or the FIFO's writer closed: input stopped.
        ended = true;
        why_ended = "input ended";
      }
      if (n > 0) last_input = seconds();
      const std::span<const std::uint8_t> got(buf.data(), n > 0 ? static_cast<std::size_t>(n) : 0);
      if (o.joystick) {
        events.push(got);
        while (const auto e = events.next()) {
          // Whatever came before an event that is out of step is forgotten:
          // the dead-man must be pressed again.
          if (events.out_of_step()) joystick.release();
          joystick.feed(*e);
        }
        if (events.out_of_step()) joystick.release();
        if (silent) silent = false;
      } else {
        for (const std::uint8_t byte : got) {
          if (byte == 'q') {
            ended = true;
            why_ended = "quit";
          } else {
            keyboard.key(static_cast<char>(byte), seconds());
          }
        }
      }
    }
    if (o.joystick && input_timeout_s > 0.0 && !silent && seconds() - last_input > input_timeout_s) {
      // Open but silent: a writer that hangs must not leave the robot moving.
      joystick.release();
      silent = true;
      if (!o.quiet)
        fmt::print("teleop: no joystick input for {:g} s; robot stopped until the dead-man is pressed again\n",
                   input_timeout_s);
    }
    if (seconds() < next_tick) continue;
    next_tick += period;
    if (next_tick < seconds()) next_tick = seconds() + period;
    const robot::Twist cmd = ended ? robot::Twist{} : o.joystick ? joystick.command() : keyboard.command(seconds());
    robot.drive(cmd.v, cmd.omega);
    robot.poll(std::chrono::milliseconds(0));
    if (robot.lost() || robot.fault()) {
      const std::string what = robot.fault() ? "implausible feedback: " + *robot.fault()
                                             : fmt::format("no feedback for {:.2f} s on the {} stream",
                                                           robot.silence_s(), robot.stalest_stream());
      stop_robot(robot.describe() + ": " + what);
      throw hardware::LinkError(fmt::format("{}: {}; robot stopped", robot.describe(), what));
    }
    if (!o.quiet && seconds() >= next_status) {
      const auto& pose = robot.pose();
      fmt::print("teleop: v {:+.2f} m/s omega {:+.2f} rad/s{} odometry ({:.2f}, {:.2f}, {:.0f} deg)\n", cmd.v,
                 cmd.omega, o.joystick && !joystick.deadman() ? " (dead-man released)" : "", pose.position.x,
                 pose.position.y, geometry::rad_to_deg(pose.theta));
      std::fflush(stdout);
      next_status += 1.0;
    }
  }
  stop_robot(robot.describe());
  if (!o.quiet) fmt::print("teleop: {}; robot stopped\n", stop.flag() ? "interrupted" : why_ended);
  return stop.flag() ? 130 : 0;
}

CLI::App* add_emulator_command(CLI::App& app, EmulatorOptions& o) {
  auto* cmd = app.add_subcommand("x80-emulator", "answer like Dr Robot X80s on the network, from the simulator");
  cmd->add_option("--listen", o.listen,
                  "HOST:PORT of the first robot; the next ones on the ports after it (port 0: any free)");
  cmd->add_option("--scenario", o.scenario,
                  "play the robots of this scenario, in its world (default: one robot on an open floor)");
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
  cmd->add_option("--peer-timeout", o.peer_timeout_s,
                  "each robot answers the first host that sends it a frame, until that host is silent this long [s]")
      ->check(CLI::Range(0.01, 3600.0));
  cmd->add_option("--report-every", o.report_every_s,
                  "print each robot's state (frames, wheels, pose) this often as well as at the end [s]")
      ->check(CLI::Range(0.01, 3600.0));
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
  const auto at = address_of(any_port ? o.listen.substr(0, o.listen.size() - 2) : o.listen, "--listen " + o.listen);
  if (at.kind != hardware::LinkAddress::Kind::udp) {
    throw UsageError{fmt::format("--listen {}: want HOST:PORT, not a device", o.listen)};
  }
  emulator::EmulatorConfig config;
  config.host = at.host;
  config.port = any_port ? 0 : at.port;
  config.faults = o.faults;
  config.board.watchdog_s = o.watchdog_s;
  config.board.feedback_period_s = 1.0 / o.feedback_hz;
  config.peer_timeout_s = o.peer_timeout_s;
  if (!hardware::is_loopback(at.host)) {
    fmt::print(stderr,
               "x80-emulator: warning: listening on {}, not on loopback: other machines can reach the emulated "
               "robots (each answers only the first host that talks to it)\n",
               at.host);
  }
  if (o.scenario) {
    const auto file = scenario::resolve(*o.scenario);
    if (!file) throw UsageError{fmt::format("--scenario {}: no such file, nor a bundled scenario", *o.scenario)};
    const scenario::Scenario scn = scenario::load(*file);
    config.world = std::make_shared<const world::World>(scn.make_world());
    for (const std::string& name : o.robots) {
      const bool known =
          std::any_of(scn.robots.begin(), scn.robots.end(), [&](const auto& r) { return r.name == name; });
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
  emulator::Emulator emulator(std::move(config));
  for (std::size_t i = 0; i < emulator.robots(); ++i) {
    fmt::print("x80-emulator: {} on udp://{}:{}\n", emulator.name(i), at.host, emulator.port(i));
  }
  if (!o.quiet) fmt::print("x80-emulator: serving until Ctrl-C\n");
  std::fflush(stdout);
  auto report = [&emulator] {
    for (std::size_t i = 0; i < emulator.robots(); ++i) {
      const auto s = emulator.snapshot(i);
      fmt::print(
          "x80-emulator: {} frames {} ignored {} watchdog stops {} dropped bytes {} bad crc {} foreign {} wheels "
          "{:.3f} {:.3f} pose {:.3f} {:.3f} {:.3f}\n",
          emulator.name(i), s.board.frames, s.board.ignored, s.board.watchdog_trips, s.link.dropped_bytes,
          // + 0.0: a wheel stopped from reverse reads 0.000, not -0.000.
          s.link.bad_crc, s.foreign, s.wheels.left_mps + 0.0, s.wheels.right_mps + 0.0, s.pose.position.x,
          s.pose.position.y, s.pose.theta);
    }
    std::fflush(stdout);
  };
  emulator.serve(stop.flag(), o.report_every_s, report);
  if (!o.quiet) report();
  return 0;
}

}  // namespace formation::app

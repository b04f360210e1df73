#pragma once

// The commands that talk to X80s: the emulator (and, to come, the hardware
// backend and teleoperation). Wiring only: the hardware layer does the work.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "formation/emulator/x80_emulator.hpp"
#include "formation/hardware/teleop.hpp"
#include "formation/plant/plant.hpp"
#include "formation/scenario/scenario.hpp"

namespace formation::app {

struct EmulatorOptions {
  std::string listen = "127.0.0.1:10001";
  std::optional<std::string> scenario;
  std::vector<std::string> robots;  // names; empty: all of the scenario's
  emulator::FaultOptions faults;
  double watchdog_s = 1.0;
  double feedback_hz = 20.0;
  double peer_timeout_s = 1.0;
  double report_every_s = 0.0;  // 0: only at the end
  bool quiet = false;
};

/// How `run` reaches its robots: simulated (the default) or X80s.
struct BackendOptions {
  std::string backend = "sim";
  std::vector<std::string> robots;  // NAME=HOST:PORT or NAME=/dev/...
  double link_timeout_s = 0.5;
  double ready_timeout_s = 5.0;
  double sonar_filter = 1.0;
  double infrared_filter = 1.0;
};

/// Adds --backend, --robot and the link's options to `run`.
void add_backend_options(CLI::App* run, BackendOptions& options);
class StopOnSignal;
/// The X80s a run drives (connected, set up, reporting), or null for the
/// simulator. Throws UsageError for a bad mapping, AddressError for an
/// address that cannot be a robot's, LinkError for a link, and
/// hardware::Interrupted when `interrupt` goes off while it waits; a second
/// signal then stops every robot from the signal's thread.
std::unique_ptr<plant::Plant> make_plant(const scenario::Scenario& scn, const BackendOptions& options,
                                         StopOnSignal* interrupt);
/// Where each of the scenario's robots is reached, by robot id
/// ("HOST:PORT" for UDP, the device for serial), for metrics.json; empty for
/// the simulator. Throws UsageError for a bad mapping.
std::vector<std::string> robot_addresses(const scenario::Scenario& scn, const BackendOptions& options);

struct TeleopCliOptions {
  std::string robot;                    // NAME=ADDRESS or ADDRESS
  std::optional<std::string> joystick;  // a /dev/input/js* device (or a FIFO); else the keyboard
  hardware::TeleopOptions teleop;
  double rate_hz = 10.0;
  double ready_timeout_s = 5.0;
  /// Joystick input silent this long stops the robot [s]; unset: 0.5 s
  /// for a FIFO, a pipe or a file, never for a joystick device (which
  /// sends nothing while the stick rests and reports being unplugged).
  std::optional<double> input_timeout_s;
  bool quiet = false;
};

/// Adds `teleop` and its options to the app.
CLI::App* add_teleop_command(CLI::App& app, TeleopCliOptions& options);
/// Drives the robot by hand until Ctrl-C, q, or the input ends; the robot
/// stops whenever the dead-man is released, the input goes out of step or
/// falls silent. 0 then; 3 when the link fails or the robot does not
/// report standing still.
int teleop_command(const TeleopCliOptions& options);

/// Adds `x80-emulator` and its options to the app.
CLI::App* add_emulator_command(CLI::App& app, EmulatorOptions& options);
/// Serves until SIGINT or SIGTERM; 0 then. Throws on bad input.
int emulator_command(const EmulatorOptions& options);

}  // namespace formation::app

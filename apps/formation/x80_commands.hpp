#pragma once

// The commands that talk to X80s: the emulator (and, to come, the hardware
// backend and teleoperation). Wiring only: the hardware layer does the work.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "formation/hardware/x80_emulator.hpp"

namespace formation::app {

struct EmulatorOptions {
  std::string listen = "127.0.0.1:10001";
  std::optional<std::string> scenario;
  std::vector<std::string> robots;  // names; empty: all of the scenario's
  hardware::FaultOptions faults;
  double watchdog_s = 1.0;
  double feedback_hz = 20.0;
  bool quiet = false;
};

/// Adds `x80-emulator` and its options to the app.
CLI::App* add_emulator_command(CLI::App& app, EmulatorOptions& options);
/// Serves until SIGINT or SIGTERM; 0 then. Throws on bad input.
int emulator_command(const EmulatorOptions& options);

}  // namespace formation::app

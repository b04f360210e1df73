#pragma once

#include <string>

#include "formation/sim/recording.hpp"

namespace formation::io {

/// Reads a trajectory.csv (as TrajectoryWriter writes it) into rec's frames;
/// lines starting with '#' before the header (the run id) are skipped.
/// rec.robots must already list the run's robots (from its scenario); rows
/// must hold every robot at every time, sorted by time then robot.
/// Returns an error message "PATH:LINE: ..." on failure, empty on success.
std::string read_trajectory(const std::string& path, sim::Recording& rec);

}  // namespace formation::io

#pragma once

#include <string>

#include "formation/io/file_error.hpp"
#include "formation/sim/recording.hpp"

namespace formation::io {

/// Reads a trajectory.csv (as TrajectoryWriter writes it) into rec's frames;
/// lines starting with '#' before the header (the run id) are skipped.
/// rec.robots must already list the run's robots (from its scenario); rows
/// must hold every robot at every time, sorted by time then robot.
/// Throws FileError "PATH:LINE: ..." when the file cannot be read or is not
/// such a trajectory.
void read_trajectory(const std::string& path, sim::Recording& rec);

}  // namespace formation::io

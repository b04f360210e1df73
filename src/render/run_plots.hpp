#pragma once

// The standard plots of a run (speed, turn rate, distance to goal,
// clearance, separation over time), drawn by the chart engine from the
// recording. Private to the library.

#include <array>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "formation/io/file_error.hpp"
#include "formation/sim/recording.hpp"
#include "formation/world/world.hpp"
#include "render/chart.hpp"

namespace formation::render {

/// Clearance is measured up to this distance [m] and plotted capped there:
/// beyond the X80's longest range (2.55 m sonar) no controller sees the obstacle anyway.
inline constexpr double kClearanceCapM = 3.0;

/// The standard plots of a run, each with its key, in this order:
/// "speed" (twist.v [m/s]) and "turn_rate" (twist.omega [rad/s]) per robot
/// over time, the twist of a frame drawn at the frame's time (the last
/// frame, which starts no step, is left out); "distance_to_goal" (centre to
/// goal [m]) per robot with a goal, when any has one; "clearance" (to the
/// nearest obstacle or wall [m], capped at kClearanceCapM) per robot, when
/// the world has any geometry; "min_separation" (centre distance minus
/// both radii, the minimum over all pairs [m]) for two or more robots.
std::vector<std::pair<std::string, Plot>> standard_plots(const world::World& world, const sim::Recording& rec);

/// Every key standard_plots() may give: what a run into a used directory
/// removes from its plots/ (a run with fewer robots writes fewer).
inline constexpr std::array<std::string_view, 5> kStandardPlotKeys = {"speed", "turn_rate", "distance_to_goal",
                                                                      "clearance", "min_separation"};

/// Writes every standard plot as DIR/<key>.png and DIR/<key>.svg, creating
/// DIR and its parents; throws io::FileError naming the path that failed.
/// Builds one plot at a time, so a long run's plots are never all in memory
/// at once.
void write_standard_plots(const world::World& world, const sim::Recording& rec, const std::string& dir);

}  // namespace formation::render

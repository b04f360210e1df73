#pragma once

#include <cstddef>
#include <string>

#include "formation/io/file_error.hpp"
#include "formation/sim/recording.hpp"
#include "formation/world/world.hpp"

namespace formation::render {

/// How a replay is written.
struct ReplayOptions {
  /// Largest file size [bytes]; frames are decimated (and, for big swarms,
  /// beams dropped) until the page fits. The player itself takes about 40 kB.
  std::size_t max_bytes = 2'000'000;
  /// Shown in the page's title and corner, e.g. the scenario name; may be empty.
  std::string title;
};

/// Robots beyond this count get no beams layer (their sensor readings would
/// crowd out the frames).
inline constexpr std::size_t kReplayMaxBeamRobots = 2000;

/// Writes a self-contained interactive replay of the recording to path: one
/// HTML file with the player and the data inline, no external resources.
/// Poses and twists are fixed point (1 mm, 1e-4 rad, 1 mm/s, 1e-3 rad/s),
/// sensor beams are the readings the controllers got, one byte per sensor
/// and frame as recorded (cast again noise-free against the world and the
/// other robots for a recording read back from trajectory.csv, which holds
/// none). Frames are kept evenly (always the first and the last) so the
/// file stays under opt.max_bytes; the page says what was left out. Throws
/// io::FileError naming the path when it cannot be written or even two
/// frames do not fit in max_bytes, std::invalid_argument for a recording
/// whose arrays disagree.
void write_replay(const world::World& world, const sim::Recording& rec, const std::string& path,
                  const ReplayOptions& opt = {});

}  // namespace formation::render

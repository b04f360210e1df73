#pragma once

#include <cstddef>
#include <string>

#include "formation/render/final_image.hpp"
#include "formation/sim/recording.hpp"
#include "formation/world/world.hpp"

namespace formation::render {

/// How a scene is made from one frame of a recording.
struct SceneOptions {
  /// Compute the sensor beams of every robot at the frame (noise-free).
  bool beams = false;
  /// Trails start this long before the frame [s]; infinity: from the start.
  double trail_window_s = 1e300;
  /// Each trail keeps at most this many poses, evenly thinned.
  std::size_t max_trail_points = 4000;
};

/// The scene at frame `frame` of a recording: every robot's trail up to
/// it, its pose there, the distinct goals, leader-to-follower links and,
/// when asked, the beams its sensors read in that frame.
Scene scene_at(const world::World& world, const sim::Recording& rec, std::size_t frame, const std::string& title,
               const SceneOptions& opt = {});

}  // namespace formation::render

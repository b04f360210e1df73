#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "formation/geometry/pose2.hpp"
#include "formation/geometry/vec2.hpp"
#include "formation/io/file_error.hpp"
#include "formation/sim/role.hpp"
#include "formation/world/world.hpp"

namespace formation::render {

/// One robot's run as drawn: its trail and, at the trail's end, its footprint.
struct RobotTrack {
  /// Robot name, as in the scenario.
  std::string name;
  /// A leader is drawn red, a follower blue; robots of any other role
  /// (navigators, swarm members) take the colours of a small palette in
  /// scene order.
  sim::Role role = sim::Role::navigator;
  /// Footprint radius [m]; > 0.
  double radius_m = 0.0;
  /// The trail in time order, world frame [m, rad]; the last is the final pose.
  /// A track with no poses is not drawn; non-finite poses are skipped.
  std::vector<geometry::Pose2> poses;
};

/// A goal as drawn: a diamond at the position and a circle of the tolerance.
struct GoalMark {
  /// Goal position, world frame [m].
  geometry::Vec2 position;
  /// Arrival tolerance [m]; >= 0 (0 draws no circle).
  double tolerance_m = 0.0;
};

/// One sensor ray as drawn: from the sensor to where it read, world frame.
struct Beam {
  geometry::Vec2 from;    ///< the sensor [m]
  geometry::Vec2 to;      ///< the reading's end: the hit, or the max range [m]
  bool hit = false;       ///< whether something was within range (drawn as a hit point)
  std::size_t robot = 0;  ///< index into Scene::robots, for its colour
  double fov_rad = 0.0;   ///< the sensor's opening angle: drawn as a wedge when > 0
};

/// Everything a picture of a finished run shows, as plain data, so it can be
/// filled from a live simulation or from recorded files alike.
struct Scene {
  /// The static world; not owned, must be non-null and outlive the call.
  const world::World* world = nullptr;
  /// The robots, in id order.
  std::vector<RobotTrack> robots;
  /// Distinct goals; the caller removes duplicates (a shared goal is drawn once).
  std::vector<GoalMark> goals;
  /// Time stamp printed on the picture [s].
  double time_s = 0.0;
  /// Printed in the top-left corner, e.g. the scenario name; may be empty.
  std::string title;
  /// Sensor rays of the robots' last poses (drawn with the beams layer).
  std::vector<Beam> beams;
  /// Formation links as pairs of indices into robots (leader, follower).
  std::vector<std::pair<std::size_t, std::size_t>> links;
};

/// Which parts of a scene are drawn.
struct Layers {
  bool trails = true;
  bool beams = false;
  bool links = true;
  bool goals = true;
  bool scale_bar = true;
  bool caption = true;  ///< title and time stamp
};

/// The file formats a scene can be written in, all from the same drawing code.
enum class ImageFormat { png, svg, pdf };

/// The format a file name's extension names (.png, .svg, .pdf), if any.
std::optional<ImageFormat> format_from_extension(const std::string& path);

/// Picture size and framing.
struct ImageOptions {
  /// Largest image width [px]; in [1, 32767].
  int width_px = 1000;
  /// Largest image height [px]; in [1, 32767].
  int max_height_px = 1000;
  /// Free space around the view box [m]; >= 0.
  double margin_m = 0.5;
  /// What to draw.
  Layers layers;
  /// Show this box of the world instead of the automatic view box.
  std::optional<geometry::Rect> view_box;
};

/// An image in memory: 32-bit pixels as cairo's CAIRO_FORMAT_RGB24 lays them
/// out (native-endian 0xXXRRGGBB, rows of stride bytes, top row first).
struct PixelBuffer {
  int width = 0;
  int height = 0;
  int stride = 0;
  std::vector<unsigned char> data;
};

/// Height of the band above the world that holds the title, time stamp and
/// scale bar [px]; 0 when neither the caption nor the scale bar is drawn.
/// The world is drawn below it, in the rest of max_height_px.
int header_height_px(const ImageOptions& opt);

/// Writes the scene in the given format; throws io::FileError naming the
/// path when it cannot be written, std::invalid_argument for options out of
/// range (a size of 0 pixels). SVG and PDF are vector pictures with one
/// point per pixel of the PNG.
void write_image(const Scene& scene, const std::string& path, ImageFormat format, const ImageOptions& opt = {});

/// Draws the scene into memory (for video frames); throws
/// std::invalid_argument for options out of range, std::runtime_error when
/// cairo fails (out of memory).
void draw_pixels(const Scene& scene, const ImageOptions& opt, PixelBuffer& out);

/// Writes the scene as a PNG at path, as write_image does.
/// The view box is the world's bounds if it has any, else the box around all
/// obstacles, goals and trails, grown by margin_m; it is scaled to fit
/// width_px and max_height_px with its aspect ratio kept, and that is the image size.
void write_png(const Scene& scene, const std::string& path, const ImageOptions& opt = {});

/// Where a world point [m] is drawn, in image pixel units from the image's
/// top-left corner, x right and y down: the point lies in pixel
/// (floor(x), floor(y)). Uses the same framing as write_png.
geometry::Vec2 world_to_pixel(const Scene& scene, const ImageOptions& opt, geometry::Vec2 world_point);

}  // namespace formation::render

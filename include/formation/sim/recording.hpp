#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "formation/geometry/pose2.hpp"
#include "formation/robot/kinematics.hpp"
#include "formation/robot/robot_model.hpp"
#include "formation/sim/simulation.hpp"

namespace formation::sim {

/// What stays the same about one robot over a run.
struct RobotInfo {
  std::string name;
  Role role = Role::navigator;
  robot::RobotModel model;
  std::optional<Goal> goal;
};

/// A range reading kept in a byte (quantise): 0-254 a hit at that many
/// 255ths of the sensor's max range; kNoHit nothing within range.
inline constexpr std::uint8_t kNoHit = 255;

/// The byte a reading is kept in: round(range / max_range * 255), at most
/// 254, for a hit; kNoHit for none (or a sensor of no range).
std::uint8_t quantise(const robot::RangeReading& r, double max_range_m);

/// The reading a byte stands for: its range to within max_range / 510, or
/// max_range / 255 in the last half step below max_range (read as 254).
robot::RangeReading dequantise(std::uint8_t q, double max_range_m);

/// A run as a sequence of frames, in memory: what pictures, plots, videos
/// and replays are drawn from, filled either from a live simulation
/// (Recorder) or from a run directory's trajectory.csv (io layer).
/// Frame f holds every robot's pose at times[f] and the twist carried out
/// over the step that starts there (zero in the last frame), frame-major:
/// pose of robot id in frame f is poses[f * robot_count() + id].
struct Recording {
  double dt_s = 0.1;
  std::vector<RobotInfo> robots;
  std::vector<double> times;  ///< [s], increasing
  std::vector<geometry::Pose2> poses;
  std::vector<robot::Twist> twists;
  /// The readings the controllers got in each frame (sensed at its poses;
  /// the last frame repeats the last ones got), quantised, frame-major,
  /// each robot's sensors in its model's order from reading_offsets[id].
  /// Empty when not recorded: a recording read back from trajectory.csv.
  std::vector<std::uint8_t> readings;
  /// Where each robot's sensors start in a frame's readings, and (last)
  /// how many a frame has; empty with no readings.
  std::vector<std::size_t> reading_offsets;

  std::size_t robot_count() const { return robots.size(); }
  std::size_t frame_count() const { return times.size(); }
  /// Every robot's pose in frame f.
  std::span<const geometry::Pose2> frame_poses(std::size_t f) const {
    return std::span<const geometry::Pose2>(poses).subspan(f * robots.size(), robots.size());
  }
  /// Every robot's twist in frame f.
  std::span<const robot::Twist> frame_twists(std::size_t f) const {
    return std::span<const robot::Twist>(twists).subspan(f * robots.size(), robots.size());
  }
  bool has_readings() const { return !readings.empty(); }
  /// Every robot's quantised readings in frame f. Precondition: has_readings().
  std::span<const std::uint8_t> frame_readings(std::size_t f) const {
    const std::size_t per_frame = reading_offsets.back();
    return std::span<const std::uint8_t>(readings).subspan(f * per_frame, per_frame);
  }
  /// The last frame at or before time t (the first for t before the start).
  std::size_t frame_at(double t) const;
};

/// Fills a Recording from a running simulation: construct before the first
/// step, call after_step() after every step and finish() at the end (which
/// adds the final state with a zero twist). It keeps the readings the
/// controllers got, as the simulation (or a real robot) gave them. It keeps every step until the
/// recording would pass max_entries poses (robots x frames), then drops
/// every other frame and keeps every second step from then on, and so on:
/// a long run ends with evenly spaced frames, however early it stops.
class Recorder {
 public:
  Recorder(const Simulation& sim, std::size_t max_entries = kMaxEntries);

  void after_step(const Simulation& sim);
  void finish(const Simulation& sim);

  const Recording& recording() const { return rec_; }
  Recording take() { return std::move(rec_); }

  /// The default bound on pose entries (robots x frames) kept in memory.
  static constexpr std::size_t kMaxEntries = 4'000'000;

 private:
  void add_frame(double t, const Simulation& sim, std::span<const geometry::Pose2> poses,
                 std::span<const robot::Twist> twists);
  void halve();

  Recording rec_;
  std::size_t max_entries_;
  std::int64_t keep_every_ = 1;
};

}  // namespace formation::sim

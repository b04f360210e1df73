#pragma once

// What a run or a `render` writes besides metrics.json and trajectory.csv:
// the same code for both, so `render` redraws exactly what `run` drew.

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "formation/io/file_error.hpp"
#include "formation/render/final_image.hpp"
#include "formation/run/progress.hpp"
#include "formation/scenario/scenario.hpp"
#include "formation/sim/recording.hpp"
#include "formation/world/world.hpp"

namespace formation::run {

struct OutputOptions {
  bool final_picture = true;          ///< final.<format>
  double snapshots_every_s = 0.0;     ///< snap-0010.0s.<format> every this many seconds; 0: none
  bool video = false;                 ///< run.mp4 through ffmpeg
  bool gif = false;                   ///< run.gif
  std::optional<double> video_speed;  ///< simulated seconds per video second; default: about 20 s of video
  bool plots = false;                 ///< plots/*.png and *.svg
  bool replay = false;                ///< replay.html
  render::ImageFormat format = render::ImageFormat::png;
  int width_px = 1000;
  int height_px = 1000;
  /// What every picture shows, as asked (--layers). nullopt: the defaults,
  /// everything but beams in final.*, beams too in snapshots, the GIF and
  /// the MP4 when there are at most kMostRobotsWithBeams robots.
  std::optional<render::Layers> layers;
  double from_s = 0.0;  ///< time window shown
  double to_s = std::numeric_limits<double>::infinity();
};

/// Above this many robots, snapshots and animations leave the beams out
/// unless --layers asks for them: the beams of a big swarm are a grey fog.
inline constexpr std::size_t kMostRobotsWithBeams = 200;

/// Writes the outputs asked for into dir; every file written is appended to
/// `written` and every remark (ffmpeg missing, say) to `notes`; long work
/// shows on `progress` when given. Throws io::FileError naming the file that
/// could not be written, std::invalid_argument for options that would
/// write absurdly many pictures (or an empty recording).
void write_outputs(const world::World& world, const sim::Recording& rec, const std::string& title,
                   const std::filesystem::path& dir, const OutputOptions& opt, std::vector<std::string>& written,
                   std::vector<std::string>& notes, Progress* progress = nullptr);

/// A run as its directory keeps it, read back to be drawn again.
struct FinishedRun {
  scenario::Scenario scenario;  ///< its scenario.yaml
  world::World world;
  sim::Recording recording;  ///< its robots, and its frames from trajectory.csv
};

/// Reads the complete run in dir (what `formation render` draws): its
/// scenario.yaml, and its trajectory.csv into a recording of the robots as
/// the run had them (names, roles, models, goals). Throws io::FileError
/// when dir holds no complete run, or one run's files mixed with
/// another's (io::check_one_complete_run), or a trajectory that cannot be
/// read; scenario::ScenarioError for a scenario that cannot.
FinishedRun read_run(const std::filesystem::path& dir);

/// Removes from dir what an earlier run wrote there, so that a run into a
/// used directory leaves none of the earlier run's files beside its own:
/// metrics.json first (the directory then claims no complete run), then
/// trajectory.csv and trajectory.csv.partial, final.*, the snapshots,
/// run.mp4, run.gif, replay.html, the standard plots in plots/ (and plots/
/// when that empties it), and the temporaries of all these and of
/// scenario.yaml that a killed run left (.tmp-XXXXXX-NAME). Nothing else:
/// not scenario.yaml (a run writes its own), no file of another name, no
/// directory by one of these names. Throws io::FileError naming what could
/// not be removed (after removing all it could).
void remove_earlier_run(const std::filesystem::path& dir);

}  // namespace formation::run

#include "formation/run/outputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <string_view>

#include "formation/render/replay.hpp"
#include "io/run_id.hpp"
#include "io/trajectory_reader.hpp"
#include "render/run_plots.hpp"
#include "render/scene_builder.hpp"
#include "render/video.hpp"

namespace formation::run {

namespace fs = std::filesystem;

namespace {

const char* extension(render::ImageFormat f) {
  return f == render::ImageFormat::png ? "png" : f == render::ImageFormat::svg ? "svg" : "pdf";
}

// The frames of the window [from, to]: first and last index.
std::pair<std::size_t, std::size_t> window(const sim::Recording& rec, const OutputOptions& opt) {
  const std::size_t last = rec.frame_at(opt.to_s);
  std::size_t first = rec.frame_at(opt.from_s);
  if (rec.times[first] < opt.from_s && first < last) ++first;
  return {std::min(first, last), last};
}

// The layers of final.*: as asked, or everything but the beams.
render::Layers final_layers(const OutputOptions& opt) { return opt.layers ? *opt.layers : render::Layers{}; }

// The layers of snapshots and animations: as asked, or with the beams too
// while there are few enough robots for them to be read.
render::Layers moving_layers(const OutputOptions& opt, const sim::Recording& rec) {
  if (opt.layers) return *opt.layers;
  render::Layers l;
  l.beams = rec.robot_count() <= kMostRobotsWithBeams;
  return l;
}

// Shows k of n pictures (frames, snapshots) drawn.
void show_pictures(Progress* progress, std::size_t k, std::size_t n) {
  if (progress == nullptr) return;
  progress->update([&] {
    return ProgressState{static_cast<double>(k), static_cast<double>(n), static_cast<std::int64_t>(k),
                         fmt::format("{}/{}", k, n)};
  });
}

render::ImageOptions image_options(const OutputOptions& opt, const render::Layers& layers) {
  render::ImageOptions io;
  io.width_px = opt.width_px;
  io.max_height_px = opt.height_px;
  io.layers = layers;
  return io;
}

void write_animation(const world::World& world, const sim::Recording& rec, const std::string& title,
                     const fs::path& dir, const OutputOptions& opt, std::vector<std::string>& written,
                     std::vector<std::string>& notes, Progress* progress) {
  const auto [first, last] = window(rec, opt);
  const double t0 = rec.times[first], t1 = rec.times[last];
  // By default the whole window plays in about 20 s, never slower than real time.
  const double speed = opt.video_speed ? *opt.video_speed : std::max(1.0, (t1 - t0) / 20.0);
  const render::Layers layers = moving_layers(opt, rec);
  render::SceneOptions so;
  so.beams = layers.beams;  // computed only when drawn
  so.trail_window_s = rec.robot_count() > 50 ? 10.0 : so.trail_window_s;
  std::optional<render::VideoEncoder> video;
  std::optional<render::GifEncoder> gif;
  const double video_fps = 25.0, gif_fps = 10.0;
  if (opt.video) {
    if (auto ffmpeg = render::find_ffmpeg()) {
      video.emplace(*ffmpeg, (dir / "run.mp4").string(), video_fps);
    } else {
      notes.push_back("no run.mp4: ffmpeg is not installed (Debian package ffmpeg)");
    }
  }
  if (opt.gif) gif.emplace((dir / "run.gif").string(), 1.0 / gif_fps);
  // One pass over video time; the GIF takes every frame that falls on its slower clock.
  const double fps = video ? video_fps : gif_fps;
  // Counted in double first: a tiny speed must be refused, not overflow the cast.
  constexpr double kMaxFrames = 1e5;
  const double frames_wanted = std::floor((t1 - t0) / speed * fps) + 1;
  if (!(frames_wanted <= kMaxFrames)) {
    throw std::invalid_argument(fmt::format("a video speed of {} gives {:.3g} frames; at most {:.0f} are allowed",
                                            speed, frames_wanted, kMaxFrames));
  }
  const auto n_frames = static_cast<std::size_t>(frames_wanted);
  if (progress)
    progress->stage(video ? (gif ? "drawing run.mp4 and run.gif" : "drawing run.mp4") : "drawing run.gif", "frames");
  double next_gif = t0;
  render::PixelBuffer pixels, small;
  for (std::size_t k = 0; k < n_frames; ++k) {
    const double t = std::min(t0 + static_cast<double>(k) * speed / fps, t1);
    const render::Scene scene = render::scene_at(world, rec, rec.frame_at(t), title, so);
    if (video) {
      render::draw_pixels(scene, image_options(opt, layers), pixels);
      video->add_frame(pixels);
    }
    if (gif && t + 1e-9 >= next_gif) {
      render::ImageOptions gopt = image_options(opt, layers);
      gopt.width_px = std::min(opt.width_px, 640);
      gopt.max_height_px = std::min(opt.height_px, 640);
      render::draw_pixels(scene, gopt, small);
      gif->add_frame(small);
      next_gif += speed / gif_fps;
    }
    show_pictures(progress, k + 1, n_frames);
  }
  if (video) {
    video->finish();
    written.push_back((dir / "run.mp4").string());
  }
  if (gif) {
    gif->finish();
    written.push_back((dir / "run.gif").string());
  }
}

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

// A snapshot's name as write_outputs gives it: snap-0010.0s.png.
bool is_snapshot(std::string_view name) {
  if (!name.starts_with("snap-") || name.size() < 10) return false;
  const std::string_view ext = name.substr(name.size() - 4);
  if (ext != ".png" && ext != ".svg" && ext != ".pdf") return false;
  const std::string_view time = name.substr(5, name.size() - 5 - 4);
  const std::size_t dot = time.find('.');
  return time.ends_with('s') && dot != std::string_view::npos && all_digits(time.substr(0, dot)) &&
         all_digits(time.substr(dot + 1, time.size() - dot - 2));
}

// The name of a file a run writes in its directory, but scenario.yaml.
bool is_run_output(std::string_view name) {
  static constexpr std::string_view kNames[] = {"metrics.json", "trajectory.csv", "trajectory.csv.partial",
                                                "final.png",    "final.svg",      "final.pdf",
                                                "run.mp4",      "run.gif",        "replay.html"};
  return std::find(std::begin(kNames), std::end(kNames), name) != std::end(kNames) || is_snapshot(name);
}

bool is_standard_plot(std::string_view name) {
  return std::any_of(render::kStandardPlotKeys.begin(), render::kStandardPlotKeys.end(), [&](std::string_view key) {
    return name.size() == key.size() + 4 && name.starts_with(key) && (name.ends_with(".png") || name.ends_with(".svg"));
  });
}

// What io::AtomicFile names a temporary of NAME: ".tmp-XXXXXX-NAME".
std::optional<std::string_view> temporary_of(std::string_view name) {
  constexpr std::size_t kTag = 6;
  if (!name.starts_with(".tmp-") || name.size() < 5 + kTag + 2 || name[5 + kTag] != '-') return std::nullopt;
  return name.substr(5 + kTag + 1);
}

// Removes the files (and symbolic links) in dir that `ours` names; never a
// directory. Appends what could not be removed to `failed`.
template <class Ours>
void remove_files(const fs::path& dir, Ours ours, std::string& failed) {
  std::error_code ec;
  std::vector<fs::path> doomed;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto temp = temporary_of(name);
    if (!ours(name) && !(temp && (ours(*temp) || *temp == "scenario.yaml"))) continue;
    std::error_code st_ec;
    const fs::file_status st = it->symlink_status(st_ec);
    if (!st_ec && (fs::is_regular_file(st) || fs::is_symlink(st))) doomed.push_back(it->path());
  }
  if (ec) failed = fmt::format("cannot list '{}': {}", dir.string(), ec.message());
  // metrics.json goes first: until the run writes its own, the directory
  // claims no complete run, whatever else is left if this stops midway.
  std::stable_partition(doomed.begin(), doomed.end(), [](const fs::path& p) { return p.filename() == "metrics.json"; });
  for (const fs::path& p : doomed) {
    if (!fs::remove(p, ec) && ec && failed.empty()) {
      failed = fmt::format("cannot remove '{}', left by an earlier run: {}", p.string(), ec.message());
    }
  }
}

}  // namespace

FinishedRun read_run(const fs::path& dir) {
  const fs::path scenario = dir / "scenario.yaml";
  std::error_code ec;
  if (!fs::is_regular_file(scenario, ec)) {
    throw io::FileError(fmt::format("'{}' is not a run directory (it has no scenario.yaml)", dir.string()));
  }
  // One run's files, all written: never a picture of a run cut short, nor
  // one run's trajectory in another's world.
  io::check_one_complete_run(dir);
  scenario::Scenario scn = scenario::load(scenario);
  // The robots as the run had them: names, roles, models, goals.
  const auto sim = scenario::make_simulation(scn);
  sim::Recorder recorder(*sim, sim::Recorder::kMaxEntries);
  sim::Recording rec = recorder.take();
  io::read_trajectory((dir / "trajectory.csv").string(), rec);
  world::World world = sim->world();
  return {std::move(scn), std::move(world), std::move(rec)};
}

void remove_earlier_run(const fs::path& dir) {
  std::string failed;
  remove_files(dir, is_run_output, failed);
  const fs::path plots = dir / "plots";
  std::error_code ec;
  if (fs::is_directory(fs::symlink_status(plots, ec))) {
    remove_files(plots, is_standard_plot, failed);
    if (fs::is_empty(plots, ec)) fs::remove(plots, ec);
  }
  if (!failed.empty()) throw io::FileError(failed);
}

void write_outputs(const world::World& world, const sim::Recording& rec, const std::string& title, const fs::path& dir,
                   const OutputOptions& opt, std::vector<std::string>& written, std::vector<std::string>& notes,
                   Progress* progress) {
  if (rec.frame_count() == 0) throw std::invalid_argument("nothing was recorded");
  const auto [first, last] = window(rec, opt);
  const double trail = rec.times[last] - rec.times[first];
  if (opt.final_picture) {
    const render::Layers layers = final_layers(opt);
    render::SceneOptions so;
    so.beams = layers.beams;
    so.trail_window_s = trail;
    const render::Scene scene = render::scene_at(world, rec, last, title, so);
    const fs::path path = dir / fmt::format("final.{}", extension(opt.format));
    render::write_image(scene, path.string(), opt.format, image_options(opt, layers));
    written.push_back(path.string());
  }
  if (opt.snapshots_every_s > 0.0) {
    constexpr double kMaxSnapshots = 10000;
    const double count_wanted = (rec.times[last] - rec.times[first]) / opt.snapshots_every_s;
    if (count_wanted > kMaxSnapshots) {
      throw std::invalid_argument(fmt::format("--snapshots {} would write {:.0f} pictures; at most {:.0f} are allowed",
                                              opt.snapshots_every_s, count_wanted, kMaxSnapshots));
    }
    const render::Layers layers = moving_layers(opt, rec);
    render::SceneOptions so;
    so.beams = layers.beams;
    // Enough decimals that every name differs: 1 for S = 10 (snap-0010.0s),
    // 2 for S = 0.05, up to 6.
    int decimals = 1;
    while (decimals < 6 && std::abs(opt.snapshots_every_s * std::pow(10.0, decimals) -
                                    std::round(opt.snapshots_every_s * std::pow(10.0, decimals))) > 1e-6) {
      ++decimals;
    }
    std::size_t count = 0;
    // k * S, not a running sum, so the thousandth snapshot is still on time.
    const auto k0 = static_cast<long long>(std::ceil(rec.times[first] / opt.snapshots_every_s - 1e-9));
    if (progress) progress->stage("drawing snapshots", "pictures");
    for (long long k = k0;; ++k) {
      const double t = static_cast<double>(k) * opt.snapshots_every_s;
      if (t > rec.times[last] + 1e-9) break;
      so.trail_window_s = t - rec.times[first];
      const render::Scene scene = render::scene_at(world, rec, rec.frame_at(t), title, so);
      const fs::path path = dir / fmt::format("snap-{:0{}.{}f}s.{}", t, 5 + decimals, decimals, extension(opt.format));
      render::write_image(scene, path.string(), opt.format, image_options(opt, layers));
      ++count;
      show_pictures(progress, count, static_cast<std::size_t>(count_wanted) + 1);
    }
    written.push_back(fmt::format("{}/snap-*.{} ({} pictures)", dir.string(), extension(opt.format), count));
  }
  if (opt.video || opt.gif) {
    write_animation(world, rec, title, dir, opt, written, notes, progress);
  }
  if (opt.plots) {
    if (progress) progress->stage("drawing plots/", "");
    render::write_standard_plots(world, rec, (dir / "plots").string());
    written.push_back((dir / "plots").string() + "/*.png, *.svg");
  }
  if (opt.replay) {
    if (progress) progress->stage("writing replay.html", "");
    render::ReplayOptions ro;
    ro.title = title;
    render::write_replay(world, rec, (dir / "replay.html").string(), ro);
    written.push_back((dir / "replay.html").string());
  }
}

}  // namespace formation::run

#include "render/run_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>

#include "formation/io/file_error.hpp"
#include "world/separation.hpp"

namespace formation::render {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Frames that are complete in every array (a well-formed recording: all).
std::size_t usable_frames(const sim::Recording& rec) {
  const std::size_t n = rec.robot_count();
  if (n == 0) return 0;
  return std::min({rec.times.size(), rec.poses.size() / n, rec.twists.size() / n});
}

bool is_finite(geometry::Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

Plot twist_plot(const sim::Recording& rec, bool speed) {
  Plot plot;
  plot.title = speed ? "Speed" : "Turn rate";
  plot.x_label = "time [s]";
  plot.y_label = speed ? "speed [m/s]" : "turn rate [rad/s]";
  const std::size_t frames = usable_frames(rec);
  // The last frame starts no step; its twist is a placeholder zero.
  const std::size_t used = frames > 1 ? frames - 1 : frames;
  const std::size_t n = rec.robot_count();
  for (std::size_t id = 0; id < n; ++id) {
    Series s{rec.robots[id].name, {}, {}};
    s.x.reserve(used);
    s.y.reserve(used);
    for (std::size_t f = 0; f < used; ++f) {
      const robot::Twist& t = rec.twists[f * n + id];
      s.x.push_back(rec.times[f]);
      s.y.push_back(speed ? t.v : t.omega);
    }
    plot.series.push_back(std::move(s));
  }
  return plot;
}

Plot goal_plot(const sim::Recording& rec) {
  Plot plot;
  plot.title = "Distance to goal";
  plot.x_label = "time [s]";
  plot.y_label = "distance to goal [m]";
  plot.y_min = 0.0;
  const std::size_t frames = usable_frames(rec);
  const std::size_t n = rec.robot_count();
  for (std::size_t id = 0; id < n; ++id) {
    const std::optional<sim::Goal>& goal = rec.robots[id].goal;
    if (!goal) continue;
    Series s{rec.robots[id].name, {}, {}};
    s.x.reserve(frames);
    s.y.reserve(frames);
    for (std::size_t f = 0; f < frames; ++f) {
      s.x.push_back(rec.times[f]);
      s.y.push_back(geometry::distance(rec.poses[f * n + id].position, goal->position));
    }
    plot.series.push_back(std::move(s));
  }
  return plot;
}

Plot clearance_plot(const world::World& world, const sim::Recording& rec) {
  Plot plot;
  char title[96];
  std::snprintf(title, sizeof title, "Clearance to obstacles and walls (capped at %g m)", kClearanceCapM);
  plot.title = title;
  plot.x_label = "time [s]";
  plot.y_label = "clearance [m]";
  const std::size_t frames = usable_frames(rec);
  const std::size_t n = rec.robot_count();
  for (std::size_t id = 0; id < n; ++id) {
    const double radius = rec.robots[id].model.radius_m;
    Series s{rec.robots[id].name, {}, {}};
    s.x.reserve(frames);
    s.y.reserve(frames);
    for (std::size_t f = 0; f < frames; ++f) {
      const geometry::Vec2 p = rec.poses[f * n + id].position;
      s.x.push_back(rec.times[f]);
      s.y.push_back(is_finite(p) ? world.clearance({p, radius}, kClearanceCapM) : kNaN);
    }
    plot.series.push_back(std::move(s));
  }
  return plot;
}

Plot separation_plot(const sim::Recording& rec) {
  Plot plot;
  plot.title = "Minimum separation between robots";
  plot.x_label = "time [s]";
  plot.y_label = "separation [m]";
  const std::size_t frames = usable_frames(rec);
  const std::size_t n = rec.robot_count();
  std::vector<double> radii;
  for (const sim::RobotInfo& r : rec.robots) radii.push_back(r.model.radius_m);
  Series s{"closest pair", {}, {}};
  s.x.reserve(frames);
  s.y.reserve(frames);
  world::LeastSeparation least;
  std::vector<geometry::Vec2> centers(n);
  for (std::size_t f = 0; f < frames; ++f) {
    for (std::size_t id = 0; id < n; ++id) centers[id] = rec.poses[f * n + id].position;
    const double d = least(centers, radii);
    s.x.push_back(rec.times[f]);
    // Fewer than two robots placed: nothing to draw.
    s.y.push_back(d < kInf ? d : kNaN);
  }
  plot.series.push_back(std::move(s));
  return plot;
}

bool has_geometry(const world::World& world) {
  return !world.polygons().empty() || !world.circles().empty() || world.bounds().has_value() || world.map().has_value();
}

std::vector<std::string> standard_keys(const world::World& world, const sim::Recording& rec) {
  std::vector<std::string> keys{"speed", "turn_rate"};
  if (std::any_of(rec.robots.begin(), rec.robots.end(), [](const sim::RobotInfo& r) { return r.goal.has_value(); })) {
    keys.emplace_back("distance_to_goal");
  }
  if (has_geometry(world)) keys.emplace_back("clearance");
  if (rec.robot_count() >= 2) keys.emplace_back("min_separation");
  return keys;
}

Plot standard_plot(const std::string& key, const world::World& world, const sim::Recording& rec) {
  if (key == "speed") return twist_plot(rec, true);
  if (key == "turn_rate") return twist_plot(rec, false);
  if (key == "distance_to_goal") return goal_plot(rec);
  if (key == "clearance") return clearance_plot(world, rec);
  return separation_plot(rec);
}

}  // namespace

std::vector<std::pair<std::string, Plot>> standard_plots(const world::World& world, const sim::Recording& rec) {
  std::vector<std::pair<std::string, Plot>> out;
  for (const std::string& key : standard_keys(world, rec)) out.emplace_back(key, standard_plot(key, world, rec));
  return out;
}

void write_standard_plots(const world::World& world, const sim::Recording& rec, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw io::FileError("cannot create plot directory '" + dir + "': " + ec.message());
  for (const std::string& key : standard_keys(world, rec)) {
    const Plot plot = standard_plot(key, world, rec);
    for (const PlotFormat format : {PlotFormat::png, PlotFormat::svg}) {
      const std::string path =
          (std::filesystem::path(dir) / (key + (format == PlotFormat::png ? ".png" : ".svg"))).string();
      write_plot(plot, path, format);
    }
  }
}

}  // namespace formation::render

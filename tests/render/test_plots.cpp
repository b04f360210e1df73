#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "formation/sim/recording.hpp"
#include "formation/sim/simulation.hpp"
#include "render/run_plots.hpp"
#include "support/constant_controller.hpp"
#include "support/files.hpp"
#include "support/png_probe.hpp"
#include "support/thrown.hpp"

namespace formation::render {
namespace {

using ::formation::testing::Rgb8;

using geometry::Pose2;
using geometry::Vec2;

constexpr double kTol = 1e-9;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The first palette colour (matplotlib's tab10 blue, #1f77b4), with room
// for antialiasing and rounding.
bool is_first_series_colour(Rgb8 c) {
  return std::abs(c.r - 31) <= 8 && std::abs(c.g - 119) <= 8 && std::abs(c.b - 180) <= 8;
}
bool is_white(Rgb8 c) { return c.r >= 250 && c.g >= 250 && c.b >= 250; }
bool is_light(Rgb8 c) { return c.r >= 215 && c.g >= 215 && c.b >= 215; }

using ::formation::testing::PngImage;

std::string temp_path(const std::string& name) { return (std::filesystem::path(::testing::TempDir()) / name).string(); }

using ::formation::testing::read_file;

// A small XML well-formedness check, enough for what cairo writes: every
// tag closed in order, attribute values quoted, entities terminated, one
// root element, and that root named svg. Returns "" or what is wrong.
std::string xml_problem(const std::string& doc) {
  std::vector<std::string> open;
  std::string root;
  int roots = 0;
  std::size_t i = 0;
  while (i < doc.size()) {
    if (doc[i] == '&') {
      const std::size_t semi = doc.find(';', i);
      if (semi == std::string::npos || semi == i + 1 || semi - i > 10) return "bad entity at " + std::to_string(i);
      for (std::size_t k = i + 1; k < semi; ++k) {
        if (!std::isalnum(static_cast<unsigned char>(doc[k])) && doc[k] != '#') {
          return "bad entity at " + std::to_string(i);
        }
      }
      i = semi + 1;
      continue;
    }
    if (doc[i] != '<') {
      if (open.empty() && !std::isspace(static_cast<unsigned char>(doc[i]))) {
        return "text outside the root at " + std::to_string(i);
      }
      ++i;
      continue;
    }
    const auto skip_to = [&](const char* end) {
      const std::size_t e = doc.find(end, i);
      return e == std::string::npos ? e : e + std::strlen(end);
    };
    std::size_t next = std::string::npos;
    if (doc.compare(i, 2, "<?") == 0) {
      next = skip_to("?>");
    } else if (doc.compare(i, 4, "<!--") == 0) {
      next = skip_to("-->");
    } else if (doc.compare(i, 9, "<![CDATA[") == 0) {
      next = skip_to("]]>");
    } else if (doc.compare(i, 2, "<!") == 0) {
      next = skip_to(">");
    }
    if (doc.compare(i, 2, "<?") == 0 || doc.compare(i, 2, "<!") == 0) {
      if (next == std::string::npos) return "unterminated markup at " + std::to_string(i);
      i = next;
      continue;
    }
    const bool closing = i + 1 < doc.size() && doc[i + 1] == '/';
    std::size_t k = i + (closing ? 2 : 1);
    const std::size_t name_start = k;
    while (k < doc.size() && !std::isspace(static_cast<unsigned char>(doc[k])) && doc[k] != '>' && doc[k] != '/') ++k;
    const std::string name = doc.substr(name_start, k - name_start);
    if (name.empty()) return "tag without a name at " + std::to_string(i);
    char quote = 0;
    while (k < doc.size() && (quote != 0 || doc[k] != '>')) {
      if (quote == 0 && (doc[k] == '"' || doc[k] == '\'')) {
        quote = doc[k];
      } else if (quote != 0 && doc[k] == quote) {
        quote = 0;
      } else if (quote != 0 && doc[k] == '<') {
        return "'<' in an attribute value at " + std::to_string(k);
      }
      ++k;
    }
    if (k >= doc.size()) return "unterminated tag <" + name;
    const bool self_closing = !closing && doc[k - 1] == '/';
    if (closing) {
      if (open.empty() || open.back() != name)
        return "</" + name + "> closes " + (open.empty() ? "nothing" : open.back());
      open.pop_back();
    } else {
      if (open.empty()) {
        ++roots;
        root = name;
      }
      if (!self_closing) open.push_back(name);
    }
    i = k + 1;
  }
  if (!open.empty()) return "<" + open.back() + "> is never closed";
  if (roots != 1) return std::to_string(roots) + " root elements";
  if (root != "svg") return "the root is <" + root + ">";
  return {};
}

TEST(render_plots, TheXmlCheckerCatchesMistakes) {
  EXPECT_EQ(xml_problem("<?xml version=\"1.0\"?>\n<svg a=\"x>y\"><g><path d=\"M 0 0\"/></g><!-- c --></svg>\n"), "");
  EXPECT_NE(xml_problem("<svg><g></svg>"), "");
  EXPECT_NE(xml_problem("<svg></svg><svg></svg>"), "");
  EXPECT_NE(xml_problem("<html></html>"), "");
  EXPECT_NE(xml_problem("<svg>a & b</svg>"), "");
  EXPECT_NE(xml_problem("<svg><g></g>"), "");
}

// A horizontal line at y = kLineY from x = 0 to 10, and a second series
// well away from it.
constexpr double kLineY = 0.7;
Plot known_plot() {
  Plot plot;
  plot.title = "Known data & <friends>";
  plot.x_label = "time [s]";
  plot.y_label = "value [m]";
  Series flat{"flat", {}, {}};
  for (int i = 0; i <= 10; ++i) {
    flat.x.push_back(i);
    flat.y.push_back(kLineY);
  }
  plot.series.push_back(flat);
  plot.series.push_back({"ramp", {0.0, 10.0}, {1.5, 2.0}});
  plot.y_min = 0.0;
  plot.y_max = 2.0;
  return plot;
}

TEST(render_plots, PngHasTheSizeAndTheLineWhereTheFrameMapsIt) {
  const Plot plot = known_plot();
  const PlotOptions opt{640, 360};
  const std::string path = temp_path("plots_known.png");
  ASSERT_NO_THROW(write_plot(plot, path, PlotFormat::png, opt));
  const PngImage png(path);
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), 640);
  EXPECT_EQ(png.height(), 360);

  const PlotFrame f = plot_frame(plot, opt);
  EXPECT_GT(f.left_px, 0.0);
  EXPECT_LT(f.left_px, f.right_px);
  EXPECT_LT(f.right_px, 640.0);
  EXPECT_GT(f.top_px, 0.0);
  EXPECT_LT(f.top_px, f.bottom_px);
  EXPECT_LT(f.bottom_px, 360.0);
  // The given limits are the axis ends; the data's x range is shown exactly.
  EXPECT_NEAR(f.y_min, 0.0, kTol);
  EXPECT_NEAR(f.y_max, 2.0, kTol);
  EXPECT_NEAR(f.x_min, 0.0, kTol);
  EXPECT_NEAR(f.x_max, 10.0, kTol);
  EXPECT_NEAR(f.y_to_px(2.0), f.top_px, kTol);
  EXPECT_NEAR(f.x_to_px(10.0), f.right_px, kTol);

  for (const double x : {0.5, 3.3, 5.0, 7.7, 9.5}) {
    const Rgb8 on = png.at(f.x_to_px(x), f.y_to_px(kLineY));
    EXPECT_TRUE(is_first_series_colour(on)) << "x " << x << ": " << on;
    // Far above and below the line: background (and maybe a grid line).
    for (const double y : {kLineY + 0.4, kLineY - 0.4}) {
      const Rgb8 off = png.at(f.x_to_px(x), f.y_to_px(y));
      EXPECT_TRUE(is_light(off)) << "x " << x << " y " << y << ": " << off;
      EXPECT_TRUE(png.any_near(f.x_to_px(x), f.y_to_px(y), 3, is_white)) << "x " << x << " y " << y;
    }
  }
}

TEST(render_plots, SvgIsWellFormedAndCarriesTheTitle) {
  const Plot plot = known_plot();
  const std::string path = temp_path("plots_known.svg");
  ASSERT_NO_THROW(write_plot(plot, path, PlotFormat::svg));
  const std::string doc = read_file(path);
  ASSERT_FALSE(doc.empty());
  EXPECT_EQ(xml_problem(doc), "");
  EXPECT_NE(doc.find("<title>Known data &amp; &lt;friends&gt;</title>"), std::string::npos);
  EXPECT_NE(doc.find("width=\"900"), std::string::npos);
  EXPECT_NE(doc.find("height=\"500"), std::string::npos);
}

TEST(render_plots, ASpikeSurvivesDecimationAndTheSvgStaysSmall) {
  Plot plot;
  plot.title = "spike";
  plot.x_label = "time [s]";
  plot.y_label = "value";
  Series s{"noisy", {}, {}};
  constexpr int kPoints = 100'000;
  constexpr int kSpike = 54'321;
  for (int i = 0; i < kPoints; ++i) {
    s.x.push_back(i * 1e-3);
    s.y.push_back(i == kSpike ? 1.0 : 0.0);
  }
  plot.series.push_back(std::move(s));
  plot.y_min = -0.1;
  plot.y_max = 1.1;
  const std::string png_path = temp_path("plots_spike.png");
  ASSERT_NO_THROW(write_plot(plot, png_path, PlotFormat::png));
  const PngImage png(png_path);
  ASSERT_TRUE(png.ok());
  const PlotFrame f = plot_frame(plot);
  const double x = f.x_to_px(kSpike * 1e-3);
  for (const double y : {0.3, 0.6, 0.95}) {
    EXPECT_TRUE(png.any_near(x, f.y_to_px(y), 1, is_first_series_colour)) << "spike missing at y " << y;
  }
  // Away from the spike the line stays at zero.
  EXPECT_FALSE(png.any_near(f.x_to_px(20.0), f.y_to_px(0.5), 2, is_first_series_colour));

  // Undecimated, 100,000 points would take megabytes of path data; two per
  // pixel column take a few tens of kilobytes.
  const std::string svg_path = temp_path("plots_spike.svg");
  ASSERT_NO_THROW(write_plot(plot, svg_path, PlotFormat::svg));
  const std::string doc = read_file(svg_path);
  EXPECT_EQ(xml_problem(doc), "");
  EXPECT_LT(doc.size(), 300'000u);
}

TEST(render_plots, ConstantDataIsPaddedAndCentred) {
  Plot plot;
  plot.series.push_back({"constant", {0.0, 1.0, 2.0}, {0.4, 0.4, 0.4}});
  const PlotFrame f = plot_frame(plot);
  EXPECT_LT(f.y_min, 0.4);
  EXPECT_GT(f.y_max, 0.4);
  EXPECT_NEAR(f.y_to_px(0.4), 0.5 * (f.top_px + f.bottom_px), 1e-6);

  Plot zero;
  zero.series.push_back({"zero", {0.0, 1.0}, {0.0, 0.0}});
  const PlotFrame fz = plot_frame(zero);
  EXPECT_LT(fz.y_min, 0.0);
  EXPECT_GT(fz.y_max, 0.0);
}

TEST(render_plots, ASinglePointIsPaddedOnBothAxesAndDrawnAsADot) {
  Plot plot;
  plot.title = "one point";
  plot.series.push_back({"lone", {2.0}, {3.0}});
  const PlotFrame f = plot_frame(plot);
  EXPECT_LT(f.x_min, 2.0);
  EXPECT_GT(f.x_max, 2.0);
  EXPECT_LT(f.y_min, 3.0);
  EXPECT_GT(f.y_max, 3.0);
  const std::string path = temp_path("plots_point.png");
  ASSERT_NO_THROW(write_plot(plot, path, PlotFormat::png));
  const PngImage png(path);
  ASSERT_TRUE(png.ok());
  EXPECT_TRUE(is_first_series_colour(png.at(f.x_to_px(2.0), f.y_to_px(3.0))));
}

TEST(render_plots, NonFinitePointsAreSkippedAndBreakTheLine) {
  Plot plot;
  plot.series.push_back({"gappy", {0.0, 1.0, 2.0, 3.0, kNaN, 5.0, 6.0}, {1.0, 1.0, kNaN, kInf, 9.0, 1.0, 2.0}});
  const PlotFrame f = plot_frame(plot);
  // The range comes from the finite points only: y 1..2, x 0..6.
  EXPECT_NEAR(f.x_min, 0.0, kTol);
  EXPECT_NEAR(f.x_max, 6.0, kTol);
  EXPECT_LT(f.y_min, 1.0);
  EXPECT_GT(f.y_max, 2.0);
  EXPECT_LT(f.y_max, 3.0);
  const std::string path = temp_path("plots_gappy.png");
  ASSERT_NO_THROW(write_plot(plot, path, PlotFormat::png));
  const PngImage png(path);
  ASSERT_TRUE(png.ok());
  EXPECT_TRUE(is_first_series_colour(png.at(f.x_to_px(0.5), f.y_to_px(1.0))));
  // No line is drawn across the gap from x = 1 to x = 5.
  EXPECT_FALSE(png.any_near(f.x_to_px(3.0), f.y_to_px(1.0), 2, is_first_series_colour));
  EXPECT_TRUE(is_first_series_colour(png.at(f.x_to_px(5.5), f.y_to_px(1.5))));
}

TEST(render_plots, EmptyPlotsManySeriesAndOddTextStillDraw) {
  Plot empty;
  empty.title = "nothing";
  EXPECT_NO_THROW(write_plot(empty, temp_path("plots_empty.png"), PlotFormat::png));
  EXPECT_NO_THROW(write_plot(empty, temp_path("plots_empty.svg"), PlotFormat::svg));
  empty.series.push_back({"no points", {}, {}});
  empty.series.push_back({"mismatched", {1.0, 2.0}, {}});
  EXPECT_NO_THROW(write_plot(empty, temp_path("plots_empty2.png"), PlotFormat::png));

  Plot many;
  many.title =
      "bad \xff UTF-8 \x01 and a very long title that cannot possibly fit on one line of a small picture at all";
  many.y_label = "y";
  for (int i = 0; i < 40; ++i) {
    Series s{"robot number " + std::to_string(i) + " with a long name", {}, {}};
    for (int k = 0; k < 50; ++k) {
      s.x.push_back(k);
      s.y.push_back(std::sin(0.1 * k + i));
    }
    many.series.push_back(std::move(s));
  }
  for (const PlotOptions opt : {PlotOptions{}, PlotOptions{kMinPlotWidthPx, kMinPlotHeightPx}}) {
    EXPECT_NO_THROW(write_plot(many, temp_path("plots_many.png"), PlotFormat::png, opt));
    EXPECT_NO_THROW(write_plot(many, temp_path("plots_many.svg"), PlotFormat::svg, opt));
    EXPECT_EQ(xml_problem(read_file(temp_path("plots_many.svg"))), "");
    const PlotFrame f = plot_frame(many, opt);
    EXPECT_LT(f.left_px + 20.0, f.right_px);
    EXPECT_LT(f.top_px + 20.0, f.bottom_px);
  }
}

TEST(render_plots, WritingWhereNoFileCanBeMadeNamesThePath) {
  const Plot plot = known_plot();
  const std::string png_path = "/nonexistent-formation-dir/plot.png";
  const std::string png_err =
      ::formation::testing::thrown<io::FileError>([&] { write_plot(plot, png_path, PlotFormat::png); });
  EXPECT_NE(png_err.find(png_path), std::string::npos) << png_err;
  const std::string svg_path = "/nonexistent-formation-dir/plot.svg";
  const std::string svg_err =
      ::formation::testing::thrown<io::FileError>([&] { write_plot(plot, svg_path, PlotFormat::svg); });
  EXPECT_NE(svg_err.find(svg_path), std::string::npos) << svg_err;
  const std::string size_err = ::formation::testing::thrown<std::invalid_argument>([&] {
    write_plot(plot, temp_path("plots_tiny.png"), PlotFormat::png, {10, 10});
  });
  EXPECT_NE(size_err.find("plots_tiny.png"), std::string::npos) << size_err;
}

using ::formation::testing::Constant;

sim::RobotSetup constant_robot(const std::string& name, Pose2 pose, double v, double omega,
                               std::optional<sim::Goal> goal) {
  sim::RobotSetup r;
  r.name = name;
  r.pose = pose;
  r.goal = goal;
  r.controller = std::make_unique<Constant>(v, omega);
  return r;
}

// Robot "a" drives from (0, 0) along +x at 0.3 m/s toward its goal at
// (3, 0); robot "b" turns on the spot at (0, 2) at 0.5 rad/s; the box is
// [-1, 4] x [-1, 3], so each is 1 m from its nearest wall throughout.
sim::Recording two_robot_recording(const world::World& world) {
  std::vector<sim::RobotSetup> robots;
  robots.push_back(constant_robot("a", {{0.0, 0.0}, 0.0}, 0.3, 0.0, sim::Goal{{3.0, 0.0}, 0.1}));
  robots.push_back(constant_robot("b", {{0.0, 2.0}, 0.0}, 0.0, 0.5, std::nullopt));
  sim::SimConfig cfg;
  cfg.dt_s = 0.1;
  cfg.max_time_s = 2.0;
  cfg.stop = sim::StopCondition::max_time;
  sim::Simulation sim(world, std::move(robots), cfg);
  sim::Recorder recorder(sim);
  while (!sim.done()) {
    sim.step();
    recorder.after_step(sim);
  }
  recorder.finish(sim);
  return recorder.take();
}

world::World box_world() { return world::World({}, {}, geometry::Rect{{-1.0, -1.0}, {4.0, 3.0}}, std::nullopt); }

const Plot& plot_of(const std::vector<std::pair<std::string, Plot>>& plots, const std::string& key) {
  const auto it = std::find_if(plots.begin(), plots.end(), [&](const auto& p) { return p.first == key; });
  EXPECT_NE(it, plots.end()) << key;
  static const Plot kNone;
  return it == plots.end() ? kNone : it->second;
}

TEST(render_plots, StandardPlotsOfTwoRobotsAtConstantTwists) {
  const world::World world = box_world();
  const sim::Recording rec = two_robot_recording(world);
  ASSERT_EQ(rec.frame_count(), 21u);
  const auto plots = standard_plots(world, rec);
  std::vector<std::string> keys;
  for (const auto& [key, plot] : plots) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"speed", "turn_rate", "distance_to_goal", "clearance", "min_separation"}));

  const Plot& speed = plot_of(plots, "speed");
  ASSERT_EQ(speed.series.size(), 2u);
  EXPECT_EQ(speed.series[0].name, "a");
  EXPECT_EQ(speed.series[1].name, "b");
  EXPECT_NE(speed.y_label.find("[m/s]"), std::string::npos);
  // Every frame but the last, which starts no step.
  ASSERT_EQ(speed.series[0].y.size(), 20u);
  for (std::size_t f = 0; f < 20; ++f) {
    EXPECT_NEAR(speed.series[0].x[f], rec.times[f], kTol);
    EXPECT_NEAR(speed.series[0].y[f], 0.3, kTol);
    EXPECT_NEAR(speed.series[1].y[f], 0.0, kTol);
  }
  const Plot& turn = plot_of(plots, "turn_rate");
  ASSERT_EQ(turn.series.size(), 2u);
  EXPECT_NE(turn.y_label.find("[rad/s]"), std::string::npos);
  for (std::size_t f = 0; f < 20; ++f) {
    EXPECT_NEAR(turn.series[0].y[f], 0.0, kTol);
    EXPECT_NEAR(turn.series[1].y[f], 0.5, kTol);
  }

  // Only "a" has a goal; it drives straight at it.
  const Plot& goal = plot_of(plots, "distance_to_goal");
  ASSERT_EQ(goal.series.size(), 1u);
  EXPECT_EQ(goal.series[0].name, "a");
  ASSERT_EQ(goal.series[0].y.size(), 21u);
  EXPECT_NEAR(goal.series[0].y.front(), 3.0, kTol);
  EXPECT_NEAR(goal.series[0].y.back(), 3.0 - 0.3 * 2.0, 1e-6);
  for (std::size_t f = 1; f < 21; ++f) EXPECT_LT(goal.series[0].y[f], goal.series[0].y[f - 1]) << "frame " << f;

  const Plot& clearance = plot_of(plots, "clearance");
  ASSERT_EQ(clearance.series.size(), 2u);
  for (const Series& s : clearance.series) {
    for (double c : s.y) EXPECT_NEAR(c, 1.0 - 0.19, 1e-6) << s.name;
  }

  // At t = 1 s, "a" is at (0.3, 0) and "b" at (0, 2), both of radius 0.19.
  const Plot& sep = plot_of(plots, "min_separation");
  ASSERT_EQ(sep.series.size(), 1u);
  ASSERT_EQ(sep.series[0].y.size(), 21u);
  EXPECT_NEAR(sep.series[0].x[10], 1.0, kTol);
  EXPECT_NEAR(sep.series[0].y[10], std::hypot(0.3, 2.0) - 2 * 0.19, 1e-6);
  EXPECT_NEAR(sep.series[0].y[0], 2.0 - 2 * 0.19, kTol);
}

TEST(render_plots, StandardPlotsLeaveOutWhatARunDoesNotHave) {
  const world::World open;
  sim::Recording rec;
  rec.robots.push_back({"solo", sim::Role::navigator, robot::x80(), std::nullopt});
  rec.times = {0.0, 0.1};
  rec.poses = {{{0.0, 0.0}, 0.0}, {{0.1, 0.0}, 0.0}};
  rec.twists = {{1.0, 0.0}, {0.0, 0.0}};
  const auto plots = standard_plots(open, rec);
  ASSERT_EQ(plots.size(), 2u);
  EXPECT_EQ(plots[0].first, "speed");
  EXPECT_EQ(plots[1].first, "turn_rate");
}

double brute_force_separation(std::span<const Pose2> poses, const std::vector<double>& radii) {
  double best = kInf;
  bool any = false;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    for (std::size_t j = i + 1; j < poses.size(); ++j) {
      const double d = geometry::distance(poses[i].position, poses[j].position) - radii[i] - radii[j];
      if (std::isnan(d)) continue;
      best = std::min(best, d);
      any = true;
    }
  }
  return any ? best : kNaN;
}

TEST(render_plots, MinSeparationEqualsBruteForceForManyRobots) {
  constexpr std::size_t kRobots = 300;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-25.0, 25.0);
  std::uniform_real_distribution<double> radius(0.1, 0.5);
  sim::Recording rec;
  std::vector<double> radii;
  for (std::size_t i = 0; i < kRobots; ++i) {
    robot::RobotModel m = robot::x80();
    m.radius_m = radius(rng);
    radii.push_back(m.radius_m);
    rec.robots.push_back({"r" + std::to_string(i), sim::Role::navigator, m, std::nullopt});
  }
  // Scattered; a column along y (the sweep must turn to that axis); a row
  // with one robot lost (NaN) and two overlapping.
  for (std::size_t i = 0; i < kRobots; ++i) rec.poses.push_back({{coord(rng), coord(rng)}, 0.0});
  for (std::size_t i = 0; i < kRobots; ++i)
    rec.poses.push_back({{0.01 * coord(rng), 1.3 * static_cast<double>(i)}, 0.0});
  for (std::size_t i = 0; i < kRobots; ++i) rec.poses.push_back({{1.2 * static_cast<double>(i), coord(rng)}, 0.0});
  rec.poses[2 * kRobots + 5].position = {kNaN, 0.0};
  rec.poses[2 * kRobots + 9].position = rec.poses[2 * kRobots + 200].position + Vec2{0.1, 0.0};
  rec.times = {0.0, 1.0, 2.0};
  rec.twists.resize(rec.poses.size());

  const auto plots = standard_plots(world::World{}, rec);
  const Plot& sep = plot_of(plots, "min_separation");
  ASSERT_EQ(sep.series.size(), 1u);
  ASSERT_EQ(sep.series[0].y.size(), 3u);
  for (std::size_t f = 0; f < 3; ++f) {
    EXPECT_NEAR(sep.series[0].y[f], brute_force_separation(rec.frame_poses(f), radii), kTol) << "frame " << f;
  }
  EXPECT_LT(sep.series[0].y[2], 0.0);  // the overlapping pair
}

TEST(render_plots, WriteStandardPlotsWritesEveryKeyInBothFormats) {
  const world::World world = box_world();
  const sim::Recording rec = two_robot_recording(world);
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "plots_standard" / "nested";
  std::filesystem::remove_all(dir);
  ASSERT_NO_THROW(write_standard_plots(world, rec, dir.string()));
  for (const char* key : {"speed", "turn_rate", "distance_to_goal", "clearance", "min_separation"}) {
    const PngImage png((dir / (std::string(key) + ".png")).string());
    EXPECT_TRUE(png.ok()) << key;
    EXPECT_EQ(png.width(), 900) << key;
    EXPECT_EQ(xml_problem(read_file((dir / (std::string(key) + ".svg")).string())), "") << key;
  }
}

TEST(render_plots, WriteStandardPlotsReportsADirectoryThatCannotBeMade) {
  const world::World world = box_world();
  const sim::Recording rec = two_robot_recording(world);
  // A directory cannot be made inside a regular file.
  const std::string blocker = temp_path("plots_blocker");
  std::ofstream(blocker) << "not a directory";
  const std::string dir = blocker + "/plots";
  const std::string err = ::formation::testing::thrown<io::FileError>([&] { write_standard_plots(world, rec, dir); });
  EXPECT_NE(err.find(dir), std::string::npos) << err;
}

}  // namespace
}  // namespace formation::render

namespace formation::render {
namespace {

// Error bars, a categorical axis and boxes: what a sweep's plots draw.
TEST(render_plots, ErrorBarsBoxesAndCategoriesAreDrawnWhereTheFrameMapsThem) {
  Plot plot;
  plot.title = "success";
  plot.x_categories = {"thesis", "apf", "a very long controller name that cannot fit under its slot"};
  plot.y_min = 0.0;
  plot.y_max = 10.0;
  Series s;
  s.name = "rate";
  s.x = {0.0, 1.0, 2.0};
  s.y = {5.0, 5.0, 5.0};
  s.y_low = {1.0, kNaN, 2.0};  // the second point has no bar
  s.y_high = {9.0, kNaN, 8.0};
  plot.series.push_back(s);
  plot.boxes.push_back({1.0, 2.0, 3.0, 4.0, 6.0, 8.0});
  const PlotOptions opt{640, 360};
  const std::string path = temp_path("plots_bars.png");
  ASSERT_NO_THROW(write_plot(plot, path, PlotFormat::png, opt));
  const PngImage png(path);
  ASSERT_TRUE(png.ok());
  const PlotFrame f = plot_frame(plot, opt);
  // Categories sit half a slot in from the ends.
  EXPECT_NEAR(f.x_min, -0.5, kTol);
  EXPECT_NEAR(f.x_max, 2.5, kTol);
  // The bar of the first point runs from 1 to 9; the second point has none.
  for (const double y : {1.5, 3.0, 7.0, 8.5}) {
    EXPECT_TRUE(png.any_near(f.x_to_px(0.0), f.y_to_px(y), 1, is_first_series_colour)) << "y " << y;
    EXPECT_FALSE(png.any_near(f.x_to_px(1.0) + 0.45 * (f.x_to_px(1.0) - f.x_to_px(0.0)), f.y_to_px(y), 1,
                              is_first_series_colour));
  }
  // The box between q1 and q3 is filled pale, with its median line drawn.
  const Rgb8 inside = png.at(f.x_to_px(1.0) + 10.0, f.y_to_px(3.5));
  EXPECT_TRUE(inside.b > inside.r && !is_white(inside)) << inside;
  EXPECT_TRUE(png.any_near(f.x_to_px(1.0) + 10.0, f.y_to_px(4.0), 1, is_first_series_colour));
  EXPECT_TRUE(is_light(png.at(f.x_to_px(1.0) + 10.0, f.y_to_px(9.5))));
  ASSERT_NO_THROW(write_plot(plot, temp_path("plots_bars.svg"), PlotFormat::svg, opt));
  EXPECT_EQ(xml_problem(read_file(temp_path("plots_bars.svg"))), "");
}

}  // namespace
}  // namespace formation::render

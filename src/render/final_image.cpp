#include "formation/render/final_image.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>

#include "formation/io/atomic_file.hpp"
#include "render/drawing.hpp"

namespace formation::render {

using geometry::Pose2;
using geometry::Rect;
using geometry::Vec2;

namespace {

// Cairo refuses image surfaces larger than this on a side.
constexpr int kMaxSidePx = 32767;

using detail::ContextPtr;
using detail::kText;
using detail::kWhite;
using detail::Rgb;
using detail::set_colour;
using detail::SurfacePtr;
constexpr Rgb kWall{0.2, 0.2, 0.2};
constexpr Rgb kObstacleFill{0.5, 0.5, 0.5};
constexpr Rgb kObstacleEdge{0.3, 0.3, 0.3};
constexpr Rgb kGoal{0.9, 0.0, 0.9};
constexpr Rgb kLeader{0.85, 0.1, 0.1};
constexpr Rgb kFollower{0.15, 0.35, 0.85};
// For every role but leader and follower; none of them near red, blue,
// magenta or the obstacle grey, so each stays readable next to the others.
constexpr std::array<Rgb, 5> kPalette{{
    {0.10, 0.60, 0.20},  // green
    {0.95, 0.50, 0.00},  // orange
    {0.00, 0.60, 0.70},  // teal
    {0.55, 0.33, 0.12},  // brown
    {0.50, 0.30, 0.75},  // violet
}};

Rgb darker(Rgb c) { return {0.6 * c.r, 0.6 * c.g, 0.6 * c.b}; }

bool is_finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// The framing shared by write_png and world_to_pixel, so tests and later
// layers find things where they are drawn.
struct View {
  Rect box;            // world box shown [m]
  double scale = 1.0;  // [px/m]
  int width_px = 1;
  int height_px = 1;    // the whole image, header band included
  double top_px = 0.0;  // height of the header band above the world
  double font_px = 12.0;

  Vec2 to_px(Vec2 p) const { return {(p.x - box.min.x) * scale, top_px + (box.max.y - p.y) * scale}; }
};

// Text size from the picture's size limits, so it reads the same at any zoom.
double font_for(const ImageOptions& opt) {
  return std::clamp(std::min(opt.width_px, opt.max_height_px) / 40.0, 10.0, 22.0);
}

struct BoxBuilder {
  Rect box{{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()},
           {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}};

  void add(Vec2 p, double radius) {
    if (!is_finite(p) || !std::isfinite(radius)) return;
    radius = std::max(radius, 0.0);
    box.min = {std::min(box.min.x, p.x - radius), std::min(box.min.y, p.y - radius)};
    box.max = {std::max(box.max.x, p.x + radius), std::max(box.max.y, p.y + radius)};
  }
  void add(const Rect& r) {
    add(r.min, 0.0);
    add(r.max, 0.0);
  }
  bool empty() const { return box.min.x > box.max.x; }
};

Rect content_box(const Scene& scene, const ImageOptions& opt) {
  if (opt.view_box) return *opt.view_box;
  if (scene.world != nullptr && scene.world->bounds()) return *scene.world->bounds();
  BoxBuilder b;
  if (scene.world != nullptr) {
    for (const geometry::Polygon& p : scene.world->polygons()) b.add(p.bounds());
    for (const geometry::Circle& c : scene.world->circles()) b.add(c.center, c.radius);
    if (const auto& map = scene.world->map()) b.add(Rect{map->origin(), map->origin() + map->size()});
  }
  for (const GoalMark& g : scene.goals) b.add(g.position, g.tolerance_m);
  for (const RobotTrack& r : scene.robots) {
    for (const Pose2& p : r.poses) b.add(p.position, r.radius_m);
  }
  if (b.empty()) return {{0.0, 0.0}, {1.0, 1.0}};
  return b.box;
}

View make_view(const Scene& scene, const ImageOptions& opt) {
  Rect box = content_box(scene, opt);
  const double margin = (std::isfinite(opt.margin_m) && opt.margin_m > 0.0) ? opt.margin_m : 0.0;
  box.min -= Vec2{margin, margin};
  box.max += Vec2{margin, margin};
  // A lone point (one goal, no margin) would give a zero-sized box.
  constexpr double kMinSideM = 1e-3;
  if (box.max.x - box.min.x < kMinSideM) {
    box.min.x -= kMinSideM;
    box.max.x += kMinSideM;
  }
  if (box.max.y - box.min.y < kMinSideM) {
    box.min.y -= kMinSideM;
    box.max.y += kMinSideM;
  }
  const int max_w = std::clamp(opt.width_px, 1, kMaxSidePx);
  const int header = header_height_px(opt);
  const int max_h = std::max(1, std::clamp(opt.max_height_px, 1, kMaxSidePx) - header);
  const double box_w = box.max.x - box.min.x;
  const double box_h = box.max.y - box.min.y;
  View v;
  v.box = box;
  v.scale = std::min(max_w / box_w, max_h / box_h);
  v.width_px = std::clamp(static_cast<int>(std::lround(box_w * v.scale)), 1, max_w);
  v.top_px = header;
  v.height_px = std::clamp(static_cast<int>(std::lround(box_h * v.scale)), 1, max_h) + header;
  v.font_px = font_for(opt);
  return v;
}

// Line widths follow the scale so a picture of a large arena is not all
// lines, but stay within a pixel range so they neither vanish nor bloat.
double world_width_px(const View& v, double width_m, double min_px, double max_px) {
  return std::clamp(width_m * v.scale, min_px, max_px);
}

// From HSV with hue in turns [0, 1).
Rgb from_hsv(double h, double s, double v) {
  const double i = std::floor(h * 6.0);
  const double f = h * 6.0 - i;
  const double p = v * (1.0 - s), q = v * (1.0 - s * f), t = v * (1.0 - s * (1.0 - f));
  switch (static_cast<int>(i) % 6) {
    case 0:
      return {v, t, p};
    case 1:
      return {q, v, p};
    case 2:
      return {p, v, t};
    case 3:
      return {p, q, v};
    case 4:
      return {t, p, v};
    default:
      return {v, p, q};
  }
}

Rgb robot_colour(sim::Role role, int& palette_index) {
  if (role == sim::Role::leader) return kLeader;
  if (role == sim::Role::follower) return kFollower;
  const int k = palette_index++;
  if (k < static_cast<int>(kPalette.size())) return kPalette[static_cast<std::size_t>(k)];
  // Past the palette, hues a golden angle apart: every robot of a swarm
  // differs from its neighbours in the list, however many there are.
  return from_hsv(std::fmod(0.13 + 0.6180339887498949 * k, 1.0), 0.75, 0.8);
}

constexpr Rgb kLink{0.1, 0.65, 0.2};
constexpr Rgb kHit{0.9, 0.1, 0.1};

void draw_map(cairo_t* cr, const View& v, const world::OccupancyMap& map) {
  // One rectangle per run of occupied cells in a row, filled in one go: far
  // fewer path elements than one per cell, and no seams between neighbours.
  for (int row = 0; row < map.rows(); ++row) {
    int col = 0;
    while (col < map.cols()) {
      if (!map.occupied(col, row)) {
        ++col;
        continue;
      }
      const int first = col;
      while (col < map.cols() && map.occupied(col, row)) ++col;
      const Vec2 lo = v.to_px(map.cell_rect(first, row).min);
      const Vec2 hi = v.to_px(map.cell_rect(col - 1, row).max);
      cairo_rectangle(cr, lo.x, hi.y, hi.x - lo.x, lo.y - hi.y);
    }
  }
  set_colour(cr, kObstacleFill);
  cairo_fill(cr);
}

void draw_obstacles(cairo_t* cr, const View& v, const world::World& world) {
  for (const geometry::Polygon& poly : world.polygons()) {
    const auto& vs = poly.vertices();
    for (std::size_t i = 0; i < vs.size(); ++i) {
      const Vec2 p = v.to_px(vs[i]);
      if (i == 0) {
        cairo_move_to(cr, p.x, p.y);
      } else {
        cairo_line_to(cr, p.x, p.y);
      }
    }
    cairo_close_path(cr);
  }
  for (const geometry::Circle& c : world.circles()) {
    const Vec2 p = v.to_px(c.center);
    cairo_new_sub_path(cr);
    cairo_arc(cr, p.x, p.y, c.radius * v.scale, 0.0, geometry::kTwoPi);
    cairo_close_path(cr);
  }
  set_colour(cr, kObstacleFill);
  cairo_fill_preserve(cr);
  set_colour(cr, kObstacleEdge);
  cairo_set_line_width(cr, world_width_px(v, 0.02, 1.0, 2.5));
  cairo_stroke(cr);
}

void draw_bounds(cairo_t* cr, const View& v, const Rect& bounds) {
  const Vec2 lo = v.to_px(bounds.min);
  const Vec2 hi = v.to_px(bounds.max);
  cairo_rectangle(cr, lo.x, hi.y, hi.x - lo.x, lo.y - hi.y);
  set_colour(cr, kWall);
  cairo_set_line_width(cr, world_width_px(v, 0.04, 1.5, 4.0));
  cairo_stroke(cr);
}

void draw_goal(cairo_t* cr, const View& v, const GoalMark& goal) {
  if (!is_finite(goal.position)) return;
  const Vec2 p = v.to_px(goal.position);
  if (std::isfinite(goal.tolerance_m) && goal.tolerance_m > 0.0) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, p.x, p.y, goal.tolerance_m * v.scale, 0.0, geometry::kTwoPi);
    set_colour(cr, kGoal);
    cairo_set_line_width(cr, world_width_px(v, 0.015, 1.0, 2.0));
    cairo_stroke(cr);
  }
  const double half = world_width_px(v, 0.08, 5.0, 10.0);
  cairo_move_to(cr, p.x, p.y - half);
  cairo_line_to(cr, p.x + half, p.y);
  cairo_line_to(cr, p.x, p.y + half);
  cairo_line_to(cr, p.x - half, p.y);
  cairo_close_path(cr);
  set_colour(cr, kGoal);
  cairo_fill_preserve(cr);
  // A white edge keeps the diamond apart from a robot disc it sits on.
  set_colour(cr, kWhite);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
}

// Past this many robots trails and outlines thin out, so a swarm reads as
// motion rather than a tangle of lines.
constexpr std::size_t kCrowd = 50;

void draw_trail(cairo_t* cr, const View& v, const RobotTrack& robot, Rgb colour, bool crowded) {
  // Points closer than half a pixel to the last one drawn add nothing but
  // path length; long runs have tens of thousands of poses.
  constexpr double kMinStepPx = 0.5;
  bool started = false;
  Vec2 last;
  Vec2 pending;
  bool has_pending = false;
  for (const Pose2& pose : robot.poses) {
    if (!is_finite(pose.position)) continue;
    const Vec2 p = v.to_px(pose.position);
    if (!started) {
      cairo_move_to(cr, p.x, p.y);
      last = p;
      started = true;
    } else if (geometry::distance(p, last) >= kMinStepPx) {
      cairo_line_to(cr, p.x, p.y);
      last = p;
      has_pending = false;
    } else {
      pending = p;
      has_pending = true;
    }
  }
  if (!started) return;
  if (has_pending) cairo_line_to(cr, pending.x, pending.y);
  set_colour(cr, colour, crowded ? 0.45 : 0.85);
  cairo_set_line_width(cr, crowded ? world_width_px(v, 0.01, 0.6, 1.2) : world_width_px(v, 0.02, 1.0, 2.5));
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_stroke(cr);
}

void draw_beams(cairo_t* cr, const View& v, const Scene& scene, const std::vector<Rgb>& colours) {
  // Each reading as the wedge of its field of view, out to what it read:
  // a sonar's cone is what it can see, not a line.
  for (const Beam& b : scene.beams) {
    if (!is_finite(b.from) || !is_finite(b.to) || b.robot >= colours.size()) continue;
    const Vec2 p = v.to_px(b.from), q = v.to_px(b.to);
    const double len = geometry::distance(p, q);
    const double heading = std::atan2(-(q.y - p.y), q.x - p.x);  // pixel y runs down
    const double half = 0.5 * b.fov_rad;
    cairo_move_to(cr, p.x, p.y);
    if (half > 0.0 && len > 0.0) {
      cairo_arc_negative(cr, p.x, p.y, len, -(heading - half), -(heading + half));
      cairo_close_path(cr);
      set_colour(cr, colours[b.robot], b.hit ? 0.22 : 0.08);
      cairo_fill(cr);
    } else {
      cairo_line_to(cr, q.x, q.y);
      set_colour(cr, colours[b.robot], 0.4);
      cairo_set_line_width(cr, world_width_px(v, 0.008, 0.6, 1.2));
      cairo_stroke(cr);
    }
  }
  // The thesis marks where the beam meets the obstacle with a red circle.
  const double r = world_width_px(v, 0.03, 2.5, 5.0);
  for (const Beam& b : scene.beams) {
    if (!b.hit || !is_finite(b.to)) continue;
    const Vec2 q = v.to_px(b.to);
    cairo_new_sub_path(cr);
    cairo_arc(cr, q.x, q.y, r, 0.0, geometry::kTwoPi);
  }
  set_colour(cr, kHit);
  cairo_fill_preserve(cr);
  set_colour(cr, kWhite);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
}

const Pose2* last_pose(const RobotTrack& robot) {
  const Pose2* last = nullptr;
  for (auto it = robot.poses.rbegin(); it != robot.poses.rend(); ++it) {
    if (is_finite(it->position) && std::isfinite(it->theta)) return &*it;
  }
  return last;
}

void draw_links(cairo_t* cr, const View& v, const Scene& scene) {
  for (const auto& [a, b] : scene.links) {
    if (a >= scene.robots.size() || b >= scene.robots.size()) continue;
    const Pose2* pa = last_pose(scene.robots[a]);
    const Pose2* pb = last_pose(scene.robots[b]);
    if (pa == nullptr || pb == nullptr) continue;
    const Vec2 p = v.to_px(pa->position), q = v.to_px(pb->position);
    cairo_move_to(cr, p.x, p.y);
    cairo_line_to(cr, q.x, q.y);
  }
  set_colour(cr, kLink, 0.9);
  cairo_set_line_width(cr, world_width_px(v, 0.02, 1.0, 2.5));
  cairo_stroke(cr);
}

void draw_robot(cairo_t* cr, const View& v, const RobotTrack& robot, Rgb colour, bool crowded) {
  const Pose2* last = last_pose(robot);
  if (last == nullptr) return;
  const Vec2 c = v.to_px(last->position);
  // Drawn to scale, but never so small that it stops being a visible disc.
  const double r_px = std::max(robot.radius_m * v.scale, crowded ? 1.5 : 2.5);
  cairo_new_sub_path(cr);
  cairo_arc(cr, c.x, c.y, r_px, 0.0, geometry::kTwoPi);
  set_colour(cr, colour);
  cairo_fill_preserve(cr);
  const double outline_px = world_width_px(v, 0.01, crowded ? 0.5 : 1.0, 1.5);
  set_colour(cr, darker(colour));
  cairo_set_line_width(cr, outline_px);
  cairo_stroke(cr);
  // Below a few pixels a heading line is only noise.
  if (r_px < 3.0) return;
  // The line stops at the outline: running over it would notch the rim.
  // Pixel y runs down, so the heading's y component flips.
  const double reach_px = r_px - 0.5 * outline_px;
  const Vec2 tip{c.x + reach_px * std::cos(last->theta), c.y - reach_px * std::sin(last->theta)};
  cairo_move_to(cr, c.x, c.y);
  cairo_line_to(cr, tip.x, tip.y);
  set_colour(cr, kWhite);
  cairo_set_line_width(cr, std::clamp(0.18 * r_px, 1.0, 4.0));
  cairo_stroke(cr);
}

// Text and the scale bar get a white halo rather than a box behind them, so
// they stay readable over obstacles and walls without hiding them.
double halo_px(double font_px) { return std::max(3.0, 0.3 * font_px); }

void show_text(cairo_t* cr, Vec2 baseline_px, const char* text, double font_px) {
  cairo_move_to(cr, baseline_px.x, baseline_px.y);
  cairo_text_path(cr, text);
  set_colour(cr, kWhite, 0.9);
  cairo_set_line_width(cr, halo_px(font_px));
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_stroke_preserve(cr);
  set_colour(cr, kText);
  cairo_fill(cr);
}

void select_font(cairo_t* cr, cairo_font_weight_t weight, double font_px) {
  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, weight);
  cairo_set_font_size(cr, font_px);
}

// The largest of 1, 2, 5 times a power of ten not above target [m].
double round_length_m(double target_m) {
  const double p = std::pow(10.0, std::floor(std::log10(target_m)));
  const double m = target_m / p;
  return (m >= 5.0 ? 5.0 : m >= 2.0 ? 2.0 : 1.0) * p;
}

void draw_scale_bar(cairo_t* cr, const View& v, double font_px) {
  const double length_m = round_length_m((v.box.max.x - v.box.min.x) / 5.0);
  const double length_px = length_m * v.scale;
  char label[32];
  std::snprintf(label, sizeof label, "%g m", length_m);
  select_font(cr, CAIRO_FONT_WEIGHT_NORMAL, font_px);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, label, &ext);

  // In the header band, right-aligned, clear of the arena's walls.
  const double pad = 0.8 * font_px;
  const double tick_px = 0.4 * font_px;
  const double x1 = v.width_px - pad;
  const double x0 = x1 - length_px;
  const double y = v.top_px > 0.0 ? v.top_px - 0.45 * font_px : v.height_px - pad;
  const double bar_px = std::max(2.0, 0.15 * font_px);
  cairo_move_to(cr, x0, y - tick_px);
  cairo_line_to(cr, x0, y);
  cairo_line_to(cr, x1, y);
  cairo_line_to(cr, x1, y - tick_px);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
  set_colour(cr, kWhite, 0.9);
  cairo_set_line_width(cr, bar_px + halo_px(font_px));
  cairo_stroke_preserve(cr);
  set_colour(cr, kText);
  cairo_set_line_width(cr, bar_px);
  cairo_stroke(cr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);

  const Vec2 label_at{0.5 * (x0 + x1) - (ext.x_bearing + 0.5 * ext.width), y - tick_px - 0.3 * font_px};
  show_text(cr, label_at, label, font_px);
}

// Title and time stamp on one line in the header band.
void draw_caption(cairo_t* cr, const Scene& scene, const View& v, double font_px) {
  char stamp[64];
  std::snprintf(stamp, sizeof stamp, "t = %.1f s", scene.time_s);
  const double pad = 0.8 * font_px;
  const double baseline = v.top_px > 0.0 ? v.top_px - 0.7 * font_px : pad + font_px;
  double x = pad;
  if (!scene.title.empty()) {
    select_font(cr, CAIRO_FONT_WEIGHT_BOLD, font_px);
    show_text(cr, {x, baseline}, scene.title.c_str(), font_px);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, scene.title.c_str(), &ext);
    x += ext.x_advance + 1.2 * font_px;
  }
  select_font(cr, CAIRO_FONT_WEIGHT_NORMAL, font_px);
  show_text(cr, {x, baseline}, stamp, font_px);
}

void draw_scene(cairo_t* cr, const Scene& scene, const View& v, const Layers& layers) {
  set_colour(cr, kWhite);
  cairo_paint(cr);

  const world::World& world = *scene.world;
  if (world.map()) draw_map(cr, v, *world.map());
  draw_obstacles(cr, v, world);
  if (world.bounds()) draw_bounds(cr, v, *world.bounds());

  std::vector<Rgb> colours;
  colours.reserve(scene.robots.size());
  int palette_index = 0;
  for (const RobotTrack& r : scene.robots) colours.push_back(robot_colour(r.role, palette_index));

  // Trails first so no trail crosses a robot; goals last so a robot that
  // arrived does not hide where exactly its goal was.
  const bool crowded = scene.robots.size() > kCrowd;
  if (layers.trails) {
    for (std::size_t i = 0; i < scene.robots.size(); ++i) draw_trail(cr, v, scene.robots[i], colours[i], crowded);
  }
  if (layers.beams) draw_beams(cr, v, scene, colours);
  if (layers.links) draw_links(cr, v, scene);
  for (std::size_t i = 0; i < scene.robots.size(); ++i) draw_robot(cr, v, scene.robots[i], colours[i], crowded);
  if (layers.goals) {
    for (const GoalMark& g : scene.goals) draw_goal(cr, v, g);
  }

  if (layers.scale_bar) draw_scale_bar(cr, v, v.font_px);
  if (layers.caption) draw_caption(cr, scene, v, v.font_px);
}

}  // namespace

geometry::Vec2 world_to_pixel(const Scene& scene, const ImageOptions& opt, geometry::Vec2 world_point) {
  return make_view(scene, opt).to_px(world_point);
}

int header_height_px(const ImageOptions& opt) {
  if (!opt.layers.caption && !opt.layers.scale_bar) return 0;
  return static_cast<int>(std::lround(2.4 * font_for(opt)));
}

std::optional<ImageFormat> format_from_extension(const std::string& path) {
  auto ends_with = [&path](const char* ext) {
    const std::string e(ext);
    if (path.size() < e.size()) return false;
    return std::equal(e.rbegin(), e.rend(), path.rbegin(),
                      [](char a, char b) { return a == std::tolower(static_cast<unsigned char>(b)); });
  };
  if (ends_with(".png")) return ImageFormat::png;
  if (ends_with(".svg")) return ImageFormat::svg;
  if (ends_with(".pdf")) return ImageFormat::pdf;
  return std::nullopt;
}

namespace {

// Refuses options out of range: std::invalid_argument, `what` first.
void check_options(const Scene& scene, const ImageOptions& opt, const std::string& what) {
  assert(scene.world != nullptr);
  const auto refuse = [&](const std::string& why) { throw std::invalid_argument(what + why); };
  if (scene.world == nullptr) refuse("the scene has no world");
  if (opt.width_px < 1 || opt.width_px > kMaxSidePx || opt.max_height_px < 1 || opt.max_height_px > kMaxSidePx) {
    refuse("image width and height must be in [1, " + std::to_string(kMaxSidePx) + "] pixels");
  }
  if (!std::isfinite(opt.margin_m) || opt.margin_m < 0.0) refuse("the margin must be finite and >= 0");
  if (opt.view_box && !(opt.view_box->min.x < opt.view_box->max.x && opt.view_box->min.y < opt.view_box->max.y)) {
    refuse("the view box must have min below max");
  }
}

// Draws onto a fresh surface of the view's size and checks cairo's sticky
// error status once afterwards; each caller says what a failure means.
cairo_status_t draw_on(cairo_surface_t* surface, const Scene& scene, const View& v, const Layers& layers) {
  if (const cairo_status_t st = cairo_surface_status(surface); st != CAIRO_STATUS_SUCCESS) return st;
  const ContextPtr cr(cairo_create(surface));
  if (const cairo_status_t st = cairo_status(cr.get()); st != CAIRO_STATUS_SUCCESS) return st;
  draw_scene(cr.get(), scene, v, layers);
  return cairo_status(cr.get());
}

}  // namespace

void write_image(const Scene& scene, const std::string& path, ImageFormat format, const ImageOptions& opt) {
  const char* kind = format == ImageFormat::png ? "PNG" : format == ImageFormat::svg ? "SVG" : "PDF";
  const std::string what = std::string("cannot write ") + kind + " image '" + path + "': ";
  check_options(scene, opt, what);
  const View v = make_view(scene, opt);
  io::AtomicFile file(path);
  // A failed write shows as cairo's WRITE_ERROR; the file says why.
  const auto check = [&](cairo_status_t st) {
    if (st == CAIRO_STATUS_SUCCESS) return;
    file.check();
    throw io::FileError(what + cairo_status_to_string(st));
  };
  if (format == ImageFormat::png) {
    const SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, v.width_px, v.height_px));
    check(draw_on(surface.get(), scene, v, opt.layers));
    cairo_surface_flush(surface.get());
    check(cairo_surface_write_to_png_stream(surface.get(), detail::write_to_atomic_file, &file));
  } else {
    // Vector surfaces: one point per pixel of the PNG, written when finished.
    const SurfacePtr surface(
        format == ImageFormat::svg
            ? cairo_svg_surface_create_for_stream(detail::write_to_atomic_file, &file, v.width_px, v.height_px)
            : cairo_pdf_surface_create_for_stream(detail::write_to_atomic_file, &file, v.width_px, v.height_px));
    check(draw_on(surface.get(), scene, v, opt.layers));
    cairo_surface_finish(surface.get());
    check(cairo_surface_status(surface.get()));
  }
  file.commit();
}

void draw_pixels(const Scene& scene, const ImageOptions& opt, PixelBuffer& out) {
  check_options(scene, opt, "cannot draw the picture: ");
  const View v = make_view(scene, opt);
  const SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, v.width_px, v.height_px));
  if (const cairo_status_t st = draw_on(surface.get(), scene, v, opt.layers); st != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(std::string("cannot draw the picture: ") + cairo_status_to_string(st));
  }
  cairo_surface_flush(surface.get());
  out.width = v.width_px;
  out.height = v.height_px;
  out.stride = cairo_image_surface_get_stride(surface.get());
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  out.data.assign(data, data + static_cast<std::size_t>(out.stride) * static_cast<std::size_t>(out.height));
}

void write_png(const Scene& scene, const std::string& path, const ImageOptions& opt) {
  write_image(scene, path, ImageFormat::png, opt);
}

}  // namespace formation::render

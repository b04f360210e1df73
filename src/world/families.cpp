#include "world/families.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "formation/geometry/angle.hpp"
#include "world/generated.hpp"

namespace formation::world {

namespace {

using detail::to_mm;
using geometry::Circle;
using geometry::Polygon;
using geometry::Rect;
using geometry::Vec2;

// ---- geometry

Polygon polygon(std::vector<Vec2> v) {
  for (Vec2& p : v) p = to_mm(p);
  try {
    return geometry::make_polygon(std::move(v));
  } catch (const std::invalid_argument& e) {
    // A family's own shapes are simple by construction: a fault here is ours.
    throw std::logic_error(std::string("world family: a bad polygon: ") + e.what());
  }
}

Polygon box(double x0, double y0, double x1, double y1) { return polygon({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}); }

Rect grown(Rect r, double by) { return {{r.min.x - by, r.min.y - by}, {r.max.x + by, r.max.y + by}}; }

Rect rounded(Rect r) { return {to_mm(r.min), to_mm(r.max)}; }

// ---- trap

std::optional<FamilyLayout> build_trap(const FamilyDraw& d, random::Stream&, const StartRoom& team) {
  const double depth = d["depth"], mouth = d["mouth"], t = d["thickness"];
  const double facing = geometry::deg_to_rad(d["facing"]);
  // The U opening toward +x, its box's centre at the origin.
  const double cx = 0.5 * (depth - t);
  std::vector<Vec2> u = {{-t, -0.5 * mouth - t},   {depth, -0.5 * mouth - t}, {depth, -0.5 * mouth},
                         {0.0, -0.5 * mouth},      {0.0, 0.5 * mouth},        {depth, 0.5 * mouth},
                         {depth, 0.5 * mouth + t}, {-t, 0.5 * mouth + t}};
  const double reach = std::hypot(0.5 * (depth + t), 0.5 * mouth + t);
  FamilyLayout l;
  l.start = {0.0, 0.0};
  const Vec2 centre{d["before"] + reach, d["offset"]};
  l.goal = to_mm(Vec2{centre.x + reach + d["after"], 0.0});
  // Facing 0: the opening toward the start, which is along -x from the trap.
  const double turn = geometry::kPi + facing;
  for (Vec2& p : u) p = centre + geometry::rotate(p - Vec2{cx, 0.0}, turn);
  l.polygons.push_back(polygon(u));
  // The straight line from the start to the goal must meet the trap.
  const Polygon& trap = l.polygons.front();
  bool meets = false;
  for (std::size_t i = 0; i < trap.size() && !meets; ++i) {
    meets = geometry::segments_intersect(trap.edge(i), {l.start, l.goal});
  }
  if (!meets) return std::nullopt;
  const double side = std::max(reach + std::abs(d["offset"]), team.half_width_m) + 1.5;
  l.bounds = rounded({{-1.5 - team.depth_m, -side}, {l.goal.x + 1.5, side}});
  return l;
}

// ---- gap

std::optional<FamilyLayout> build_gap(const FamilyDraw& d, random::Stream& rng, const StartRoom& team) {
  const double w = d["width"], t = d["thickness"], len = d["length"];
  if (w + 0.1 > len) return std::nullopt;
  // The wall along x = 0 from y = 0 to its length, both whole millimetres.
  const double low = to_mm(d["position"] * (len - w));  // the gap's lower edge
  FamilyLayout l;
  if (low > 0.0) l.polygons.push_back(box(-0.5 * t, 0.0, 0.5 * t, low));
  if (low + w < len) l.polygons.push_back(box(-0.5 * t, low + w, 0.5 * t, len));
  const double ys = rng.uniform(0.5, len - 0.5), yg = rng.uniform(0.5, len - 0.5);
  l.start = to_mm(Vec2{-d["start"], ys});
  l.goal = to_mm(Vec2{d["goal"], yg});
  l.heading = geometry::angle_of(l.goal - l.start);
  l.bounds = rounded({{l.start.x - 1.0 - team.depth_m, 0.0}, {l.goal.x + 1.0, len}});
  return l;
}

// ---- rooms

// The team's room in the room is checked where it is placed.
std::optional<FamilyLayout> build_rooms(const FamilyDraw& d, random::Stream& rng, const StartRoom& team) {
  const double door = d["door"], w = d["width"], h = d["height"], t = d["thickness"];
  const int rooms = d.whole("rooms");
  const double pitch = w + 2.0 * t + d["corridor"];
  FamilyLayout l;
  std::vector<Rect> inner;
  std::vector<Vec2> doors;  // each door's middle
  std::string sides;
  for (int i = 0; i < rooms; ++i) {
    const double x0 = i * pitch, y0 = 0.0;
    const double x1 = x0 + w + 2.0 * t, y1 = y0 + h + 2.0 * t;
    inner.push_back({{x0 + t, y0 + t}, {x1 - t, y1 - t}});
    const int side = std::min(3, static_cast<int>(rng.uniform() * 4.0));  // bottom, right, top, left
    const double span = side % 2 == 0 ? w : h;
    if (span < door + 0.1) return std::nullopt;
    const double at = rng.uniform(0.05 + 0.5 * door, span - 0.05 - 0.5 * door);  // the door's middle, along its wall
    sides += "BRTL"[side];
    // Bottom and top span the whole outer width; left and right fit between.
    auto wall_x = [&](double y_lo, double y_hi, bool with_door) {
      if (!with_door) {
        l.polygons.push_back(box(x0, y_lo, x1, y_hi));
        return;
      }
      l.polygons.push_back(box(x0, y_lo, x0 + t + at - 0.5 * door, y_hi));
      l.polygons.push_back(box(x0 + t + at + 0.5 * door, y_lo, x1, y_hi));
    };
    auto wall_y = [&](double x_lo, double x_hi, bool with_door) {
      if (!with_door) {
        l.polygons.push_back(box(x_lo, y0 + t, x_hi, y1 - t));
        return;
      }
      l.polygons.push_back(box(x_lo, y0 + t, x_hi, y0 + t + at - 0.5 * door));
      l.polygons.push_back(box(x_lo, y0 + t + at + 0.5 * door, x_hi, y1 - t));
    };
    wall_x(y0, y0 + t, side == 0);
    wall_y(x1 - t, x1, side == 1);
    wall_x(y1 - t, y1, side == 2);
    wall_y(x0, x0 + t, side == 3);
    doors.push_back(side == 0   ? Vec2{x0 + t + at, y0}
                    : side == 1 ? Vec2{x1, y0 + t + at}
                    : side == 2 ? Vec2{x0 + t + at, y1}
                                : Vec2{x0, y0 + t + at});
  }
  const Rect all{{0.0, 0.0}, {(rooms - 1) * pitch + w + 2.0 * t, h + 2.0 * t}};
  l.bounds = rounded(grown(all, d["margin"]));
  const double keep = team.radius_m + 0.1;
  auto inside = [&](const Rect& r) {
    return Vec2{rng.uniform(r.min.x + keep, r.max.x - keep), rng.uniform(r.min.y + keep, r.max.y - keep)};
  };
  std::optional<Vec2> outside;
  for (int tries = 0; tries < 100 && !outside; ++tries) {
    const Vec2 p = inside(l.bounds);
    if (!grown(all, keep).contains(p)) outside = p;
  }
  if (!outside) return std::nullopt;
  if (rooms == 1) {
    const Vec2 in = inside(inner.front());
    const bool starts_inside = d.whole("inside") == 1;
    l.start = to_mm(starts_inside ? in : *outside);
    l.goal = to_mm(starts_inside ? *outside : in);
  } else {
    l.start = to_mm(inside(inner.front()));
    l.goal = to_mm(inside(inner.back()));
  }
  // Facing the door of the room it starts in, or the first room's door from outside.
  l.heading = geometry::angle_of(doors.front() - l.start);
  l.shape = fmt::format("door{} on the {}", rooms == 1 ? "" : "s", sides);
  return l;
}

// ---- maze

// The corridor: its middle line from the start's end to the goal's, each
// leg `leg` long, turning left or right by 90 degrees at each bend; the
// walls are its sides offset by half the width, thick `thickness`, as
// trapezoids mitred at the bends, and the two ends closed.
std::optional<FamilyLayout> build_corridor(const FamilyDraw& d, random::Stream& rng, const StartRoom& team) {
  const double w = d["width"], t = d["thickness"], leg = d["leg"];
  const int turns = d.whole("turns");
  const double radius = team.radius_m;
  std::vector<Vec2> mid;  // the start, the bends, the goal
  std::vector<Vec2> dirs;
  std::string shape;
  Vec2 p{0.0, 0.0}, dir{1.0, 0.0};
  mid.push_back(p);
  for (int i = 0; i <= turns; ++i) {
    dirs.push_back(dir);
    p = p + leg * dir;
    mid.push_back(p);
    if (i < turns) {
      const bool left = rng.uniform() < 0.5;
      shape += left ? 'L' : 'R';
      dir = left ? Vec2{-dir.y, dir.x} : Vec2{dir.y, -dir.x};
    }
  }
  // Legs that do not meet at a bend must keep a corridor and a wall apart.
  for (std::size_t i = 0; i + 1 < mid.size(); ++i) {
    for (std::size_t j = i + 2; j + 1 < mid.size(); ++j) {
      const geometry::Segment a{mid[i], mid[i + 1]}, b{mid[j], mid[j + 1]};
      const double apart = std::min({geometry::distance(a, b.a), geometry::distance(a, b.b), geometry::distance(b, a.a),
                                     geometry::distance(b, a.b)});
      if (geometry::segments_intersect(a, b) || apart < w + t + 0.05) return std::nullopt;
    }
  }
  // Room behind the start for the team, and 1 m beyond the goal.
  std::vector<Vec2> line = mid;
  line.front() = mid.front() - (team.depth_m + 0.3) * dirs.front();
  line.back() = mid.back() + (1.0 + radius) * dirs.back();
  FamilyLayout l;
  const std::size_t n = line.size();
  for (const double s : {1.0, -1.0}) {  // the left side, then the right
    auto offset = [&](std::size_t k, double by) {
      const Vec2 n_in = k == 0 ? dirs.front() : dirs[k - 1];
      const Vec2 n_out = k + 1 == n ? dirs.back() : dirs[k];
      const Vec2 left_in{-n_in.y, n_in.x}, left_out{-n_out.y, n_out.x};
      // At a right-angle bend the offset lines meet at the sum of the two normals.
      const Vec2 normal = (k == 0 || k + 1 == n) ? (k == 0 ? left_out : left_in) : left_in + left_out;
      return line[k] + (s * by) * normal;
    };
    for (std::size_t k = 0; k + 1 < n; ++k) {
      l.polygons.push_back(
          polygon({offset(k, 0.5 * w), offset(k + 1, 0.5 * w), offset(k + 1, 0.5 * w + t), offset(k, 0.5 * w + t)}));
    }
  }
  auto cap = [&](Vec2 at, Vec2 outward) {
    const Vec2 side{-outward.y, outward.x};
    const double half = 0.5 * w + t;
    l.polygons.push_back(
        polygon({at + half * side, at - half * side, at - half * side + t * outward, at + half * side + t * outward}));
  };
  cap(line.front(), -1.0 * dirs.front());
  cap(line.back(), dirs.back());
  Rect ext{{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()},
           {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}};
  for (const Polygon& poly : l.polygons) {
    const Rect b = poly.bounds();
    ext = {{std::min(ext.min.x, b.min.x), std::min(ext.min.y, b.min.y)},
           {std::max(ext.max.x, b.max.x), std::max(ext.max.y, b.max.y)}};
  }
  l.bounds = rounded(ext);
  l.start = to_mm(mid.front());
  l.goal = to_mm(mid.back());
  l.heading = geometry::angle_of(dirs.front());
  l.shape = "bends " + shape;
  return l;
}

// A perfect maze (one way between any two cells) on an n x n grid of cells
// of the corridor's width plus a wall, carved by a depth-first walk; walls
// centred on the cells' sides, so every corridor is `width` wide.
std::optional<FamilyLayout> build_grid_maze(const FamilyDraw& d, random::Stream& rng, const StartRoom&) {
  const int n = d.whole("cells");
  const double t = d["thickness"], c = d["width"] + t;
  // open_east[i][j]: no wall between (i, j) and (i + 1, j); open_north likewise.
  std::vector<std::uint8_t> open_east(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0),
      open_north(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0);
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0);
  auto at = [n](int i, int j) {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(n) + static_cast<std::size_t>(i);
  };
  std::vector<std::pair<int, int>> stack = {{0, 0}};
  seen[at(0, 0)] = 1;
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    std::array<std::pair<int, int>, 4> next{};
    int count = 0;
    for (const auto& [di, dj] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
      const int a = i + di, b = j + dj;
      if (a >= 0 && b >= 0 && a < n && b < n && !seen[at(a, b)]) next[static_cast<std::size_t>(count++)] = {a, b};
    }
    if (count == 0) {
      stack.pop_back();
      continue;
    }
    const auto pick = next[static_cast<std::size_t>(std::min(count - 1, static_cast<int>(rng.uniform() * count)))];
    const auto [a, b] = pick;
    if (a != i) {
      open_east[at(std::min(a, i), j)] = 1;
    } else {
      open_north[at(i, std::min(b, j))] = 1;
    }
    seen[at(a, b)] = 1;
    stack.push_back(pick);
  }
  FamilyLayout l;
  const double h = 0.5 * t;
  // Outer walls, then the inner ones left standing.
  const double side = n * c;
  l.polygons.push_back(box(-h, -h, side + h, h));
  l.polygons.push_back(box(-h, side - h, side + h, side + h));
  l.polygons.push_back(box(-h, h, h, side - h));
  l.polygons.push_back(box(side - h, h, side + h, side - h));
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (i + 1 < n && !open_east[at(i, j)])
        l.polygons.push_back(box((i + 1) * c - h, j * c - h, (i + 1) * c + h, (j + 1) * c + h));
      if (j + 1 < n && !open_north[at(i, j)])
        l.polygons.push_back(box(i * c - h, (j + 1) * c - h, (i + 1) * c + h, (j + 1) * c + h));
    }
  }
  l.bounds = rounded({{-h, -h}, {side + h, side + h}});
  l.start = to_mm(Vec2{0.5 * c, 0.5 * c});
  l.goal = to_mm(Vec2{side - 0.5 * c, side - 0.5 * c});
  l.heading = open_east[at(0, 0)] ? 0.0 : 0.5 * geometry::kPi;
  l.shape = fmt::format("a perfect maze of {} x {} cells", n, n);
  return l;
}

std::optional<FamilyLayout> build_maze(const FamilyDraw& d, random::Stream& rng, const StartRoom& team) {
  return d.whole("grid") == 1 ? build_grid_maze(d, rng, team) : build_corridor(d, rng, team);
}

// ---- clutter

// Obstacles are this far apart at least [m] (their circumscribed circles),
// and placement gives up after this many draws in a row find no room.
constexpr double kClutterApart = 0.05;
constexpr int kClutterMisses = 2000;

std::optional<FamilyLayout> build_clutter(const FamilyDraw& d, random::Stream& rng, const StartRoom& team) {
  const double len = d["length"], width = d["width"], size = d["size"];
  const Rect field{{1.0, -0.5 * width}, {len - 1.0, 0.5 * width}};
  const double field_area = (field.max.x - field.min.x) * width;
  const double target = d["cover"] * field_area;
  FamilyLayout l;
  l.start = to_mm(Vec2{0.0, rng.uniform(-0.25 * width, 0.25 * width)});
  l.goal = to_mm(Vec2{len, rng.uniform(-0.25 * width, 0.25 * width)});
  l.heading = geometry::angle_of(l.goal - l.start);
  l.bounds = rounded({{-1.0 - team.depth_m, field.min.y - 1.0}, {len + 1.0, field.max.y + 1.0}});
  std::vector<Circle> placed;  // every obstacle's circumscribed circle
  double covered = 0.0;
  int misses = 0;
  while (target - covered > 1e-4 && misses < kClutterMisses) {
    const bool disc = rng.uniform() < 0.5;
    const int vertices = 3 + std::min(3, static_cast<int>(rng.uniform() * 4.0));
    double r = 0.5 * rng.uniform(0.5 * size, size);
    const Vec2 c{rng.uniform(field.min.x + r, field.max.x - r), rng.uniform(field.min.y + r, field.max.y - r)};
    // Vertices on the circle, evenly spaced, each moved by up to a quarter
    // of the spacing: a convex polygon.
    std::vector<double> angles;
    angles.reserve(static_cast<std::size_t>(vertices));
    const double spacing = geometry::kTwoPi / vertices, phase = rng.uniform() * spacing;
    for (int k = 0; k < vertices; ++k) angles.push_back(phase + k * spacing + (rng.uniform() - 0.5) * 0.5 * spacing);
    if (c.x - r < field.min.x || c.x + r > field.max.x || c.y - r < field.min.y || c.y + r > field.max.y) {
      ++misses;
      continue;
    }
    const bool room = std::all_of(placed.begin(), placed.end(), [&](const Circle& o) {
      return distance(o.center, c) >= o.radius + r + kClutterApart;
    });
    if (!room) {
      ++misses;
      continue;
    }
    misses = 0;
    auto area_at = [&](double radius) {
      if (disc) return geometry::kPi * radius * radius;
      std::vector<Vec2> v;
      v.reserve(angles.size());
      for (const double a : angles) v.push_back(radius * geometry::unit(a));
      return std::abs(geometry::signed_area(v));
    };
    // The last one is shrunk to the area still missing.
    const double full = area_at(r);
    if (covered + full > target) r *= std::sqrt((target - covered) / full);
    if (r < 0.05) break;
    if (disc) {
      const Circle circle{to_mm(c), to_mm(r)};
      l.circles.push_back(circle);
      covered += geometry::kPi * circle.radius * circle.radius;
    } else {
      std::vector<Vec2> v;
      v.reserve(angles.size());
      for (const double a : angles) v.push_back(c + r * geometry::unit(a));
      l.polygons.push_back(polygon(v));
      covered += std::abs(geometry::signed_area(l.polygons.back().vertices()));
    }
    placed.push_back({c, r});
  }
  // The cover asked for, to within a hundredth of a square metre.
  if (std::abs(covered - target) > 0.01) return std::nullopt;
  l.shape = fmt::format("{} discs and {} polygons covering {:.1f} %", l.circles.size(), l.polygons.size(),
                        100.0 * covered / field_area);
  return l;
}

// ---- cave

constexpr double kCaveCell = 0.1;  // bitmap cell [m]

std::optional<FamilyLayout> build_cave(const FamilyDraw& d, random::Stream& rng, const StartRoom&) {
  const double side = d["size"], feature = d["feature"];
  const int n = std::max(8, static_cast<int>(std::lround(side / kCaveCell)));
  const int m = static_cast<int>(std::ceil(side / feature)) + 1;  // automaton cells on a side
  const std::vector<std::uint8_t> rock = detail::cave_automaton(m, d["fill"], rng);
  auto rock_at = [&](int i, int j) {
    return i < 0 || j < 0 || i >= m || j >= m
               ? 1
               : rock[static_cast<std::size_t>(j) * static_cast<std::size_t>(m) + static_cast<std::size_t>(i)];
  };
  // The automaton interpolated bilinearly to the bitmap and cut at one
  // half: walls that run smoothly instead of along the automaton's cells.
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(n * n));
  const double per = static_cast<double>(m - 1) / n;
  for (int row = 0; row < n; ++row) {
    for (int col = 0; col < n; ++col) {
      const double u = (col + 0.5) * per, v = (row + 0.5) * per;
      const int i = std::min(m - 2, static_cast<int>(u)), j = std::min(m - 2, static_cast<int>(v));
      const double fu = u - i, fv = v - j;
      const double value = (1 - fu) * (1 - fv) * rock_at(i, j) + fu * (1 - fv) * rock_at(i + 1, j) +
                           (1 - fu) * fv * rock_at(i, j + 1) + fu * fv * rock_at(i + 1, j + 1);
      const bool edge = row == 0 || col == 0 || row == n - 1 || col == n - 1;  // the cave's own wall
      cells[static_cast<std::size_t>(row) * static_cast<std::size_t>(n) + static_cast<std::size_t>(col)] =
          edge || value >= 0.5 ? 1 : 0;
    }
  }
  FamilyLayout l;
  // n / 10.0 and n / 20.0 are the doubles nearest their decimals, which the writer writes.
  const double extent = n / 10.0, half = n / 20.0;
  l.map = OccupancyMap(n, n, std::move(cells), {-half, -half}, {extent, extent});
  l.bounds = {{-half, -half}, {half, half}};
  l.ends_in_largest_region = true;
  return l;
}

}  // namespace

double FamilyDraw::operator[](std::string_view name) const {
  for (const auto& [n, v] : values) {
    if (n == name) return v;
  }
  throw std::logic_error(fmt::format("world family: no parameter '{}'", name));
}

std::optional<FamilyLayout> lay_out_family(std::string_view family, const FamilyDraw& d, random::Stream& rng,
                                           const StartRoom& room) {
  if (family == "trap") return build_trap(d, rng, room);
  if (family == "gap") return build_gap(d, rng, room);
  if (family == "rooms") return build_rooms(d, rng, room);
  if (family == "maze") return build_maze(d, rng, room);
  if (family == "clutter") return build_clutter(d, rng, room);
  if (family == "cave") return build_cave(d, rng, room);
  throw std::logic_error(fmt::format("world family: no family '{}'", family));
}

}  // namespace formation::world

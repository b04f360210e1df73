#include "formation/scenario/world_families.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "formation/formation/shapes.hpp"
#include "formation/geometry/angle.hpp"
#include "formation/geometry/shapes.hpp"
#include "formation/robot/robot_model.hpp"
#include "formation/scenario/standard_world.hpp"
#include "formation/world/occupancy_map.hpp"
#include "formation/world/path_search.hpp"
#include "formation/world/world.hpp"
#include "random/stream.hpp"
#include "world/generated.hpp"

namespace formation::scenario {

namespace {

using geometry::Circle;
using geometry::Polygon;
using geometry::Rect;
using geometry::Vec2;
using world::detail::to_mm;

// ---- the families and their parameters (docs/worlds.md, "Families")

constexpr FamilyParam kTrapParams[] = {
    {"depth", "m", "the pocket's depth inside", 1.0, 4.0, 0.5, 10.0},
    {"mouth", "m", "the pocket's width inside, its opening", 1.5, 5.0, 0.6, 10.0},
    {"thickness", "m", "its walls' thickness", 0.1, 0.3, 0.05, 1.0},
    {"facing", "deg", "where the opening faces: 0 the start, 90 or -90 sideways, 180 away", -180.0, 180.0, -180.0,
     180.0},
    {"offset", "m", "the trap's centre to the left of the start-goal line", -0.3, 0.3, -1.0, 1.0},
    {"before", "m", "from the start to the trap's circumscribed circle", 2.0, 4.0, 1.0, 20.0},
    {"after", "m", "from the trap's circumscribed circle to the goal", 2.0, 4.0, 1.0, 20.0},
};
constexpr FamilyParam kGapParams[] = {
    {"width", "m", "the gap's width", 0.6, 2.0, 0.3, 10.0},
    {"position", "", "where the gap is along the wall: 0 at its lower end, 1 at its upper end", 0.0, 1.0, 0.0, 1.0},
    {"thickness", "m", "the wall's thickness", 0.1, 0.3, 0.05, 1.0},
    {"length", "m", "the wall's length, bound to bound: the arena's height", 6.0, 12.0, 3.0, 50.0},
    {"start", "m", "the start's distance from the wall", 1.0, 4.0, 0.5, 20.0},
    {"goal", "m", "the goal's distance from the wall, on the other side", 1.0, 4.0, 0.5, 20.0},
};
constexpr FamilyParam kRoomsParams[] = {
    {"door", "m", "the door's width (each room has one, on any wall)", 0.8, 1.6, 0.5, 5.0},
    {"width", "m", "a room's width inside", 3.0, 6.0, 1.5, 20.0},
    {"height", "m", "a room's height inside", 3.0, 6.0, 1.5, 20.0},
    {"thickness", "m", "the walls' thickness", 0.1, 0.3, 0.05, 1.0},
    {"rooms", "", "rooms in a row; with two or more the robot goes from the first to the last", 1.0, 1.0, 1.0, 8.0,
     true},
    {"inside", "", "one room: 1 the robot starts inside and the goal is outside, 0 the reverse", 0.0, 1.0, 0.0, 1.0,
     true},
    {"corridor", "m", "the free width between two rooms", 1.0, 2.0, 0.6, 10.0},
    {"margin", "m", "the free band round the rooms, to the arena's walls", 1.5, 3.0, 0.6, 20.0},
};
constexpr FamilyParam kMazeParams[] = {
    {"width", "m", "the corridors' width", 1.2, 2.5, 0.6, 10.0},
    {"turns", "", "the corridor's bends, each left or right (L, S and U shapes)", 1.0, 4.0, 1.0, 12.0, true},
    {"leg", "m", "the straight length between two bends, along the middle", 3.0, 6.0, 1.0, 30.0},
    {"thickness", "m", "the walls' thickness", 0.1, 0.3, 0.05, 1.0},
    {"grid", "", "1: a perfect maze on a square grid instead of one corridor", 0.0, 0.0, 0.0, 1.0, true},
    {"cells", "", "the grid maze's cells on a side (start and goal in opposite corners)", 4.0, 7.0, 2.0, 20.0, true},
};
constexpr FamilyParam kClutterParams[] = {
    {"cover", "", "the fraction of the field the obstacles cover", 0.05, 0.2, 0.0, 0.4},
    {"length", "m", "from the start to the goal, along the field", 6.0, 12.0, 3.0, 50.0},
    {"width", "m", "the field's width across", 4.0, 8.0, 2.0, 50.0},
    {"size", "m", "the largest obstacle's diameter (each is drawn from half of it to all of it)", 0.4, 1.2, 0.1, 5.0},
};
constexpr FamilyParam kCaveParams[] = {
    {"size", "m", "the cave's side (a square bitmap of 0.1 m cells)", 8.0, 14.0, 4.0, 40.0},
    {"fill", "", "the chance a cell of the automaton starts as rock", 0.42, 0.48, 0.3, 0.6},
    {"feature", "m", "the automaton's cell: the scale of the rock and the passages", 0.8, 1.2, 0.4, 3.0},
};

constexpr WorldFamily kFamilies[] = {
    {"trap", "a C-shaped pocket across the straight line from the start to the goal, open any way", kTrapParams},
    {"gap", "a wall across the whole arena with one gap in it; start and goal on either side", kGapParams},
    {"rooms", "rooms with one door each: from inside to outside, the reverse, or room to room", kRoomsParams},
    {"maze", "a corridor of L, S and U bends from one end to the other, or a perfect grid maze", kMazeParams},
    {"clutter", "random convex polygons and discs covering a field between the start and the goal", kClutterParams},
    {"cave", "a cellular-automaton cave bitmap; start and goal at its two ends", kCaveParams},
};

// ---- numbers

// Coordinates are whole millimetres, as the standard worlds' are
// (world::detail::to_mm).

// Starts, goals and every robot of a team keep this much more than the
// certificate's margin from everything, and twice it from each other [m].
constexpr double kPlaceClear = 0.05;
constexpr double kGoalTolerance = 0.2;  // the thesis' formation and swarm runs
constexpr double kMaxTime = 600.0;
// Swarm members start on a triangular lattice of this spacing round the
// start [m]: a footprint and 0.22 m.
constexpr double kSwarmSpacing = 0.6;
// Their goals are on one of this spacing round the goal [m]. An arrived
// member stops where it arrived (thesis ch. 10), anywhere within the
// tolerance of its goal; between two so stopped a footprint and 0.24 m
// still pass, so no goal is walled in by its neighbours' (the joint
// certificate, goals_open, checks it against the world too).
constexpr double kSwarmGoalSpacing = 1.4;

// One random stream per draw: sensing's placement purpose, with the draw
// in the robot-id slot under a tag of its own, so no family's numbers are
// the standard worlds' (whose slot holds attempt << 8 | use, small).
random::Stream draw_stream(std::uint64_t seed, std::size_t draw) {
  constexpr std::uint64_t kTag = 0x46414d494c590000ULL;  // "FAMILY"
  return {seed, kTag | (static_cast<std::uint64_t>(draw) << 8), static_cast<std::uint64_t>(random::Purpose::placement)};
}

// ---- the parameters of one draw

struct Drawn {
  std::vector<std::pair<std::string, double>> values;
  double operator[](std::string_view name) const {
    for (const auto& [n, v] : values) {
      if (n == name) return v;
    }
    throw std::logic_error(fmt::format("world family: no parameter '{}'", name));
  }
  int whole(std::string_view name) const { return static_cast<int>(std::lround((*this)[name])); }
};

ParamRange range_of(const FamilyParam& p, const FamilyOptions& o) {
  const auto given = o.params.find(p.name);
  return given != o.params.end() ? given->second : ParamRange{p.default_min, p.default_max};
}

// Every parameter drawn, in the family's order, whether fixed or not, so
// each draw uses the same numbers of the stream; lengths to the
// millimetre, angles to the tenth of a degree, fractions to 1e-4.
Drawn draw_params(const WorldFamily& f, const FamilyOptions& o, random::Stream& rng) {
  Drawn d;
  for (const FamilyParam& p : f.params) {
    const ParamRange r = range_of(p, o);
    const double u = rng.uniform();
    double v = 0.0;
    if (p.integer) {
      v = std::min(r.max, r.min + std::floor(u * (r.max - r.min + 1.0)));
    } else {
      v = r.min + u * (r.max - r.min);
      const double step = p.unit == "m" ? 1e-3 : p.unit == "deg" ? 0.1 : 1e-4;
      v = std::clamp(std::round(v / step) * step, r.min, r.max);
    }
    d.values.emplace_back(std::string(p.name), v);
  }
  return d;
}

// ---- the team

struct Team {
  Travellers kind = Travellers::single;
  std::size_t robots = 1;
  std::vector<formation::Slot> slots;  // a formation's followers'
  double depth_m = 0.0;                // from the leader's centre to the back of the last footprint, along its heading
  double half_width_m = 0.0;           // from its centre line to the side of the widest footprint
};

Team make_team(const FamilyOptions& o, double radius) {
  Team t;
  t.kind = o.travellers;
  t.robots = o.robots;
  const formation::FormationParams defaults;
  if (t.kind == Travellers::v) t.slots = formation::v_slots(o.robots - 1, defaults.spacing_m, defaults.angle_rad);
  if (t.kind == Travellers::platoon) t.slots = formation::platoon_slots(o.robots - 1, defaults.spacing_m);
  t.depth_m = radius;
  t.half_width_m = radius;
  for (const formation::Slot& s : t.slots) {
    const Vec2 p = formation::slot_position({{0.0, 0.0}, 0.0}, s);
    t.depth_m = std::max(t.depth_m, -p.x + radius);
    t.half_width_m = std::max(t.half_width_m, std::abs(p.y) + radius);
  }
  if (t.kind == Travellers::swarm) {
    // About the disc the members' lattice fills round the start.
    const double across = std::sqrt(static_cast<double>(o.robots)) * kSwarmSpacing;
    t.depth_m = std::max(t.depth_m, 0.5 * across + radius);
    t.half_width_m = t.depth_m;
  }
  return t;
}

// ---- geometry

Polygon polygon(std::vector<Vec2> v) {
  for (Vec2& p : v) p = to_mm(p);
  // A family's own shapes are simple by construction: a fault here is ours.
  auto poly = geometry::try_make_polygon(std::move(v));
  if (!poly) throw std::logic_error("world family: a polygon that is not simple");
  return *poly;
}

Polygon box(double x0, double y0, double x1, double y1) { return polygon({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}); }

Rect grown(Rect r, double by) { return {{r.min.x - by, r.min.y - by}, {r.max.x + by, r.max.y + by}}; }

Rect rounded(Rect r) { return {to_mm(r.min), to_mm(r.max)}; }

// What a family's builder lays out: the world, where the team starts and
// which way it faces, and where it goes.
struct Layout {
  std::vector<Polygon> polygons;
  std::vector<Circle> circles;
  Rect bounds;
  std::optional<world::OccupancyMap> map;
  Vec2 start;
  double heading = 0.0;  // [rad]
  Vec2 goal;
  // The cave's ends are chosen from its largest free region, once its
  // free space is known: the start in this band of x, the goal in that.
  bool ends_in_largest_region = false;
  std::string shape;  // what the draw made beyond its parameters ("turns LRL")
};

// ---- trap

std::optional<Layout> build_trap(const Drawn& d, random::Stream&, const Team& team) {
  const double depth = d["depth"], mouth = d["mouth"], t = d["thickness"];
  const double facing = geometry::deg_to_rad(d["facing"]);
  // The U opening toward +x, its box's centre at the origin.
  const double cx = 0.5 * (depth - t);
  std::vector<Vec2> u = {{-t, -0.5 * mouth - t},   {depth, -0.5 * mouth - t}, {depth, -0.5 * mouth},
                         {0.0, -0.5 * mouth},      {0.0, 0.5 * mouth},        {depth, 0.5 * mouth},
                         {depth, 0.5 * mouth + t}, {-t, 0.5 * mouth + t}};
  const double reach = std::hypot(0.5 * (depth + t), 0.5 * mouth + t);
  Layout l;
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

std::optional<Layout> build_gap(const Drawn& d, random::Stream& rng, const Team& team) {
  const double w = d["width"], t = d["thickness"], len = d["length"];
  if (w + 0.1 > len) return std::nullopt;
  // The wall along x = 0 from y = 0 to its length, both whole millimetres.
  const double low = to_mm(d["position"] * (len - w));  // the gap's lower edge
  Layout l;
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
std::optional<Layout> build_rooms(const Drawn& d, random::Stream& rng, const Team&) {
  const double door = d["door"], w = d["width"], h = d["height"], t = d["thickness"];
  const int rooms = d.whole("rooms");
  const double pitch = w + 2.0 * t + d["corridor"];
  Layout l;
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
  const double keep = robot::x80().radius_m + 0.1;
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
std::optional<Layout> build_corridor(const Drawn& d, random::Stream& rng, const Team& team) {
  const double w = d["width"], t = d["thickness"], leg = d["leg"];
  const int turns = d.whole("turns");
  const double radius = robot::x80().radius_m;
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
  Layout l;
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
std::optional<Layout> build_grid_maze(const Drawn& d, random::Stream& rng, const Team&) {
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
  Layout l;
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

std::optional<Layout> build_maze(const Drawn& d, random::Stream& rng, const Team& team) {
  return d.whole("grid") == 1 ? build_grid_maze(d, rng, team) : build_corridor(d, rng, team);
}

// ---- clutter

// Obstacles are this far apart at least [m] (their circumscribed circles),
// and placement gives up after this many draws in a row find no room.
constexpr double kClutterApart = 0.05;
constexpr int kClutterMisses = 2000;

std::optional<Layout> build_clutter(const Drawn& d, random::Stream& rng, const Team& team) {
  const double len = d["length"], width = d["width"], size = d["size"];
  const Rect field{{1.0, -0.5 * width}, {len - 1.0, 0.5 * width}};
  const double field_area = (field.max.x - field.min.x) * width;
  const double target = d["cover"] * field_area;
  Layout l;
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

std::optional<Layout> build_cave(const Drawn& d, random::Stream& rng, const Team&) {
  const double side = d["size"], feature = d["feature"];
  const int n = std::max(8, static_cast<int>(std::lround(side / kCaveCell)));
  const int m = static_cast<int>(std::ceil(side / feature)) + 1;  // automaton cells on a side
  const std::vector<std::uint8_t> rock = world::detail::cave_automaton(m, d["fill"], rng);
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
  Layout l;
  // n / 10.0 and n / 20.0 are the doubles nearest their decimals, which the writer writes.
  const double extent = n / 10.0, half = n / 20.0;
  l.map = world::OccupancyMap(n, n, std::move(cells), {-half, -half}, {extent, extent});
  l.bounds = {{-half, -half}, {half, half}};
  l.ends_in_largest_region = true;
  return l;
}

using Builder = std::optional<Layout> (*)(const Drawn&, random::Stream&, const Team&);

Builder builder_of(std::string_view family) {
  if (family == "trap") return build_trap;
  if (family == "gap") return build_gap;
  if (family == "rooms") return build_rooms;
  if (family == "maze") return build_maze;
  if (family == "clutter") return build_clutter;
  return build_cave;
}

// ---- the team placed and certified

struct Certified {
  std::vector<RobotSpec> robots;
  std::vector<world::Path> paths;
  std::optional<sim::Goal> goal;  // the common goal, when there is one
};

// Points of a triangular lattice of `spacing` round `centre`, nearest
// first, that a footprint fits at (kPlaceClear to spare) and that `centre`
// sees.
std::vector<Vec2> lattice_near(Vec2 centre, double spacing, std::size_t n, const world::FreeSpaceGrid& grid,
                               const world::World& w, double radius) {
  std::vector<std::pair<double, Vec2>> candidates;
  const int k = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n)))) + 3;
  for (int j = -k; j <= k; ++j) {
    for (int i = -k; i <= k; ++i) {
      const Vec2 p = to_mm(centre + Vec2{(i + 0.5 * (j & 1)) * spacing, j * spacing * std::sqrt(0.75)});
      candidates.emplace_back(norm2(p - centre), p);
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Vec2> out;
  for (const auto& [d2, p] : candidates) {
    if (out.size() == n) break;
    if (w.clearance({p, radius}, radius + kFamilyMargin + kPlaceClear) < kFamilyMargin + kPlaceClear) continue;
    if (grid.segment_free(centre, p)) out.push_back(p);
  }
  return out;
}

// The leader's pose: at the start, its heading in whole tenths of a degree.
geometry::Pose2 leader_pose(const Layout& l) {
  const double yaw = std::round(geometry::rad_to_deg(l.heading) * 10.0) / 10.0;
  return {l.start, geometry::wrap_angle(geometry::deg_to_rad(yaw))};
}

// The start and the goal free, and a formation's slots too (the world
// alone tells, before the search's grid is built); nullopt when not.
std::optional<std::vector<Vec2>> formation_starts(const Layout& l, const Team& team, const world::World& w,
                                                  double radius) {
  auto clear = [&](Vec2 p) {
    return w.clearance({p, radius}, radius + kFamilyMargin + kPlaceClear) >= kFamilyMargin + kPlaceClear;
  };
  if (!clear(l.start) || !clear(l.goal)) return std::nullopt;
  std::vector<Vec2> starts{l.start};
  const geometry::Pose2 leader = leader_pose(l);
  for (const formation::Slot& s : team.slots) {
    const Vec2 p = to_mm(formation::slot_position(leader, s));
    if (!clear(p)) return std::nullopt;
    for (const Vec2& q : starts) {
      if (distance(p, q) < 2.0 * radius + kPlaceClear) return std::nullopt;
    }
    starts.push_back(p);
  }
  return starts;
}

std::optional<Certified> place_team(const Layout& l, const Team& team, const world::World& w,
                                    const world::FreeSpaceGrid& grid, double radius) {
  Certified c;
  std::vector<Vec2> starts, goals;
  const geometry::Pose2 leader = leader_pose(l);
  if (team.kind == Travellers::swarm) {
    if (!formation_starts(l, Team{}, w, radius)) return std::nullopt;
    starts = lattice_near(l.start, kSwarmSpacing, team.robots, grid, w, radius);
    goals = lattice_near(l.goal, kSwarmGoalSpacing, team.robots, grid, w, radius);
    if (starts.size() < team.robots || goals.size() < team.robots) return std::nullopt;
  } else {
    auto in_slots = formation_starts(l, team, w, radius);
    if (!in_slots) return std::nullopt;
    starts = std::move(*in_slots);
    goals.assign(starts.size(), l.goal);
    c.goal = sim::Goal{l.goal, kGoalTolerance};
  }
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const auto path = grid.shortest_path(starts[i], goals[i]);
    if (!path) return std::nullopt;
    RobotSpec r;
    if (team.kind == Travellers::v || team.kind == Travellers::platoon) {
      r.name = i == 0 ? "leader" : fmt::format("follower{}", i);
    } else {
      r.name = fmt::format("robot{}", i + 1);
    }
    r.pose = {starts[i], leader.theta};
    r.goal = c.goal ? c.goal : std::optional<sim::Goal>(sim::Goal{goals[i], kGoalTolerance});
    // Rounded up to a tenth of a millimetre: still no shorter than the path found.
    r.shortest_path_m = std::ceil(path->length_m * 1e4) / 1e4;
    c.robots.push_back(std::move(r));
    c.paths.push_back(*path);
  }
  return c;
}

// Whether every member of a swarm can reach its goal past the others
// stopped at theirs. An arrived member stops where it arrived, anywhere
// within its goal's tolerance: round each goal, a disc of the footprint
// and the tolerance. A goal is open when a straight way out of its own
// disc, clear of the world and of the others' discs, ends where the
// member's start reaches round all of them.
bool goals_open(const Scenario& s, const Certified& c, const world::FreeSpaceGrid& grid, double radius) {
  std::vector<Circle> circles = s.circles;
  for (const RobotSpec& r : c.robots) circles.push_back({r.goal->position, radius + r.goal->tolerance_m});
  const world::World stopped(s.polygons, std::move(circles), s.bounds, s.map);
  const world::FreeSpaceGrid round(stopped, grid.inflation_m(), grid.cell_m(), grid.region());
  constexpr int kWays = 72;
  for (std::size_t i = 0; i < c.robots.size(); ++i) {
    const RobotSpec& r = c.robots[i];
    const Vec2 g = r.goal->position;
    // The footprint's centre clears a member stopped within `tolerance` of
    // its goal from this far off that goal.
    auto clear = [&](double tolerance) { return radius + tolerance + grid.inflation_m(); };
    const int home = round.component(r.pose.position);
    if (home < 0) return false;
    bool open = false;
    for (int k = 0; k < kWays && !open; ++k) {
      const Vec2 q =
          g + (clear(r.goal->tolerance_m) + 2.0 * grid.cell_m()) * geometry::unit(2.0 * geometry::kPi * k / kWays);
      if (round.component(q) != home || !grid.segment_free(g, q)) continue;
      open = std::none_of(c.robots.begin(), c.robots.end(), [&](const RobotSpec& o) {
        const Vec2 h = o.goal->position;
        return &o != &r &&
               distance(geometry::closest_point(geometry::Segment{g, q}, h), h) < clear(o.goal->tolerance_m);
      });
    }
    if (!open) return false;
  }
  return true;
}

// The cave's ends: the start in the left quarter of its largest free
// region, the goal in the right quarter, drawn among the region's cells.
bool choose_cave_ends(Layout& l, const world::FreeSpaceGrid& grid, random::Stream& rng) {
  int best = -1;
  for (int id = 0; id < grid.component_count(); ++id) {
    if (best < 0 || grid.component_cells(id) > grid.component_cells(best)) best = id;
  }
  if (best < 0) return false;
  const std::vector<Vec2> cells = grid.component_points(best);
  const Rect& b = l.bounds;
  const double quarter = 0.25 * (b.max.x - b.min.x);
  std::vector<Vec2> left, right;
  for (const Vec2& p : cells) {
    if (p.x < b.min.x + quarter) left.push_back(p);
    if (p.x > b.max.x - quarter) right.push_back(p);
  }
  if (left.empty() || right.empty()) return false;
  auto pick = [&](const std::vector<Vec2>& from) {
    return from[std::min(from.size() - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(from.size())))];
  };
  l.start = to_mm(pick(left));
  l.goal = to_mm(pick(right));
  l.heading = geometry::angle_of(l.goal - l.start);
  return true;
}

std::string team_text(const Team& t) {
  switch (t.kind) {
    case Travellers::single:
      return "one X80 (velocity_potential)";
    case Travellers::swarm:
      return fmt::format("a swarm of {} X80s (self_organizing)", t.robots);
    case Travellers::v:
      return fmt::format("a V of {} X80s (leader_follower)", t.robots);
    case Travellers::platoon:
      return fmt::format("a platoon of {} X80s (leader_follower)", t.robots);
  }
  return "";
}

void check_options(const FamilyOptions& o, const WorldFamily& f) {
  for (const auto& [key, r] : o.params) {
    // Named again: the clang that builds the fuzzers cannot capture a
    // structured binding in a lambda.
    const std::string& name = key;
    const auto p = std::find_if(f.params.begin(), f.params.end(), [&](const FamilyParam& q) { return q.name == name; });
    if (p == f.params.end()) {
      std::string known;
      for (const FamilyParam& q : f.params) known += (known.empty() ? "" : ", ") + std::string(q.name);
      throw std::invalid_argument(fmt::format("the {} family has no parameter '{}' (it has {})", f.name, name, known));
    }
    if (!std::isfinite(r.min) || !std::isfinite(r.max) || r.min > r.max) {
      throw std::invalid_argument(fmt::format("{}: the range {}:{} must be finite and run upward", name, r.min, r.max));
    }
    if (r.min < p->limit_min || r.max > p->limit_max) {
      throw std::invalid_argument(fmt::format("{}: {}:{} is outside {} to {}{}", name, r.min, r.max, p->limit_min,
                                              p->limit_max, p->unit.empty() ? "" : " " + std::string(p->unit)));
    }
    if (p->integer && (r.min != std::floor(r.min) || r.max != std::floor(r.max))) {
      throw std::invalid_argument(fmt::format("{} is a whole number: {}:{} is not", name, r.min, r.max));
    }
  }
  const std::size_t n = o.robots;
  if (n > kMaxFamilyRobots) {
    throw std::invalid_argument(fmt::format("a family's world takes at most {} robots (got {})", kMaxFamilyRobots, n));
  }
  switch (o.travellers) {
    case Travellers::single:
      if (n != 1) throw std::invalid_argument(fmt::format("single is one robot (got {}); a swarm takes more", n));
      break;
    case Travellers::swarm:
      if (n < 1) throw std::invalid_argument("a swarm needs at least one robot");
      break;
    case Travellers::v:
    case Travellers::platoon:
      if (n < 2) throw std::invalid_argument("a formation needs a leader and at least one follower (2 robots or more)");
      break;
  }
}

}  // namespace

std::span<const WorldFamily> world_families() { return kFamilies; }

const WorldFamily* find_world_family(std::string_view name) {
  for (const WorldFamily& f : kFamilies) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

std::string_view to_string(Travellers t) {
  switch (t) {
    case Travellers::single:
      return "single";
    case Travellers::swarm:
      return "swarm";
    case Travellers::v:
      return "v";
    case Travellers::platoon:
      return "platoon";
  }
  return "single";
}

std::optional<Travellers> travellers_from(std::string_view name) {
  for (const Travellers t : {Travellers::single, Travellers::swarm, Travellers::v, Travellers::platoon}) {
    if (to_string(t) == name) return t;
  }
  return std::nullopt;
}

Scenario generate_world(const FamilyOptions& o, GenerationReport* report) {
  const WorldFamily* family = find_world_family(o.family);
  if (family == nullptr) {
    std::string known;
    for (const WorldFamily& f : kFamilies) known += (known.empty() ? "" : " | ") + std::string(f.name);
    throw std::invalid_argument(fmt::format("unknown world family '{}' ({})", o.family, known));
  }
  check_options(o, *family);
  const double radius = robot::x80().radius_m;
  const double inflation = radius + kFamilyMargin;
  const Team team = make_team(o, radius);
  const Builder build = builder_of(family->name);
  for (std::size_t draw = 0; draw < kMaxFamilyDraws; ++draw) {
    random::Stream rng = draw_stream(o.seed, draw);
    const Drawn d = draw_params(*family, o, rng);
    std::optional<Layout> l = build(d, rng, team);
    if (!l) continue;
    Scenario s;
    s.polygons = std::move(l->polygons);
    s.circles = std::move(l->circles);
    s.bounds = l->bounds;
    s.map = std::move(l->map);
    const world::World w = s.make_world();
    // A team that does not fit at its start is known before the grid is built.
    if (!l->ends_in_largest_region &&
        !formation_starts(*l, team.kind == Travellers::swarm ? Team{} : team, w, radius)) {
      continue;
    }
    const world::FreeSpaceGrid grid(w, inflation, kFamilyCell, l->bounds);
    if (l->ends_in_largest_region && !choose_cave_ends(*l, grid, rng)) continue;
    std::optional<Certified> c = place_team(*l, team, w, grid, radius);
    if (!c) continue;
    if (team.kind == Travellers::swarm && !goals_open(s, *c, grid, radius)) continue;
    s.robots = std::move(c->robots);
    s.goal = c->goal;
    s.seed = o.seed;
    s.sim = sim::SimConfig{};
    s.sim.dt_s = 0.1;
    s.sim.max_time_s = kMaxTime;
    s.sim.seed = o.seed;
    s.sim.stop = sim::StopCondition::all_arrived;
    s.controller = controller_defaults(team.kind == Travellers::swarm ? ControllerType::self_organizing
                                                                      : ControllerType::velocity_potential);
    // A family's swarm is small (kMaxFamilyRobots): its members navigate
    // with memory, which self_organizing leaves off by default for the
    // cost of swarms of thousands.
    if (team.kind == Travellers::swarm) s.controller.velocity_potential.variant = control::NavigatorVariant::memory;
    if (team.kind == Travellers::v || team.kind == Travellers::platoon) {
      // The run ends when the whole team is in: the leader at the goal and
      // every follower in its slot (the bundled formations end when the
      // leader arrives, as the thesis' runs did).
      s.controller = controller_defaults(ControllerType::leader_follower);
      s.sim.stop = sim::StopCondition::team_arrived;
      s.sim.leader = 0;
      FormationSpec f;
      f.leader = "leader";
      f.params.shape = team.kind == Travellers::v ? formation::ShapeKind::v : formation::ShapeKind::platoon;
      f.params.reconfigure = true;
      s.formation = f;
    }
    std::string values;
    for (std::size_t k = 0; k < d.values.size(); ++k) {
      const std::string_view unit = family->params[k].unit;
      values += fmt::format("{}{} {:g}{}{}", k ? ", " : "", d.values[k].first, d.values[k].second,
                            unit.empty() ? "" : " ", unit);
    }
    double shortest = std::numeric_limits<double>::infinity();
    for (const RobotSpec& r : s.robots) shortest = std::min(shortest, *r.shortest_path_m);
    s.name = fmt::format("worlds/{}-{}", family->name, o.seed);
    s.description = fmt::format("{} world ({}{}), {}; shortest path {:.3f} m; seed {}, draw {}", family->name, values,
                                l->shape.empty() ? "" : "; " + l->shape, team_text(team), shortest, o.seed, draw + 1);
    if (report) {
      report->draws = draw + 1;
      report->values = d.values;
      report->paths = std::move(c->paths);
    }
    return s;
  }
  throw PlacementError(fmt::format(
      "no {} world with these options was certified in {} draws (every draw had a robot that could not reach its "
      "goal, a swarm's goal walled in by the others stopped at theirs, a team that did not fit at its start, or "
      "geometry that did not come out): widen the ranges, or take fewer robots",
      family->name, kMaxFamilyDraws));
}

}  // namespace formation::scenario

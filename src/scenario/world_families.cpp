#include "formation/scenario/world_families.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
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
#include "world/families.hpp"
#include "world/generated.hpp"

namespace formation::scenario {

namespace {

using geometry::Circle;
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

ParamRange range_of(const FamilyParam& p, const FamilyOptions& o) {
  const auto given = o.params.find(p.name);
  return given != o.params.end() ? given->second : ParamRange{p.default_min, p.default_max};
}

// Every parameter drawn, in the family's order, whether fixed or not, so
// each draw uses the same numbers of the stream; lengths to the
// millimetre, angles to the tenth of a degree, fractions to 1e-4.
world::FamilyDraw draw_params(const WorldFamily& f, const FamilyOptions& o, random::Stream& rng) {
  world::FamilyDraw d;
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
geometry::Pose2 leader_pose(const world::FamilyLayout& l) {
  const double yaw = std::round(geometry::rad_to_deg(l.heading) * 10.0) / 10.0;
  return {l.start, geometry::wrap_angle(geometry::deg_to_rad(yaw))};
}

// The start and the goal free, and a formation's slots too (the world
// alone tells, before the search's grid is built); nullopt when not.
std::optional<std::vector<Vec2>> formation_starts(const world::FamilyLayout& l, const Team& team, const world::World& w,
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

std::optional<Certified> place_team(const world::FamilyLayout& l, const Team& team, const world::World& w,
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
bool choose_cave_ends(world::FamilyLayout& l, const world::FreeSpaceGrid& grid, random::Stream& rng) {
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
  for (std::size_t draw = 0; draw < kMaxFamilyDraws; ++draw) {
    random::Stream rng = draw_stream(o.seed, draw);
    const world::FamilyDraw d = draw_params(*family, o, rng);
    std::optional<world::FamilyLayout> l =
        world::lay_out_family(family->name, d, rng, {team.depth_m, team.half_width_m, radius});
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

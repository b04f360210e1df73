#include "formation/scenario/standard_world.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "formation/formation/shapes.hpp"
#include "formation/geometry/angle.hpp"
#include "formation/geometry/shapes.hpp"
#include "formation/robot/robot_model.hpp"
#include "formation/world/occupancy_map.hpp"
#include "formation/world/world.hpp"
#include "random/stream.hpp"
#include "world/cave.hpp"
#include "world/clutter.hpp"
#include "world/disc_grid.hpp"
#include "world/generated.hpp"

namespace formation::scenario {

namespace {

using geometry::Polygon;
using geometry::Rect;
using geometry::Vec2;
using world::DiscGrid;
using world::detail::kPerMetre;
using world::detail::to_mm;

// Footprints keep this much room from each other and from obstacles [m],
// so that no start and no goal is a contact already.
constexpr double kGap = 0.02;
// Positions are whole millimetres (generated.hpp) and yaws whole tenths of
// a degree, for the same reason.
constexpr double kPerDegree = 10.0;
constexpr double kGoalTolerance = 0.1;  // the file format's default [m]
// Goals are nudged over a lattice of this step around their target [m].
constexpr double kGoalStep = 0.1;
// Random placement gives up after this many draws in a row find no room.
constexpr std::size_t kMaxMisses = 20000;
// A world that cannot take its robots is grown by this factor in area,
// at most this many times.
constexpr double kGrowth = 1.1;
constexpr int kMaxAttempts = 30;
// Free area [m^2] beyond which a standard world would take gigabytes
// (a cave of 1e8 cells).
constexpr double kMaxFreeArea = 2.5e6;

// The cave (world/cave.hpp draws it): its bitmap cell and the arena.
constexpr double kCaveCell = 0.2;      // bitmap cell [m]
constexpr double kCavePerMetre = 5.0;  // 1 / kCaveCell, exactly
constexpr double kCaveFree = 0.58;     // free fraction the arena is sized for (docs/worlds.md)
constexpr int kCaveMinCells = 24;      // smallest side [cells]: 4.8 m, four automaton cells
constexpr int kCaveMaxTries = 100;
constexpr int kCaveDrawsPerSize = 4;  // draws at one size before it grows
constexpr double kCaveGrowth = 1.05;  // per side

// The clutter (world/clutter.hpp draws it): how much of the arena it covers.
constexpr double kClutterCover = 0.16;              // fraction of the arena they cover (see world::fill_clutter)
constexpr int kClutterSizings = 12;                 // arena sizes tried for a small clutter world
constexpr double kClutterDensityTolerance = 0.005;  // free area this much over the target will do

// Random streams, one per use and attempt: sensing's placement purpose,
// the use and the attempt in the robot-id slot, so a regrown world starts
// from fresh numbers and the robots' draws never depend on the world's.
enum class Use : std::uint64_t { world = 1, starts = 2 };
random::Stream stream(std::uint64_t seed, int attempt, Use use) {
  return {seed, (static_cast<std::uint64_t>(attempt) << 8) | static_cast<std::uint64_t>(use),
          static_cast<std::uint64_t>(random::Purpose::placement)};
}

// Where a footprint may be centred: a box to draw candidates from, the
// world's test (the footprint clear of every obstacle and wall), and
// optionally a jump from a point deep inside an obstacle to a free one
// near it, for worlds where that is much cheaper than searching around it.
struct FreeSpace {
  Rect box;
  std::function<bool(Vec2)> fits;
  std::function<Vec2(Vec2)> toward;
};

// Random sequential placement: draws uniformly over the box and keeps a
// draw that fits the world and overlaps no footprint kept before, so the
// robots are uniform over the free space. False when kMaxMisses draws in a
// row find no room: the world is full.
bool place_starts(const FreeSpace& free, std::size_t n, double radius, random::Stream& rng,
                  std::vector<RobotSpec>& robots, const PlacementProgress& progress) {
  const double disc = radius + 0.5 * kGap;
  DiscGrid placed(free.box, 2.0 * disc);
  robots.clear();
  robots.reserve(n);
  std::size_t misses = 0;
  while (robots.size() < n) {
    const Vec2 c =
        to_mm(Vec2{rng.uniform(free.box.min.x, free.box.max.x), rng.uniform(free.box.min.y, free.box.max.y)});
    // (-179.9, ..., 180.0] degrees, drawn every time so each draw uses two numbers.
    const double yaw_deg = (std::floor(rng.uniform() * 3600.0) - 1799.0) / kPerDegree;
    if (placed.any_overlapping(c, disc) || !free.fits(c)) {
      if (++misses > kMaxMisses) return false;
      continue;
    }
    misses = 0;
    placed.add(c, disc);
    RobotSpec r;
    r.name = fmt::format("robot{}", robots.size() + 1);  // the loader's default names
    r.pose = {c, geometry::wrap_angle(geometry::deg_to_rad(yaw_deg))};
    robots.push_back(std::move(r));
    if (progress) progress("placing robots", robots.size(), n);
  }
  return true;
}

// The point nearest `target` on a lattice of kGoalStep around it (searched
// ring by ring: ring k is at least k steps away) where a footprint fits the
// world and overlaps no disc in `taken`; nullopt when none is within reach.
// With free.toward, the search is around the free point it gives instead.
std::optional<Vec2> nearest_free(Vec2 target, const FreeSpace& free, const DiscGrid* taken, double disc, double reach) {
  auto ok = [&](Vec2 p) { return free.fits(p) && (taken == nullptr || !taken->any_overlapping(p, disc)); };
  // From outside the box, the nearest free points are near where it enters.
  const Vec2 in{std::clamp(target.x, free.box.min.x, free.box.max.x),
                std::clamp(target.y, free.box.min.y, free.box.max.y)};
  const Vec2 t = to_mm(free.toward && !free.fits(in) ? free.toward(in) : in);
  if (ok(t)) return t;
  std::optional<Vec2> best;
  long long best_d2 = std::numeric_limits<long long>::max();  // in steps squared
  auto consider = [&](int i, int j) {
    const long long d2 = static_cast<long long>(i) * i + static_cast<long long>(j) * j;
    if (d2 >= best_d2) return;
    const Vec2 p = to_mm(t + Vec2{i * kGoalStep, j * kGoalStep});
    if (ok(p)) {
      best = p;
      best_d2 = d2;
    }
  };
  const int rings = static_cast<int>(std::ceil(reach / kGoalStep));
  for (int k = 1; k <= rings && static_cast<long long>(k) * k < best_d2; ++k) {
    for (int i = -k; i <= k; ++i) {
      consider(i, -k);
      consider(i, k);
    }
    for (int j = -k + 1; j <= k - 1; ++j) {
      consider(-k, j);
      consider(k, j);
    }
  }
  return best;
}

double diagonal(const Rect& r) { return distance(r.min, r.max); }
Vec2 centre_of(const Rect& r) { return 0.5 * (r.min + r.max); }

// Each robot's own goal: its start mirrored through `centre`, nudged to the
// nearest free point that no other goal overlaps, so every robot crosses
// the swarm and all of them can stand at their goals at once.
bool set_mirrored_goals(std::vector<RobotSpec>& robots, Vec2 centre, const FreeSpace& free, double radius,
                        const PlacementProgress& progress) {
  const double disc = radius + 0.5 * kGap;
  DiscGrid taken(free.box, 2.0 * disc);
  const double reach = diagonal(free.box);
  for (std::size_t id = 0; id < robots.size(); ++id) {
    const Vec2 target = 2.0 * centre - robots[id].pose.position;
    const auto p = nearest_free(target, free, &taken, disc, reach);
    if (!p) return false;
    taken.add(*p, disc);
    robots[id].goal = sim::Goal{*p, kGoalTolerance};
    if (progress) progress("choosing goals", id + 1, robots.size());
  }
  return true;
}

// A goal given by the user must be a free point: moving it silently would
// hide a mistake, so the error names the nearest free point instead.
void check_common_goal(Vec2 goal, const FreeSpace& free, double radius, const std::string& world) {
  if (free.fits(goal)) return;
  const auto near = nearest_free(goal, free, nullptr, radius, diagonal(free.box));
  throw PlacementError(fmt::format(
      "the goal ({}, {}) is not a free point of the {}, which spans x {} to {} m, y {} to {} m (a robot there would "
      "touch an obstacle or a wall){}",
      goal.x, goal.y, world, free.box.min.x, free.box.max.x, free.box.min.y, free.box.max.y,
      near ? fmt::format("; the nearest free point is ({}, {})", near->x, near->y) : ""));
}

void set_goals(std::vector<RobotSpec>& robots, const std::optional<sim::Goal>& common) {
  for (RobotSpec& r : robots) r.goal = common;
}

// The run settings every generated scenario shares.
void set_standard_run(Scenario& s, std::uint64_t seed) {
  s.seed = seed;
  s.sim = sim::SimConfig{};
  s.sim.dt_s = 0.1;
  s.sim.max_time_s = 300.0;
  s.sim.stop = sim::StopCondition::all_arrived;
  s.sim.seed = seed;
  s.controller = controller_defaults(ControllerType::self_organizing);
  s.formation.reset();
}

// Half the side of a square of the given area, rounded up to a millimetre [m].
double half_side_for(double area_m2) { return std::ceil(0.5 * std::sqrt(area_m2) * kPerMetre) / kPerMetre; }

Rect square(double half) { return {{-half, -half}, {half, half}}; }

// A built world: the scenario's geometry filled in, where footprints fit,
// and the free area [m^2].
struct Built {
  FreeSpace free;
  double free_area_m2 = 0.0;
};

Built build_open(Scenario& s, double free_area, double radius) {
  const double h = half_side_for(free_area);
  s.bounds = square(h);
  const double room = h - radius - kGap;
  Built b;
  b.free.box = square(h);
  b.free.fits = [room](Vec2 p) { return std::abs(p.x) <= room && std::abs(p.y) <= room; };
  b.free_area_m2 = 4.0 * h * h;
  return b;
}

// ---- clutter

Built build_clutter(Scenario& s, double free_area, double radius, random::Stream& rng) {
  double h = half_side_for(free_area / (1.0 - kClutterCover));
  std::shared_ptr<world::Clutter> cl;
  double covered = 0.0;
  for (int round = 0; round < kClutterSizings; ++round) {
    cl = std::make_shared<world::Clutter>(square(h));
    covered = world::fill_clutter(*cl, h, 4.0 * h * h - free_area, rng);
    const double got = 4.0 * h * h - covered;
    if (got <= free_area * (1.0 + kClutterDensityTolerance)) break;
    // A small arena jams before it is covered (the band along the walls
    // takes no obstacle): shrink it until its free area is what was asked.
    h = std::max(0.5 * std::sqrt(free_area), half_side_for(4.0 * h * h * free_area / got) - 1e-3);
  }
  s.bounds = square(h);
  s.polygons = cl->polygons;
  const double room = h - radius - kGap;
  Built b;
  b.free.box = square(h);
  b.free.fits = [cl, room, radius](Vec2 p) {
    return std::abs(p.x) <= room && std::abs(p.y) <= room && cl->disc_clear(p, radius, kGap);
  };
  b.free.toward = [cl, room, radius](Vec2 p) {
    const Vec2 q = cl->push_out(p, radius + kGap);
    return Vec2{std::clamp(q.x, -room, room), std::clamp(q.y, -room, room)};
  };
  b.free_area_m2 = 4.0 * h * h - covered;
  return b;
}

// ---- cave

Built build_cave(Scenario& s, double free_area, random::Stream& rng) {
  const auto target = static_cast<std::size_t>(std::ceil(free_area / (kCaveCell * kCaveCell) - 1e-9));
  int n = std::max(kCaveMinCells, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(target) / kCaveFree))));
  auto cave = std::make_shared<world::CaveBitmap>();
  for (int tries = 0;; ++tries) {
    if (world::make_cave(n, target, rng, *cave) >= target) break;
    if (tries + 1 >= kCaveMaxTries) throw std::logic_error("standard_world: the cave never grew large enough");
    // Too little connected free space at any threshold (a small arena):
    // another draw at this size may have it; after a few, grow.
    if ((tries + 1) % kCaveDrawsPerSize == 0) n = std::max(n + 1, static_cast<int>(std::ceil(n * kCaveGrowth)));
  }
  // n / 5.0 and n / 10.0 are the doubles nearest their decimals, which to_yaml writes.
  const double side = n / kCavePerMetre;
  const double half = n / (2.0 * kCavePerMetre);
  s.bounds = square(half);
  s.map = world::OccupancyMap(n, n, std::move(cave->rock), {-half, -half}, {side, side});
  Built b;
  b.free.box = square(half);
  const double cell = side / n;
  b.free.fits = [cave, half, cell](Vec2 p) {
    const double u = std::floor((p.x + half) / cell), v = std::floor((p.y + half) / cell);
    if (u < 0.0 || v < 0.0 || u >= cave->n || v >= cave->n) return false;
    return cave->centre[world::cave_cell(cave->n, static_cast<int>(u), static_cast<int>(v))] != 0;
  };
  // The centre of the centre cell nearest p, by rings of cells: a goal
  // mirrored deep into the rock is brought out in a few thousand byte
  // reads, not millions of lattice tests.
  b.free.toward = [cave, half, cell](Vec2 p) {
    const int cells = cave->n;
    const double u = std::clamp((p.x + half) / cell, 0.0, cells - 1e-9),
                 v = std::clamp((p.y + half) / cell, 0.0, cells - 1e-9);
    const int c0 = static_cast<int>(u), r0 = static_cast<int>(v);
    double best_d2 = std::numeric_limits<double>::infinity();
    Vec2 best = p;
    auto consider = [&](int c, int r) {
      if (c < 0 || r < 0 || c >= cells || r >= cells || !cave->centre[world::cave_cell(cells, c, r)]) return;
      const double dc = c + 0.5 - u, dr = r + 0.5 - v;
      if (dc * dc + dr * dr < best_d2) {
        best_d2 = dc * dc + dr * dr;
        best = {-half + (c + 0.5) * cell, -half + (r + 0.5) * cell};
      }
    };
    // Ring k is at least k - 1 cells from p.
    for (int k = 0; k <= cells && (k - 1.0) * (k - 1.0) < best_d2; ++k) {
      for (int i = -k; i <= k; ++i) {
        consider(c0 + i, r0 - k);
        if (k > 0) consider(c0 + i, r0 + k);
      }
      for (int j = -k + 1; j <= k - 1; ++j) {
        consider(c0 - k, r0 + j);
        consider(c0 + k, r0 + j);
      }
    }
    return best;
  };
  b.free_area_m2 = static_cast<double>(cave->free_cells) * cell * cell;
  return b;
}

void check_options(const StandardWorldOptions& o) {
  if (!is_standard_world(o.world)) {
    throw std::invalid_argument(fmt::format("unknown world '{}' (open | cave | clutter)", o.world));
  }
  if (o.robots == 0) throw std::invalid_argument("a world needs at least one robot");
  if (!std::isfinite(o.area_per_robot_m2) || o.area_per_robot_m2 < kMinAreaPerRobot) {
    throw std::invalid_argument(
        fmt::format("the area per robot must be >= {} m^2 (got {})", kMinAreaPerRobot, o.area_per_robot_m2));
  }
  if (static_cast<double>(o.robots) * o.area_per_robot_m2 > kMaxFreeArea) {
    throw std::invalid_argument(fmt::format("{} robots at {} m^2 each need {:g} m^2; at most {:g} m^2 are allowed",
                                            o.robots, o.area_per_robot_m2,
                                            static_cast<double>(o.robots) * o.area_per_robot_m2, kMaxFreeArea));
  }
  if (o.goal && !(std::isfinite(o.goal->x) && std::isfinite(o.goal->y))) {
    throw std::invalid_argument("the goal must be a finite point");
  }
}

}  // namespace

bool is_standard_world(std::string_view name) {
  return std::find(kStandardWorlds.begin(), kStandardWorlds.end(), name) != kStandardWorlds.end();
}

Scenario standard_world(const StandardWorldOptions& o) {
  check_options(o);
  const double radius = robot::x80().radius_m;
  const double asked = static_cast<double>(o.robots) * o.area_per_robot_m2;
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    const double free_area = asked * std::pow(kGrowth, attempt);
    Scenario s;
    s.name = fmt::format("bench/{}-{}", o.world, o.robots);
    set_standard_run(s, o.seed);
    random::Stream world_rng = stream(o.seed, attempt, Use::world);
    if (o.progress) o.progress(fmt::format("building the {} world", o.world), 0, 0);
    const Built b = o.world == "open"   ? build_open(s, free_area, radius)
                    : o.world == "cave" ? build_cave(s, free_area, world_rng)
                                        : build_clutter(s, free_area, radius, world_rng);
    if (o.goal) check_common_goal(*o.goal, b.free, radius, o.world + " world");
    random::Stream start_rng = stream(o.seed, attempt, Use::starts);
    if (!place_starts(b.free, o.robots, radius, start_rng, s.robots, o.progress)) continue;
    if (o.goal) {
      set_goals(s.robots, sim::Goal{*o.goal, kGoalTolerance});
      s.goal = sim::Goal{*o.goal, kGoalTolerance};
    } else if (!set_mirrored_goals(s.robots, centre_of(b.free.box), b.free, radius, o.progress)) {
      continue;
    }
    const Rect box = *s.bounds;
    const double area = (box.max.x - box.min.x) * (box.max.y - box.min.y);
    s.description = fmt::format(
        "{} world: {:g} m x {:g} m, {:.1f} % free ({:.1f} m^2), {} robot{} at {:.3g} m^2 of free area each, "
        "{}, seed {}",
        o.world, box.max.x - box.min.x, box.max.y - box.min.y, 100.0 * b.free_area_m2 / area, b.free_area_m2, o.robots,
        o.robots == 1 ? "" : "s", b.free_area_m2 / static_cast<double>(o.robots),
        o.goal ? "a common goal" : "goals mirrored through the centre", o.seed);
    return s;
  }
  throw std::logic_error(fmt::format("standard_world: the {} world did not take {} robots after growing {} times",
                                     o.world, o.robots, kMaxAttempts));
}

namespace {

// A formation's robots for place_robots: the leader as the file has it,
// its followers in their slots behind it, facing its way; every footprint
// clear of the world (with kGap) and of the others.
std::vector<RobotSpec> formation_robots(const Scenario& s, std::size_t n, const FreeSpace& free, double radius,
                                        const std::string& where) {
  const formation::FormationParams& p = s.formation->params;
  const RobotSpec& leader = s.robots[s.sim.leader];
  const std::size_t followers = n - 1;
  std::vector<formation::Slot> slots;
  switch (p.shape) {
    case formation::ShapeKind::platoon:
      slots = formation::platoon_slots(followers, p.spacing_m);
      break;
    case formation::ShapeKind::v:
      slots = formation::v_slots(followers, p.spacing_m, p.angle_rad);
      break;
    case formation::ShapeKind::custom:
      if (p.custom.size() < followers) {
        throw PlacementError(fmt::format("the formation of the {} has {} custom slots: it takes at most {} robots",
                                         where, p.custom.size(), p.custom.size() + 1));
      }
      slots.assign(p.custom.begin(), p.custom.begin() + static_cast<std::ptrdiff_t>(followers));
      break;
  }
  const double disc = radius + 0.5 * kGap;
  DiscGrid taken(free.box, 2.0 * disc);
  std::vector<RobotSpec> robots{leader};
  taken.add(leader.pose.position, disc);
  // Custom slots kept from the predecessor chain from the robot before;
  // platoon and V slots are the leader's (the same places either way).
  const bool chained = p.shape == formation::ShapeKind::custom && p.reference == formation::Reference::predecessor;
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const geometry::Pose2 from = chained ? robots.back().pose : leader.pose;
    const Vec2 c = formation::slot_position(from, slots[i]);
    if (taken.any_overlapping(c, disc) || !free.fits(c)) {
      throw PlacementError(fmt::format(
          "the formation of the {} takes at most {} robots: follower {}'s slot at ({:.3f}, {:.3f}) is not free (an "
          "obstacle, a wall, the bounds or another robot is in the way)",
          where, i + 1, i + 1, c.x, c.y));
    }
    taken.add(c, disc);
    RobotSpec r;
    r.name = fmt::format("follower{}", i + 1);
    r.pose = {c, leader.pose.theta};
    r.goal = s.goal;
    r.range_noise_sd_m = leader.range_noise_sd_m;
    robots.push_back(std::move(r));
  }
  return robots;
}

}  // namespace

void place_robots(Scenario& s, const PlacementOptions& o) {
  if (o.robots == 0) throw std::invalid_argument("place at least one robot");
  const bool formation = s.formation && s.controller.type == ControllerType::leader_follower;
  if (formation && o.robots < 2) throw std::invalid_argument("a formation needs a leader and at least one follower");
  // A formation section under another controller is ignored (the loader
  // warns of it), so it is not carried over.
  if (!formation) s.formation.reset();
  const double radius = robot::x80().radius_m;
  const double noise_sd = s.robots.empty() ? 0.0 : s.robots.front().range_noise_sd_m;
  const world::World w = s.make_world();
  const Rect region = s.bounds ? *s.bounds : w.extent();
  const std::string where = s.file.empty() ? std::string("world") : "world of " + s.file.string();
  FreeSpace free;
  free.box = region;
  free.fits = [&w, radius](Vec2 p) { return w.clearance({p, radius}, radius + kGap) >= kGap; };
  std::optional<sim::Goal> common = s.goal;
  if (o.goal) common = sim::Goal{*o.goal, s.goal ? s.goal->tolerance_m : kGoalTolerance};
  if (common) check_common_goal(common->position, free, radius, where);
  s.goal = common;
  std::vector<RobotSpec> robots;
  if (formation) {
    if (o.goal) s.robots[s.sim.leader].goal = common;
    robots = formation_robots(s, o.robots, free, radius, where);
    s.formation->leader = robots.front().name;
    s.sim.leader = 0;
  } else {
    // Footprints with the gap cannot be packed denser than hexagonally.
    const double disc = radius + 0.5 * kGap;
    const double most =
        (region.max.x - region.min.x) * (region.max.y - region.min.y) / (2.0 * std::sqrt(3.0) * disc * disc);
    if (static_cast<double>(o.robots) > most) {
      throw PlacementError(fmt::format("the {} ({} m x {} m) cannot take {} robots: at most {} footprints fit in it",
                                       where, region.max.x - region.min.x, region.max.y - region.min.y, o.robots,
                                       static_cast<long long>(most)));
    }
    random::Stream rng = stream(o.seed, 0, Use::starts);
    if (!place_starts(free, o.robots, radius, rng, robots, o.progress)) {
      throw PlacementError(fmt::format("the {} cannot take {} robots: its free space was full after {}", where,
                                       o.robots, robots.size()));
    }
    if (common) {
      set_goals(robots, common);
    } else if (!set_mirrored_goals(robots, centre_of(region), free, radius, o.progress)) {
      throw PlacementError(fmt::format("the {} has no free goal for each of {} robots", where, o.robots));
    }
    for (RobotSpec& r : robots) r.range_noise_sd_m = noise_sd;
  }
  s.seed = o.seed;
  s.sim.seed = o.seed;
  s.robots = std::move(robots);
  s.description = formation ? fmt::format("the {} with a formation of {} robots in their slots", where, o.robots)
                            : fmt::format("the {} with {} robots placed at random (seed {})", where, o.robots, o.seed);
  s.warnings.clear();
  s.effective_yaml.clear();
}

}  // namespace formation::scenario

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
#include "formation/random/stream.hpp"
#include "formation/robot/robot_model.hpp"
#include "formation/world/occupancy_map.hpp"
#include "formation/world/world.hpp"
#include "scenario/generated.hpp"
#include "world/disc_grid.hpp"

namespace formation::scenario {

namespace {

using detail::kPerMetre;
using detail::to_mm;
using geometry::Polygon;
using geometry::Rect;
using geometry::Vec2;
using world::DiscGrid;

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

// The cave: a cellular automaton on a coarse grid, upsampled to the bitmap.
constexpr double kCaveCell = 0.2;        // bitmap cell [m]
constexpr double kCavePerMetre = 5.0;    // 1 / kCaveCell, exactly
constexpr int kCoarse = 6;               // bitmap cells per automaton cell: 1.2 m
constexpr double kRockFill = 0.45;       // chance an automaton cell starts as rock
constexpr int kBlurRadius = 2;           // of the box blur that rounds the walls [cells]
constexpr int kNoiseCells = 4;           // bitmap cells per cell of the walls' value noise: 0.8 m
constexpr double kWallNoise = 0.45;      // its amplitude, against the automaton's 0 (free) to 1 (rock)
constexpr double kCaveFree = 0.58;       // free fraction the arena is sized for (docs/worlds.md)
constexpr double kCaveHeadroom = 1.005;  // the threshold aims this much over the area asked; the rest is trimmed
constexpr int kCaveThresholdRounds = 4;
constexpr int kCaveMinCells = 24;  // smallest side [cells]: 4.8 m, four automaton cells
constexpr int kCaveMaxTries = 100;
constexpr int kCaveDrawsPerSize = 4;  // draws at one size before it grows
constexpr double kCaveGrowth = 1.05;  // per side

// The clutter: random convex polygons, kept apart.
constexpr double kClutterCover = 0.16;  // fraction of the arena they cover (see fill_clutter)
// Between any two obstacles, and between an obstacle and a wall [m]: more
// than a footprint's diameter, so the grown obstacles are disjoint convex
// sets and the free space of a footprint's centre is one connected region.
constexpr double kClutterGap = 0.40;
constexpr double kMinAcross = 0.3;  // circumscribed diameter [m]
constexpr double kMaxAcross = 1.5;
constexpr int kMinVertices = 3;
constexpr int kMaxVertices = 6;
constexpr double kClutterMinArea = 0.01;  // coverage closer than this [m^2] to its target is done
constexpr std::size_t kClutterMaxMisses = 2000;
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

double uniform(random::Stream& rng, double lo, double hi) { return lo + rng.uniform() * (hi - lo); }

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
        to_mm(Vec2{uniform(rng, free.box.min.x, free.box.max.x), uniform(rng, free.box.min.y, free.box.max.y)});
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

// Squared distance from p to segment s [m^2]: without the square root, as
// these tests run for every draw of every obstacle and footprint.
double distance2(const geometry::Segment& s, Vec2 p) {
  const Vec2 d = s.b - s.a;
  const double len2 = norm2(d);
  const double t = len2 > 0.0 ? std::clamp(dot(p - s.a, d) / len2, 0.0, 1.0) : 0.0;
  return norm2(p - (s.a + t * d));
}

// Whether p is inside the convex polygon or on its boundary (vertices
// counter-clockwise): left of or on every edge.
bool inside_convex(const Polygon& poly, Vec2 p) {
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const geometry::Segment e = poly.edge(i);
    if (cross(e.b - e.a, p - e.a) < 0.0) return false;
  }
  return true;
}

// Whether every vertex of a is at least `gap` from every edge of b.
bool vertices_apart(const Polygon& a, const Polygon& b, double gap) {
  for (const Vec2& v : a.vertices()) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (distance2(b.edge(j), v) < gap * gap) return false;
    }
  }
  return true;
}

// Whether two convex polygons are at least `gap` (> 0) apart. The vertex
// tests reject most near misses at once; what they cannot see is one
// polygon inside the other, or two edges crossing away from any vertex.
bool apart(const Polygon& a, const Polygon& b, double gap) {
  if (!vertices_apart(a, b, gap) || !vertices_apart(b, a, gap)) return false;
  if (inside_convex(a, b.vertices()[0]) || inside_convex(b, a.vertices()[0])) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (geometry::segments_intersect(a.edge(i), b.edge(j))) return false;
    }
  }
  return true;
}

// Whether the disc (p, r) is at least `gap` from the polygon.
bool disc_apart(const Polygon& poly, Vec2 p, double r, double gap) {
  const double d = r + gap;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if (distance2(poly.edge(i), p) < d * d) return false;
  }
  return !inside_convex(poly, p);
}

// The obstacles of a clutter world, indexed by their circumscribed circles.
struct Clutter {
  explicit Clutter(const Rect& box) : index(box, kMaxAcross + kClutterGap) {}

  std::vector<Polygon> polygons;
  DiscGrid index;  // the polygons' circumscribed circles, by polygon

  // Whether poly (inside the circle (c, r)) keeps kClutterGap from every obstacle.
  bool clear(const Polygon& poly, Vec2 c, double r) const {
    bool ok = true;
    index.for_each_near(c, r + kClutterGap, [&](Vec2 oc, double orad, std::size_t id) {
      const double reach = orad + r + kClutterGap;
      if (ok && norm2(oc - c) < reach * reach && !apart(polygons[id], poly, kClutterGap)) ok = false;
    });
    return ok;
  }
  // The distance from p to the nearest obstacle less the gap, at most cap [m].
  double room(Vec2 p, double cap) const {
    double d = cap + kClutterGap;
    index.for_each_near(p, d, [&](Vec2 oc, double orad, std::size_t id) {
      const double to_centre = std::sqrt(norm2(oc - p));  // not hypot: this runs millions of times
      if (d <= 0.0 || to_centre - orad >= d) return;      // its circle is farther than the nearest so far
      const Polygon& poly = polygons[id];
      if (to_centre <= orad && inside_convex(poly, p)) {
        d = 0.0;
        return;
      }
      double d2 = d * d;
      for (std::size_t i = 0; i < poly.size(); ++i) d2 = std::min(d2, distance2(poly.edge(i), p));
      d = std::sqrt(d2);
    });
    return d - kClutterGap;
  }
  // p moved out of the obstacle it is deepest in (or nearest to, within
  // clear_m), to clear_m from the obstacle's nearest point; a few rounds,
  // for a neighbour it is then too close to. Between two close obstacles
  // it may not get clear of both, and the caller searches on from there.
  Vec2 push_out(Vec2 p, double clear_m) const {
    for (int round = 0; round < 4; ++round) {
      double worst = clear_m;  // signed distance to the obstacle, negative inside
      Vec2 nearest;
      index.for_each_near(p, clear_m, [&](Vec2, double, std::size_t id) {
        const Polygon& poly = polygons[id];
        double d2 = std::numeric_limits<double>::infinity();
        Vec2 q;
        for (std::size_t i = 0; i < poly.size(); ++i) {
          const Vec2 qi = geometry::closest_point(poly.edge(i), p);
          if (norm2(qi - p) < d2) {
            d2 = norm2(qi - p);
            q = qi;
          }
        }
        const double sd = inside_convex(poly, p) ? -std::sqrt(d2) : std::sqrt(d2);
        if (sd < worst) {
          worst = sd;
          nearest = q;
        }
      });
      if (worst >= clear_m) return p;
      Vec2 out = worst < 0.0 ? nearest - p : p - nearest;
      const double len = norm(out);
      out = len > 0.0 ? out * (1.0 / len) : Vec2{1.0, 0.0};
      p = nearest + (clear_m + 0.01) * out;
    }
    return p;
  }
  // Whether a disc (p, r) keeps `gap` from every obstacle.
  bool disc_clear(Vec2 p, double r, double gap) const {
    bool ok = true;
    index.for_each_near(p, r + gap, [&](Vec2 oc, double orad, std::size_t id) {
      const double reach = orad + r + gap;
      if (ok && norm2(oc - p) < reach * reach && !disc_apart(polygons[id], p, r, gap)) ok = false;
    });
    return ok;
  }
};

// A convex polygon with n vertices on the circle (c, across / 2), at
// angles evenly spaced from `base`, each moved by its jitter (a fraction of
// the spacing, within +-1/4 so the order holds), in whole millimetres.
std::optional<Polygon> convex_polygon(Vec2 c, double across, double base, const std::vector<double>& jitter) {
  const auto n = static_cast<double>(jitter.size());
  std::vector<Vec2> vs;
  vs.reserve(jitter.size());
  for (std::size_t k = 0; k < jitter.size(); ++k) {
    const double a = base + geometry::kTwoPi * (static_cast<double>(k) + jitter[k]) / n;
    vs.push_back(to_mm(c + 0.5 * across * geometry::unit(a)));
  }
  return geometry::make_polygon(std::move(vs));
}

// Random sequential placement of obstacles until they cover `cover_m2`.
// Each draw measures the room around its centre (to the nearest obstacle,
// less the gap, and to the walls); a polygon larger than that is tried as
// drawn, then shrunk to the room. The last one is cut to the area still
// missing. Returns the area covered: short of cover_m2 only when
// kClutterMaxMisses draws in a row found no room (a small arena, where the
// band along the walls is a large part). At kClutterCover about one draw in
// fifteen still places an obstacle; the rate then falls fast as the arena
// jams (17.5 % took three times the draws of 16 %).
double fill_clutter(Clutter& cl, double half, double cover_m2, random::Stream& rng) {
  const double inner = half - kClutterGap;  // obstacles' circles stay inside this
  // Rounding to millimetres moves a vertex by under 1 mm off its circle.
  constexpr double kSlack = 1e-3;
  double covered = 0.0;
  std::size_t misses = 0;
  std::vector<double> jitter;
  while (cover_m2 - covered > kClutterMinArea && misses < kClutterMaxMisses && inner > 0.0) {
    const Vec2 c{uniform(rng, -inner, inner), uniform(rng, -inner, inner)};
    const int n = kMinVertices + static_cast<int>(rng.uniform() * (kMaxVertices - kMinVertices + 1));
    const double drawn = uniform(rng, kMinAcross, kMaxAcross);
    const double base = rng.uniform() * geometry::kTwoPi;
    jitter.clear();
    for (int k = 0; k < n; ++k) jitter.push_back(uniform(rng, -0.25, 0.25));
    // The largest circle about c that keeps the gap: a polygon inside it fits.
    const double room = std::min(inner - std::max(std::abs(c.x), std::abs(c.y)), cl.room(c, 0.5 * kMaxAcross)) - kSlack;
    std::optional<Polygon> poly;
    double across = drawn;
    if (room >= 0.5 * kMinAcross) {
      poly = convex_polygon(c, drawn, base, jitter);
      if (!poly || 0.5 * drawn > room || !cl.clear(*poly, c, 0.5 * drawn + kSlack)) {
        across = std::min(drawn, 2.0 * room);
        poly = convex_polygon(c, across, base, jitter);
      }
    }
    if (!poly) {
      ++misses;
      continue;
    }
    misses = 0;
    double area = geometry::signed_area(poly->vertices());
    const double need = cover_m2 - covered;
    if (area > need) {
      // Area grows with the size squared; smaller still fits.
      across *= std::sqrt(need / area);
      poly = convex_polygon(c, across, base, jitter);
      if (!poly) break;
      area = geometry::signed_area(poly->vertices());
    }
    cl.index.add(c, 0.5 * across + kSlack);
    cl.polygons.push_back(std::move(*poly));
    covered += area;
  }
  return covered;
}

Built build_clutter(Scenario& s, double free_area, double radius, random::Stream& rng) {
  double h = half_side_for(free_area / (1.0 - kClutterCover));
  std::shared_ptr<Clutter> cl;
  double covered = 0.0;
  for (int round = 0; round < kClutterSizings; ++round) {
    cl = std::make_shared<Clutter>(square(h));
    covered = fill_clutter(*cl, h, 4.0 * h * h - free_area, rng);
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

// A square bitmap, row-major from the bottom row (OccupancyMap's layout).
struct Cave {
  int n = 0;                         // cells per side
  std::vector<std::uint8_t> rock;    // 1: occupied
  std::vector<std::uint8_t> centre;  // 1: a footprint centred anywhere in the cell is clear
  std::size_t free_cells = 0;
};

std::size_t idx(int n, int col, int row) { return static_cast<std::size_t>(row) * n + col; }

// Cells whose 3 x 3 block is free. A point in such a cell is at least one
// cell (0.2 m) from any occupied cell, more than a footprint's 0.19 m, and
// two such cells that touch (even at a corner) are joined by a path along
// which the footprint stays clear (the nearest occupied cell is 1.41 cells
// from the diagonal's midpoint): their connected regions are what robots
// can reach.
std::vector<std::uint8_t> centre_cells(int n, const std::vector<std::uint8_t>& rock) {
  std::vector<std::uint8_t> out(rock.size(), 0);
  for (int row = 1; row + 1 < n; ++row) {
    for (int col = 1; col + 1 < n; ++col) {
      bool clear = true;
      for (int dr = -1; dr <= 1 && clear; ++dr) {
        for (int dc = -1; dc <= 1 && clear; ++dc) clear = rock[idx(n, col + dc, row + dr)] == 0;
      }
      out[idx(n, col, row)] = clear ? 1 : 0;
    }
  }
  return out;
}

// Two passes of a box blur of kBlurRadius cells, across then along (about
// a Gaussian of 0.4 m), outside counting as rock. Running sums: O(cells).
void blur(std::vector<float>& field, int n) {
  std::vector<float> line(static_cast<std::size_t>(n));
  const int r = kBlurRadius;
  const float scale = 1.0f / static_cast<float>(2 * r + 1);
  auto pass = [&](auto&& at) {  // at(i, k): the k-th value of line i
    for (int i = 0; i < n; ++i) {
      auto value = [&](int k) { return k < 0 || k >= n ? 1.0f : at(i, k); };
      float sum = 0.0f;
      for (int k = -r; k <= r; ++k) sum += value(k);
      for (int k = 0; k < n; ++k) {
        line[static_cast<std::size_t>(k)] = sum * scale;
        sum += value(k + r + 1) - value(k - r);
      }
      for (int k = 0; k < n; ++k) at(i, k) = line[static_cast<std::size_t>(k)];
    }
  };
  for (int round = 0; round < 2; ++round) {
    pass([&](int row, int col) -> float& { return field[idx(n, col, row)]; });
    pass([&](int col, int row) -> float& { return field[idx(n, col, row)]; });
  }
}

// The cave's field on an n x n bitmap: the automaton (0 free, 1 rock)
// upsampled bilinearly between its cells' centres, value noise on a finer
// grid (kNoiseCells) added so walls wander instead of running along rows of
// automaton cells, then blurred: thresholded, it gives smooth walls instead
// of 1.2 m steps or bilinear's octagons.
std::vector<float> cave_field(int n, random::Stream& rng) {
  const int m = (n + kCoarse - 1) / kCoarse;
  const std::vector<std::uint8_t> g = detail::cave_automaton(m, kRockFill, rng);
  auto coarse = [&](int x, int y) -> double {
    return (x < 0 || y < 0 || x >= m || y >= m) ? 1.0 : static_cast<double>(g[idx(m, x, y)]);
  };
  const int nm = n / kNoiseCells + 2;
  std::vector<float> noise(static_cast<std::size_t>(nm) * nm);
  for (auto& v : noise) v = static_cast<float>(kWallNoise * (2.0 * rng.uniform() - 1.0));
  std::vector<float> field(static_cast<std::size_t>(n) * n);
  for (int row = 0; row < n; ++row) {
    const double v = (row + 0.5) / kCoarse - 0.5;
    const int y0 = static_cast<int>(std::floor(v));
    const double ty = v - y0;
    const double b = static_cast<double>(row) / kNoiseCells;
    const int j0 = static_cast<int>(b);
    const double fb = b - j0;
    for (int col = 0; col < n; ++col) {
      const double u = (col + 0.5) / kCoarse - 0.5;
      const int x0 = static_cast<int>(std::floor(u));
      const double tx = u - x0;
      const double a = static_cast<double>(col) / kNoiseCells;
      const int i0 = static_cast<int>(a);
      const double fa = a - i0;
      const double wobble = (1 - fb) * ((1 - fa) * noise[idx(nm, i0, j0)] + fa * noise[idx(nm, i0 + 1, j0)]) +
                            fb * ((1 - fa) * noise[idx(nm, i0, j0 + 1)] + fa * noise[idx(nm, i0 + 1, j0 + 1)]);
      field[idx(n, col, row)] =
          static_cast<float>((1 - ty) * ((1 - tx) * coarse(x0, y0) + tx * coarse(x0 + 1, y0)) +
                             ty * ((1 - tx) * coarse(x0, y0 + 1) + tx * coarse(x0 + 1, y0 + 1)) + wobble);
    }
  }
  blur(field, n);
  return field;
}

// The field's values in kBins bins over their range, for thresholds by count.
struct FieldHistogram {
  static constexpr int kBins = 1 << 16;
  float lo = 0.0f;
  float width = 1.0f;
  std::vector<std::size_t> below;  // below[i]: cells under bin i's upper edge

  explicit FieldHistogram(const std::vector<float>& field) {
    const auto [mn, mx] = std::minmax_element(field.begin(), field.end());
    lo = *mn;
    width = std::max((*mx - *mn) / static_cast<float>(kBins), 1e-9f);
    below.assign(kBins, 0);
    for (const float v : field) ++below[static_cast<std::size_t>(bin(v))];
    for (int i = 1; i < kBins; ++i) below[i] += below[i - 1];
  }
  int bin(float v) const { return std::clamp(static_cast<int>((v - lo) / width), 0, kBins - 1); }
  // The lowest bin edge with at least `cells` values under it.
  float threshold_for(std::size_t cells) const {
    const auto it = std::lower_bound(below.begin(), below.end(), cells);
    return lo + width * static_cast<float>(std::min<std::ptrdiff_t>(it - below.begin() + 1, kBins));
  }
  std::size_t cells_under(float theta) const {
    const int i = static_cast<int>((theta - lo) / width) - 1;
    return i < 0 ? 0 : below[static_cast<std::size_t>(std::min(i, kBins - 1))];
  }
};

// The cave at one threshold: rock where the field is at least theta (and
// the outermost ring, the cave's own wall), the largest region of centre
// cells (8-connected) in breadth-first order from its cell nearest the
// middle, and the free cells it covers: its 3 x 3 dilation, the footprints
// centred in it. Everything else is to be filled, pockets and slivers alike.
struct CaveRegion {
  std::vector<std::uint8_t> rock;
  std::vector<std::int32_t> order;
  std::size_t free_cells = 0;
};

CaveRegion largest_region(const std::vector<float>& field, int n, float theta) {
  CaveRegion out;
  // One majority round (rock with 5 of its 3 x 3 rock): the noise leaves
  // specks of rock a cell or two wide where the field is near the threshold.
  out.rock.assign(field.size(), 1);
  {
    std::vector<std::uint8_t> raw(field.size());
    for (std::size_t k = 0; k < field.size(); ++k) raw[k] = field[k] >= theta ? 1 : 0;
    for (int row = 1; row + 1 < n; ++row) {
      for (int col = 1; col + 1 < n; ++col) {
        int rock = 0;
        for (int dr = -1; dr <= 1; ++dr) {
          for (int dc = -1; dc <= 1; ++dc) rock += raw[idx(n, col + dc, row + dr)];
        }
        out.rock[idx(n, col, row)] = rock >= 5 ? 1 : 0;
      }
    }
  }
  const std::vector<std::uint8_t> centre = centre_cells(n, out.rock);
  // Which flood last reached each cell: a byte a cell, not a label, so a
  // cave of 100,000 robots' floor costs a few bytes a cell at its peak.
  constexpr std::uint8_t kUnseen = 0, kFound = 1, kBest = 2, kOrdered = 3;
  std::vector<std::uint8_t> seen(field.size(), kUnseen);
  std::vector<std::int32_t>& queue = out.order;
  queue.reserve(field.size() / 2);
  auto flood = [&](std::size_t seed_cell, std::uint8_t mark) {
    // Breadth first, so `queue` ends up in order of steps from the seed.
    queue.clear();
    queue.push_back(static_cast<std::int32_t>(seed_cell));
    seen[seed_cell] = mark;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const int col = queue[head] % n, row = queue[head] / n;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const std::size_t k = idx(n, col + dc, row + dr);  // centre cells are never on the edge
          if (centre[k] && seen[k] != mark) {
            seen[k] = mark;
            queue.push_back(static_cast<std::int32_t>(k));
          }
        }
      }
    }
  };
  std::size_t best_seed = field.size();
  std::size_t best_size = 0;
  for (std::size_t k = 0; k < field.size(); ++k) {
    if (!centre[k] || seen[k] != kUnseen) continue;
    flood(k, kFound);
    if (queue.size() > best_size) {
      best_size = queue.size();
      best_seed = k;
    }
  }
  queue.clear();
  if (best_seed == field.size()) return out;
  // The region's cell nearest the middle (the lowest index among equals).
  flood(best_seed, kBest);
  std::size_t root = 0;
  double root_d = std::numeric_limits<double>::infinity();
  for (const std::int32_t cell : queue) {
    const auto k = static_cast<std::size_t>(cell);
    const double dc = static_cast<double>(k % n) - 0.5 * n, dr = static_cast<double>(k / n) - 0.5 * n;
    const double d = dc * dc + dr * dr;
    if (d < root_d || (d == root_d && k < root)) {
      root_d = d;
      root = k;
    }
  }
  flood(root, kOrdered);  // the same region, now in breadth-first order from the root
  std::vector<std::uint8_t> covered(field.size(), 0);
  for (const std::int32_t k : queue) {
    const int col = k % n, row = k / n;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        std::uint8_t& c = covered[idx(n, col + dc, row + dr)];
        out.free_cells += c ? 0 : 1;
        c = 1;
      }
    }
  }
  return out;
}

// Builds an n x n cave with target_cells free cells: the threshold is set
// from the field's histogram so that the walls thicken or thin evenly to
// the area asked for (a couple of rounds, since filling pockets and
// slivers takes some), and the small excess is trimmed from the region's
// far end in breadth-first order, which keeps it connected (each cell
// joins after the neighbour it was reached from). Returns the free cells
// it could offer when fewer than asked (the caller draws again, or grows).
std::size_t make_cave(int n, std::size_t target_cells, random::Stream& rng, Cave& out) {
  const std::vector<float> field = cave_field(n, rng);
  const FieldHistogram hist(field);
  const auto aim = [&](double cells) {
    return hist.threshold_for(static_cast<std::size_t>(std::min(cells, static_cast<double>(field.size()))));
  };
  float theta = aim(static_cast<double>(target_cells) * kCaveHeadroom);
  CaveRegion region;
  for (int round = 0; round < kCaveThresholdRounds; ++round) {
    region = CaveRegion{};  // freed before the next is built: one region at a time
    region = largest_region(field, n, theta);
    if (region.free_cells >= target_cells || region.free_cells == 0) break;
    // Ask the threshold for as much more as was lost to pockets and slivers.
    const double kept = static_cast<double>(region.free_cells) / static_cast<double>(hist.cells_under(theta));
    theta = aim(static_cast<double>(target_cells) * kCaveHeadroom / kept);
  }
  if (region.free_cells < target_cells) return region.free_cells;
  std::vector<std::uint8_t> covered(field.size(), 0);
  std::size_t free_cells = 0;
  for (const std::int32_t k : region.order) {
    if (free_cells >= target_cells) break;
    const int col = k % n, row = k / n;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        std::uint8_t& c = covered[idx(n, col + dc, row + dr)];
        free_cells += c ? 0 : 1;
        c = 1;
      }
    }
  }
  for (std::size_t k = 0; k < field.size(); ++k) region.rock[k] = covered[k] ? 0 : 1;
  out.n = n;
  out.centre = centre_cells(n, region.rock);
  out.rock = std::move(region.rock);
  out.free_cells = free_cells;
  return free_cells;
}

Built build_cave(Scenario& s, double free_area, random::Stream& rng) {
  const auto target = static_cast<std::size_t>(std::ceil(free_area / (kCaveCell * kCaveCell) - 1e-9));
  int n = std::max(kCaveMinCells, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(target) / kCaveFree))));
  auto cave = std::make_shared<Cave>();
  for (int tries = 0;; ++tries) {
    if (make_cave(n, target, rng, *cave) >= target) break;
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
    return cave->centre[idx(cave->n, static_cast<int>(u), static_cast<int>(v))] != 0;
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
      if (c < 0 || r < 0 || c >= cells || r >= cells || !cave->centre[idx(cells, c, r)]) return;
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

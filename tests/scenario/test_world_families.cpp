#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <queue>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "formation/geometry/shapes.hpp"
#include "formation/scenario/scenario.hpp"
#include "formation/scenario/standard_world.hpp"
#include "formation/scenario/world_families.hpp"
#include "formation/scenario/writer.hpp"
#include "formation/world/path_search.hpp"
#include "formation/world/world.hpp"

namespace formation::scenario {
namespace {

namespace fs = std::filesystem;
using geometry::Vec2;

constexpr double kRadius = 0.19;                        // the X80's
constexpr double kInflation = kRadius + kFamilyMargin;  // what the certificate clears
// Seeds per family: enough to meet most shapes (every facing of the trap,
// every wall of the door), few enough for the sanitized build.
constexpr std::uint64_t kSeeds = 30;
// Of those, how many are re-checked by the fine breadth-first search.
constexpr std::uint64_t kBfsSeeds = 3;

Scenario make(const std::string& family, std::uint64_t seed, Travellers t = Travellers::single, std::size_t robots = 1,
              std::map<std::string, ParamRange, std::less<>> params = {}, GenerationReport* report = nullptr) {
  FamilyOptions o;
  o.family = family;
  o.seed = seed;
  o.travellers = t;
  o.robots = robots;
  o.params = std::move(params);
  return generate_world(o, report);
}

double value_of(const GenerationReport& r, const std::string& name) {
  for (const auto& [n, v] : r.values) {
    if (n == name) return v;
  }
  ADD_FAILURE() << "no value " << name;
  return 0.0;
}

// An independent re-check of the certificate: a search over square
// cells of kBfsCell, 4-connected, a cell free when the world's clearance of
// a footprint at its centre is at least the margin less half the cell's
// diagonal (so a path the certificate found passes through free cells
// only, and a path through free cells keeps the robot out of contact).
constexpr double kBfsCell = 0.025;
bool bfs_reaches(const world::World& w, const geometry::Rect& b, Vec2 from, Vec2 to) {
  const double need = kFamilyMargin - kBfsCell * std::sqrt(0.5);
  const int cols = static_cast<int>(std::ceil((b.max.x - b.min.x) / kBfsCell));
  const int rows = static_cast<int>(std::ceil((b.max.y - b.min.y) / kBfsCell));
  auto cell = [&](Vec2 p) {
    return std::pair{static_cast<int>((p.x - b.min.x) / kBfsCell), static_cast<int>((p.y - b.min.y) / kBfsCell)};
  };
  // 0 unknown, 1 free, 2 blocked, 3 reached.
  std::vector<std::uint8_t> state(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows), 0);
  auto free_cell = [&](int c, int r) {
    std::uint8_t& s = state[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c)];
    if (s == 0) {
      const Vec2 centre{b.min.x + (c + 0.5) * kBfsCell, b.min.y + (r + 0.5) * kBfsCell};
      s = w.clearance({centre, kRadius}, kRadius + 1.0) >= need ? 1 : 2;
    }
    return s;
  };
  const auto [c0, r0] = cell(from);
  const auto [c1, r1] = cell(to);
  if (free_cell(c0, r0) != 1 || free_cell(c1, r1) != 1) return false;
  // A* (4-connected, the Manhattan distance as the heuristic): it finds a
  // way if there is one, exploring less than a breadth-first search would.
  using Item = std::tuple<int, int, int, int>;  // f, steps, col, row
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  auto h = [&](int c, int r) { return std::abs(c - c1) + std::abs(r - r1); };
  open.push({h(c0, r0), 0, c0, r0});
  state[static_cast<std::size_t>(r0) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c0)] = 3;
  while (!open.empty()) {
    const auto [f, steps, c, r] = open.top();
    open.pop();
    if (c == c1 && r == r1) return true;
    for (const auto& [dc, dr] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
      const int nc = c + dc, nr = r + dr;
      if (nc < 0 || nr < 0 || nc >= cols || nr >= rows || free_cell(nc, nr) != 1) continue;
      state[static_cast<std::size_t>(nr) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(nc)] = 3;
      open.push({steps + 1 + h(nc, nr), steps + 1, nc, nr});
    }
  }
  return false;
}

// Every robot: clear of the world and of the others, its shortest path
// given, and its certified path (report.paths) from its start to its goal,
// free at every point and of that length; with bfs, a free way also found
// by the independent search.
void expect_certified(const Scenario& s, const GenerationReport& report, bool bfs) {
  const world::World w = s.make_world();
  ASSERT_TRUE(s.bounds);
  ASSERT_EQ(report.paths.size(), s.robots.size());
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const RobotSpec& r = s.robots[i];
    ASSERT_TRUE(r.goal) << r.name;
    EXPECT_GE(w.clearance({r.pose.position, kRadius}, 1.0), kFamilyMargin) << r.name << " touches the world";
    EXPECT_GE(w.clearance({r.goal->position, kRadius}, 1.0), kFamilyMargin) << r.name << "'s goal is not free";
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_GE(distance(r.pose.position, s.robots[j].pose.position), 2.0 * kRadius + kFamilyMargin)
          << r.name << " and " << s.robots[j].name << " touch";
    }
    ASSERT_TRUE(r.shortest_path_m) << r.name;
    const world::Path* p = &report.paths[i];
    ASSERT_GE(p->points.size(), 2u);
    EXPECT_EQ(p->points.front(), r.pose.position);
    EXPECT_EQ(p->points.back(), r.goal->position);
    // The certificate's own path, re-walked finely against the world.
    for (std::size_t k = 1; k < p->points.size(); ++k) {
      const Vec2 a = p->points[k - 1], b = p->points[k];
      const int n = std::max(1, static_cast<int>(std::ceil(distance(a, b) / 0.005)));
      for (int m = 0; m <= n; ++m) {
        const Vec2 x = a + (static_cast<double>(m) / n) * (b - a);
        ASSERT_GE(w.signed_distance(x, kInflation + 1.0), kInflation - 1e-9) << r.name;
      }
    }
    EXPECT_NEAR(*r.shortest_path_m, p->length_m, 1e-4) << r.name;
    EXPECT_GE(*r.shortest_path_m, distance(r.pose.position, r.goal->position) - 1e-9) << r.name;
    if (bfs) {
      EXPECT_TRUE(bfs_reaches(w, *s.bounds, r.pose.position, r.goal->position)) << r.name;
    }
  }
}

// An arrived swarm member stops where it arrived, anywhere within its
// goal's tolerance: each member must still reach its goal, by brute force,
// with a disc of footprint and tolerance round every other goal.
void expect_goals_open(const Scenario& s) {
  ASSERT_TRUE(s.bounds);
  for (const RobotSpec& r : s.robots) {
    std::vector<geometry::Circle> circles = s.circles;
    for (const RobotSpec& o : s.robots) {
      if (&o != &r) circles.push_back({o.goal->position, kRadius + o.goal->tolerance_m});
    }
    const world::World stopped(s.polygons, std::move(circles), s.bounds, s.map);
    EXPECT_TRUE(bfs_reaches(stopped, *s.bounds, r.pose.position, r.goal->position))
        << r.name << "'s goal is walled in by the others stopped at theirs";
  }
}

// Writes the scenario (and a map's PNG) and loads it back.
Scenario round_trip(const Scenario& s, const std::string& stem) {
  const fs::path dir = fs::path(::testing::TempDir()) / "formation_test_families";
  fs::create_directories(dir);
  YamlOptions yaml;
  if (s.map) {
    yaml.map_image = stem + "-cave.png";
    s.map->save_png((dir / yaml.map_image).string());
  }
  const fs::path file = dir / (stem + ".yaml");
  std::ofstream(file) << to_yaml(s, yaml);
  return load(file);
}

void expect_same(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(to_yaml(a, {a.map ? "m.png" : "", {}}), to_yaml(b, {b.map ? "m.png" : "", {}}));
  if (a.map && b.map) {
    ASSERT_EQ(a.map->cols(), b.map->cols());
    ASSERT_EQ(a.map->rows(), b.map->rows());
    for (int r = 0; r < a.map->rows(); ++r) {
      for (int c = 0; c < a.map->cols(); ++c) ASSERT_EQ(a.map->occupied(c, r), b.map->occupied(c, r));
    }
  }
}

TEST(WorldFamilies, ListsEveryFamilyWithItsParameters) {
  std::set<std::string> names;
  for (const WorldFamily& f : world_families()) {
    names.insert(std::string(f.name));
    EXPECT_EQ(find_world_family(f.name), &f);
    EXPECT_FALSE(f.params.empty()) << f.name;
    for (const FamilyParam& p : f.params) {
      EXPECT_LE(p.limit_min, p.default_min) << f.name << "." << p.name;
      EXPECT_LE(p.default_min, p.default_max) << f.name << "." << p.name;
      EXPECT_LE(p.default_max, p.limit_max) << f.name << "." << p.name;
      EXPECT_FALSE(p.doc.empty());
    }
  }
  EXPECT_EQ(names, (std::set<std::string>{"trap", "gap", "rooms", "maze", "clutter", "cave"}));
  EXPECT_EQ(find_world_family("open"), nullptr);
  for (const Travellers t : {Travellers::single, Travellers::swarm, Travellers::v, Travellers::platoon}) {
    EXPECT_EQ(travellers_from(to_string(t)), t);
  }
  EXPECT_FALSE(travellers_from("crowd"));
}

// Every family over many seeds: certified, deterministic, written and read
// back exactly; and how long each takes and how often it redraws. One test
// per family, so they run side by side.
class EveryFamily : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryFamily, IsCertifiedOverManySeeds) {
  {
    const WorldFamily& f = *find_world_family(GetParam());
    const auto t0 = std::chrono::steady_clock::now();
    std::size_t draws = 0;
    std::set<std::string> texts;
    for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
      SCOPED_TRACE(std::string(f.name) + " seed " + std::to_string(seed));
      GenerationReport report;
      const Scenario s = make(std::string(f.name), seed, Travellers::single, 1, {}, &report);
      draws += report.draws;
      ASSERT_EQ(s.robots.size(), 1u);
      EXPECT_EQ(s.controller.type, ::formation::scenario::ControllerType::velocity_potential);
      EXPECT_EQ(s.sim.max_time_s, 600.0);
      EXPECT_EQ(s.sim.dt_s, 0.1);
      EXPECT_EQ(s.sim.stop, sim::StopCondition::all_arrived);
      EXPECT_EQ(s.map.has_value(), f.name == "cave");
      // Every drawn value within its default range.
      for (const FamilyParam& p : f.params) {
        const double v = value_of(report, std::string(p.name));
        EXPECT_GE(v, p.default_min) << p.name;
        EXPECT_LE(v, p.default_max) << p.name;
      }
      expect_certified(s, report, seed <= kBfsSeeds);
      texts.insert(to_yaml(s, {s.map ? "m.png" : "", {}}));
      if (seed <= 3) {
        expect_same(s, make(std::string(f.name), seed));
        expect_same(s, round_trip(s, std::string(f.name) + std::to_string(seed)));
      }
    }
    EXPECT_EQ(texts.size(), kSeeds) << f.name << ": different seeds must give different worlds";
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    RecordProperty(std::string(f.name) + "_ms_per_instance", std::to_string(ms / kSeeds));
    RecordProperty(std::string(f.name) + "_draws_per_instance", std::to_string(static_cast<double>(draws) / kSeeds));
    std::printf("[ figures  ] %-8s %6.1f ms per instance (with its checks), %.2f draws per instance\n",
                std::string(f.name).c_str(), ms / kSeeds, static_cast<double>(draws) / kSeeds);
  }
}

INSTANTIATE_TEST_SUITE_P(WorldFamilies, EveryFamily,
                         ::testing::Values("trap", "gap", "rooms", "maze", "clutter", "cave"),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

TEST(WorldFamilies, TheGapIsAsWideAsDrawnAndTheOnlyWayThrough) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    GenerationReport report;
    const Scenario s = make("gap", seed, Travellers::single, 1, {}, &report);
    const double width = value_of(report, "width");
    // The wall: pieces at x = 0 from bound to bound, the gap between them.
    std::vector<std::pair<double, double>> pieces;
    for (const geometry::Polygon& p : s.polygons) pieces.push_back({p.bounds().min.y, p.bounds().max.y});
    std::sort(pieces.begin(), pieces.end());
    ASSERT_FALSE(pieces.empty());
    ASSERT_LE(pieces.size(), 2u);
    const double low = pieces.front().first == s.bounds->min.y ? pieces.front().second : s.bounds->min.y;
    const double high = pieces.back().second == s.bounds->max.y && pieces.size() == 2 ? pieces.back().first
                        : pieces.front().first == s.bounds->min.y                     ? s.bounds->max.y
                                                                                      : pieces.front().first;
    EXPECT_NEAR(high - low, width, 1e-9) << seed;
    EXPECT_NEAR(s.bounds->max.y - s.bounds->min.y, value_of(report, "length"), 1e-9);
    // Start and goal on either side, and not all on the gap's axis.
    EXPECT_LT(s.robots[0].pose.position.x, 0.0);
    EXPECT_GT(s.robots[0].goal->position.x, 0.0);
    // Closing the gap closes the world.
    Scenario closed = s;
    closed.polygons = {geometry::rect_polygon({{-0.05, s.bounds->min.y}, {0.05, s.bounds->max.y}})};
    EXPECT_FALSE(world::shortest_path(closed.make_world(), s.robots[0].pose.position, s.robots[0].goal->position,
                                      kInflation, kFamilyCell));
  }
}

TEST(WorldFamilies, FixedParametersAreHonoured) {
  GenerationReport report;
  const Scenario trap = make("trap", 4, Travellers::single, 1,
                             {{"depth", {2.5, 2.5}}, {"mouth", {3.0, 3.0}}, {"facing", {0.0, 0.0}}}, &report);
  EXPECT_EQ(value_of(report, "depth"), 2.5);
  // Facing the start: the robot sees the inside of the pocket, the goal behind.
  ASSERT_EQ(trap.polygons.size(), 1u);
  const geometry::Rect b = trap.polygons[0].bounds();
  EXPECT_NEAR(b.max.x - b.min.x, 2.5 + value_of(report, "thickness"), 1e-6);
  EXPECT_NEAR(b.max.y - b.min.y, 3.0 + 2.0 * value_of(report, "thickness"), 1e-6);
  // The straight line from the start to the goal meets the trap.
  bool meets = false;
  for (std::size_t i = 0; i < trap.polygons[0].size(); ++i) {
    meets = meets || geometry::segments_intersect({trap.robots[0].pose.position, trap.robots[0].goal->position},
                                                  trap.polygons[0].edge(i));
  }
  EXPECT_TRUE(meets);
  const Scenario rooms = make("rooms", 2, Travellers::single, 1, {{"rooms", {3, 3}}, {"door", {1.0, 1.0}}}, &report);
  EXPECT_EQ(value_of(report, "rooms"), 3.0);
  EXPECT_GE(rooms.polygons.size(), 3u * 5u);  // four walls a room, one of them split by its door
  const Scenario maze = make("maze", 5, Travellers::single, 1, {{"turns", {3, 3}}, {"width", {1.5, 1.5}}}, &report);
  EXPECT_EQ(value_of(report, "turns"), 3.0);
  EXPECT_NE(maze.description.find("bends "), std::string::npos) << maze.description;
  const Scenario grid = make("maze", 5, Travellers::single, 1, {{"grid", {1, 1}}, {"cells", {5, 5}}}, &report);
  EXPECT_NE(grid.description.find("5 x 5"), std::string::npos) << grid.description;
  expect_certified(grid, report, true);
  // The clutter covers the fraction asked of its field.
  const Scenario clutter = make("clutter", 6, Travellers::single, 1, {{"cover", {0.15, 0.15}}}, &report);
  double area = 0.0;
  for (const geometry::Polygon& p : clutter.polygons) area += std::abs(geometry::signed_area(p.vertices()));
  for (const geometry::Circle& c : clutter.circles) area += geometry::kPi * c.radius * c.radius;
  const double field = (value_of(report, "length") - 2.0) * value_of(report, "width");
  EXPECT_NEAR(area / field, 0.15, 0.01 / field + 1e-6);
}

TEST(WorldFamilies, BigSwarmsReachGoalsPastTheArrived) {
  for (const char* family : {"trap", "gap"}) {
    for (const std::size_t n : {10u, 20u}) {
      for (std::uint64_t seed = 1; seed <= 2; ++seed) {
        SCOPED_TRACE(std::string(family) + " x" + std::to_string(n) + " seed " + std::to_string(seed));
        GenerationReport report;
        const Scenario swarm = make(family, seed, Travellers::swarm, n, {}, &report);
        ASSERT_EQ(swarm.robots.size(), n);
        expect_certified(swarm, report, false);
        expect_goals_open(swarm);
      }
    }
  }
}

TEST(WorldFamilies, TeamsAreCertifiedEveryRobot) {
  for (const char* family : {"trap", "gap", "rooms", "clutter", "maze", "cave"}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE(std::string(family) + " seed " + std::to_string(seed));
      GenerationReport report;
      const Scenario swarm = make(family, seed, Travellers::swarm, 5, {}, &report);
      ASSERT_EQ(swarm.robots.size(), 5u);
      EXPECT_EQ(swarm.controller.type, ::formation::scenario::ControllerType::self_organizing);
      expect_certified(swarm, report, false);
      // Every member its own goal, no two overlapping.
      std::set<std::pair<double, double>> goals;
      for (const RobotSpec& r : swarm.robots) goals.insert({r.goal->position.x, r.goal->position.y});
      EXPECT_EQ(goals.size(), 5u);
      expect_goals_open(swarm);
      for (const Travellers t : {Travellers::v, Travellers::platoon}) {
        // A grid maze has no room for a team: corridors only.
        const Scenario team = make(family, seed, t, 3, {}, &report);
        ASSERT_EQ(team.robots.size(), 3u);
        EXPECT_EQ(team.controller.type, ::formation::scenario::ControllerType::leader_follower);
        ASSERT_TRUE(team.formation);
        EXPECT_TRUE(team.formation->params.reconfigure);
        EXPECT_EQ(team.sim.stop, sim::StopCondition::team_arrived);
        EXPECT_EQ(team.robots[0].name, "leader");
        expect_certified(team, report, false);
        expect_same(team, round_trip(team, std::string(family) + "-team"));
      }
    }
  }
}

TEST(WorldFamilies, BadOptionsAreRefused) {
  auto refused = [](const std::string& family, std::map<std::string, ParamRange, std::less<>> params,
                    Travellers t = Travellers::single, std::size_t robots = 1) {
    EXPECT_THROW(make(family, 1, t, robots, std::move(params)), std::invalid_argument) << family;
  };
  refused("nowhere", {});
  refused("open", {});
  refused("gap", {{"depth", {1, 2}}});      // the trap's, not the gap's
  refused("gap", {{"width", {2.0, 1.0}}});  // the wrong way round
  refused("gap", {{"width", {0.1, 1.0}}});  // below its limit
  refused("gap", {{"width", {1.0, std::nan("")}}});
  refused("rooms", {{"rooms", {1.5, 2}}});  // a count
  refused("trap", {}, Travellers::single, 2);
  refused("trap", {}, Travellers::v, 1);
  refused("trap", {}, Travellers::swarm, kMaxFamilyRobots + 1);
  // Ranges that cannot work together are drawn in vain, then refused.
  FamilyOptions o;
  o.family = "maze";
  o.params = {{"width", {2.5, 2.5}}, {"leg", {1.0, 1.0}}, {"turns", {4, 4}}};
  EXPECT_THROW(generate_world(o), PlacementError);
}

TEST(WorldFamilies, ACaveIsItsBitmapAndItsEndsAreApart) {
  GenerationReport report;
  const Scenario s = make("cave", 9, Travellers::single, 1, {{"size", {10, 10}}}, &report);
  ASSERT_TRUE(s.map);
  EXPECT_EQ(s.map->cols(), 100);
  EXPECT_NEAR(s.map->size().x, 10.0, 1e-12);
  // The start in the left quarter, the goal in the right.
  EXPECT_LT(s.robots[0].pose.position.x, s.bounds->min.x + 2.5 + 1e-9);
  EXPECT_GT(s.robots[0].goal->position.x, s.bounds->max.x - 2.5 - 1e-9);
}

TEST(WorldFamilies, AFormationGetsThroughAWallGapOnTheLeadersTrail) {
  // A V of five through a wall with one gap (of 1-3 m, anywhere along it):
  // with the leader's trail every follower comes through to its slot;
  // without it some are stranded at the wall beside the gap.
  std::size_t with_trail = 0;
  std::size_t without = 0;
  constexpr std::uint64_t kWorlds = 8;
  for (std::uint64_t seed = 1; seed <= kWorlds; ++seed) {
    for (const bool trail : {true, false}) {
      Scenario s = make("gap", seed, Travellers::v, 5, {{"width", {1.0, 3.0}}});
      ASSERT_EQ(s.sim.stop, sim::StopCondition::team_arrived);
      s.sim.max_time_s = 200.0;
      s.controller.follower.follow_trail = trail;
      const auto run = make_simulation(s);
      while (!run->done()) run->step();
      const sim::RunMetrics& m = run->metrics();
      ASSERT_TRUE(m.formation);
      const bool in = m.formation->team_arrival_time_s.has_value();
      if (trail) {
        EXPECT_TRUE(in) << "seed " << seed << ": a follower " << m.formation->final_error_m << " m from its slot";
        EXPECT_EQ(m.obstacle_collisions + m.robot_collisions, 0) << "seed " << seed;
        EXPECT_EQ(run->stop_reason(), in ? sim::StopReason::team_arrived : sim::StopReason::max_time);
      }
      (trail ? with_trail : without) += in;
    }
  }
  EXPECT_EQ(with_trail, kWorlds);
  EXPECT_LT(without, kWorlds);
}

}  // namespace
}  // namespace formation::scenario

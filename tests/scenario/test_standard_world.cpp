#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <queue>
#include <string>
#include <vector>

#include "formation/formation/shapes.hpp"
#include "formation/geometry/shapes.hpp"
#include "formation/scenario/scenario.hpp"
#include "formation/scenario/standard_world.hpp"
#include "formation/scenario/writer.hpp"

namespace fs = std::filesystem;
namespace sc = formation::scenario;
namespace geometry = formation::geometry;
using geometry::Vec2;

namespace {

constexpr double kRadius = 0.19;      // the X80's footprint [m]
constexpr double kContact = 1e-9;     // slack for footprints exactly touching [m]
constexpr double kClutterGap = 0.40;  // between clutter obstacles, and from the walls [m]
constexpr double kMaxAcross = 1.5;    // a clutter obstacle's largest circumscribed diameter [m]
constexpr double kMm = 1e-3;          // positions are whole millimetres
// The free area is the one asked for within this (relative, plus absolute
// for the granularity of cells and polygons).
constexpr double kDensityRel = 0.02;
constexpr double kDensityAbs = 0.5;  // [m^2]

const fs::path kSource = FORMATION_SOURCE_DIR;

sc::Scenario make(const std::string& world, std::size_t robots, std::uint64_t seed = 1) {
  sc::StandardWorldOptions o;
  o.world = world;
  o.robots = robots;
  o.seed = seed;
  return sc::standard_world(o);
}

double distance_to_rect(Vec2 p, const geometry::Rect& r) {
  const double dx = std::max({r.min.x - p.x, 0.0, p.x - r.max.x});
  const double dy = std::max({r.min.y - p.y, 0.0, p.y - r.max.y});
  return std::hypot(dx, dy);
}

// Brute force: how far the footprint at p is from the nearest wall and
// obstacle [m], negative on overlap. Every polygon; for a map, every
// occupied cell its bounding box (grown by a cell) touches, which are all
// the cells that could come within the footprint.
double brute_clearance(const sc::Scenario& s, Vec2 p) {
  double c = std::numeric_limits<double>::infinity();
  if (s.bounds) {
    const geometry::Rect& b = *s.bounds;
    c = std::min({c, p.x - b.min.x, b.max.x - p.x, p.y - b.min.y, b.max.y - p.y});
  }
  for (const geometry::Polygon& poly : s.polygons) c = std::min(c, geometry::signed_distance(poly, p));
  if (s.map) {
    const auto& m = *s.map;
    const Vec2 cell = m.cell_size();
    const int c0 = static_cast<int>(std::floor((p.x - kRadius - m.origin().x) / cell.x)) - 1;
    const int c1 = static_cast<int>(std::floor((p.x + kRadius - m.origin().x) / cell.x)) + 1;
    const int r0 = static_cast<int>(std::floor((p.y - kRadius - m.origin().y) / cell.y)) - 1;
    const int r1 = static_cast<int>(std::floor((p.y + kRadius - m.origin().y) / cell.y)) + 1;
    for (int row = r0; row <= r1; ++row) {
      for (int col = c0; col <= c1; ++col) {
        if (!m.occupied(col, row)) continue;
        const geometry::Rect box = m.cell_rect(col, row);
        c = std::min(c, box.contains(p) ? -1.0 : distance_to_rect(p, box));
      }
    }
  }
  return c - kRadius;
}

double free_area(const sc::Scenario& s) {
  const geometry::Rect& b = *s.bounds;
  double area = (b.max.x - b.min.x) * (b.max.y - b.min.y);
  for (const geometry::Polygon& p : s.polygons) area -= geometry::signed_area(p.vertices());
  if (s.map) {
    std::size_t occupied = 0;
    for (int row = 0; row < s.map->rows(); ++row) {
      for (int col = 0; col < s.map->cols(); ++col) occupied += s.map->occupied(col, row) ? 1 : 0;
    }
    area -= static_cast<double>(occupied) * s.map->cell_size().x * s.map->cell_size().y;
  }
  return area;
}

bool whole_mm(double v) { return std::abs(v * 1000.0 - std::round(v * 1000.0)) < 1e-6; }

struct Case {
  std::string world;
  std::size_t robots;
};
// How gtest (and so ctest's test list) shows a case.
void PrintTo(const Case& c, std::ostream* os) { *os << c.world << " world, " << c.robots << " robots"; }
std::string case_name(const ::testing::TestParamInfo<Case>& i) {
  return i.param.world + "_" + std::to_string(i.param.robots);
}

class StandardWorld : public ::testing::TestWithParam<Case> {};

TEST_P(StandardWorld, FootprintsOverlapNeitherEachOtherNorObstacles) {
  const sc::Scenario s = make(GetParam().world, GetParam().robots);
  ASSERT_EQ(s.robots.size(), GetParam().robots);
  const auto w = s.make_world();
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const Vec2 p = s.robots[i].pose.position;
    EXPECT_GE(brute_clearance(s, p), -kContact) << "robot " << i << " at " << p.x << ", " << p.y;
    EXPECT_GE(w.clearance({p, kRadius}, kRadius), 0.0) << "robot " << i;  // what the loader checks
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_GE(distance(p, s.robots[j].pose.position), 2 * kRadius - kContact) << i << " and " << j;
    }
  }
}

TEST_P(StandardWorld, GoalsAreFreePointsAndDoNotOverlap) {
  const sc::Scenario s = make(GetParam().world, GetParam().robots);
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    ASSERT_TRUE(s.robots[i].goal) << i;
    const Vec2 g = s.robots[i].goal->position;
    EXPECT_GE(brute_clearance(s, g), -kContact) << "goal " << i << " at " << g.x << ", " << g.y;
    // All robots can stand at their goals at once.
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_GE(distance(g, s.robots[j].goal->position), 2 * kRadius - kContact) << i << " and " << j;
    }
  }
}

TEST_P(StandardWorld, FreeAreaIsTheAreaPerRobotTimesTheRobots) {
  const sc::Scenario s = make(GetParam().world, GetParam().robots);
  const double asked = 2.5 * static_cast<double>(GetParam().robots);
  EXPECT_NEAR(free_area(s), asked, kDensityRel * asked + kDensityAbs);
}

TEST_P(StandardWorld, SameSeedSameScenarioAnotherSeedAnother) {
  const sc::Scenario a = make(GetParam().world, GetParam().robots, 7);
  const sc::Scenario b = make(GetParam().world, GetParam().robots, 7);
  const sc::Scenario c = make(GetParam().world, GetParam().robots, 8);
  // Exactly: the same seed must give the same numbers, bit for bit.
  ASSERT_EQ(a.robots.size(), b.robots.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    EXPECT_EQ(a.robots[i].pose.position, b.robots[i].pose.position);
    EXPECT_EQ(a.robots[i].pose.theta, b.robots[i].pose.theta);
    EXPECT_EQ(a.robots[i].goal->position, b.robots[i].goal->position);
    differs = differs || a.robots[i].pose.position != c.robots[i].pose.position;
  }
  EXPECT_TRUE(differs);
  ASSERT_EQ(a.polygons.size(), b.polygons.size());
  for (std::size_t i = 0; i < a.polygons.size(); ++i) EXPECT_EQ(a.polygons[i].vertices(), b.polygons[i].vertices());
  ASSERT_EQ(a.map.has_value(), b.map.has_value());
  if (a.map) {
    ASSERT_EQ(a.map->cols(), b.map->cols());
    bool map_differs = a.map->cols() != c.map->cols();
    for (int row = 0; row < a.map->rows(); ++row) {
      for (int col = 0; col < a.map->cols(); ++col) {
        ASSERT_EQ(a.map->occupied(col, row), b.map->occupied(col, row)) << col << ", " << row;
        map_differs = map_differs || a.map->occupied(col, row) != c.map->occupied(col, row);
      }
    }
    EXPECT_TRUE(map_differs);
  }
}

TEST_P(StandardWorld, RunsTheStandardNavigation) {
  const sc::Scenario s = make(GetParam().world, GetParam().robots);
  EXPECT_EQ(s.name, "bench/" + GetParam().world + "-" + std::to_string(GetParam().robots));
  EXPECT_EQ(s.controller.type, ::formation::scenario::ControllerType::self_organizing);
  EXPECT_NEAR(s.sim.dt_s, 0.1, 1e-12);
  EXPECT_NEAR(s.sim.max_time_s, 300.0, 1e-9);
  EXPECT_EQ(s.sim.stop, formation::sim::StopCondition::all_arrived);
  EXPECT_TRUE(s.bounds.has_value());
  for (const auto& r : s.robots) {
    EXPECT_TRUE(whole_mm(r.pose.position.x) && whole_mm(r.pose.position.y));
    EXPECT_GT(r.pose.theta, -formation::geometry::kPi - 1e-12);
    EXPECT_LE(r.pose.theta, formation::geometry::kPi);
  }
  EXPECT_NE(sc::make_simulation(s), nullptr);
}

INSTANTIATE_TEST_SUITE_P(Worlds, StandardWorld,
                         ::testing::Values(Case{"open", 1}, Case{"open", 20}, Case{"open", 1000}, Case{"cave", 1},
                                           Case{"cave", 20}, Case{"cave", 1000}, Case{"clutter", 1},
                                           Case{"clutter", 20}, Case{"clutter", 1000}),
                         case_name);

TEST(StandardWorld, OpenGoalsAreTheStartsMirroredThroughTheCentre) {
  // The open arena is symmetric and starts do not overlap, so no goal needs nudging.
  const sc::Scenario s = make("open", 300);
  for (const auto& r : s.robots) {
    EXPECT_NEAR(r.goal->position.x, -r.pose.position.x, kMm / 2);
    EXPECT_NEAR(r.goal->position.y, -r.pose.position.y, kMm / 2);
  }
}

TEST(StandardWorld, RobotsSpreadOverTheWholeArena) {
  // Uniform placement: each quadrant of the open arena holds about a
  // quarter (the binomial standard deviation for 2000 robots is ~19).
  const sc::Scenario s = make("open", 2000);
  int quadrant[4] = {0, 0, 0, 0};
  for (const auto& r : s.robots) ++quadrant[(r.pose.position.x > 0 ? 1 : 0) + (r.pose.position.y > 0 ? 2 : 0)];
  for (int q : quadrant) EXPECT_NEAR(q, 500, 80);
}

TEST(StandardWorld, CaveFreeSpaceIsOneConnectedRegion) {
  for (const std::size_t robots : {20u, 1000u}) {
    const sc::Scenario s = make("cave", robots);
    const auto& m = *s.map;
    EXPECT_NEAR(m.cell_size().x, 0.2, 1e-12);
    const int n = m.cols();
    auto at = [n](int col, int row) { return static_cast<std::size_t>(row) * n + col; };
    // Free cells, 4-connected: one region.
    std::vector<char> seen(static_cast<std::size_t>(n) * m.rows(), 0);
    std::size_t free_cells = 0, reached = 0;
    int start_col = -1, start_row = -1;
    for (int row = 0; row < m.rows(); ++row) {
      for (int col = 0; col < n; ++col) {
        if (m.occupied(col, row)) continue;
        ++free_cells;
        start_col = col;
        start_row = row;
      }
    }
    ASSERT_GT(free_cells, 0u);
    std::queue<std::pair<int, int>> q;
    q.push({start_col, start_row});
    seen[at(start_col, start_row)] = 1;
    while (!q.empty()) {
      const auto [col, row] = q.front();
      q.pop();
      ++reached;
      const int dc[4] = {1, -1, 0, 0}, dr[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int c = col + dc[k], r = row + dr[k];
        if (c < 0 || r < 0 || c >= n || r >= m.rows() || m.occupied(c, r) || seen[at(c, r)]) continue;
        seen[at(c, r)] = 1;
        q.push({c, r});
      }
    }
    EXPECT_EQ(reached, free_cells) << robots << " robots";
    // The cave's border is rock: walls of its own, besides the bounds.
    for (int k = 0; k < n; ++k) {
      EXPECT_TRUE(m.occupied(k, 0) && m.occupied(k, m.rows() - 1) && m.occupied(0, k) && m.occupied(n - 1, k));
    }
    // Roughly 50-65 % free.
    const double fraction = free_area(s) / ((s.bounds->max.x - s.bounds->min.x) * (s.bounds->max.y - s.bounds->min.y));
    EXPECT_GE(fraction, 0.5);
    EXPECT_LE(fraction, 0.65);
  }
}

TEST(StandardWorld, ClutterObstaclesAreSmallConvexAndApart) {
  const sc::Scenario s = make("clutter", 1000);
  ASSERT_FALSE(s.polygons.empty());
  const geometry::Rect& b = *s.bounds;
  double covered = 0.0;
  for (const auto& p : s.polygons) {
    EXPECT_GE(p.size(), 3u);
    EXPECT_LE(p.size(), 6u);
    const auto& v = p.vertices();
    for (std::size_t i = 0; i < v.size(); ++i) {
      // Convex, counter-clockwise: every turn is to the left.
      const Vec2 a = v[i], c = v[(i + 1) % v.size()], d = v[(i + 2) % v.size()];
      EXPECT_GT(cross(c - a, d - c), 0.0);
      for (const Vec2& u : v) EXPECT_LE(distance(u, v[i]), kMaxAcross + 2 * kMm);
      EXPECT_GE(v[i].x - b.min.x, kClutterGap - kMm);
      EXPECT_GE(b.max.x - v[i].x, kClutterGap - kMm);
      EXPECT_GE(v[i].y - b.min.y, kClutterGap - kMm);
      EXPECT_GE(b.max.y - v[i].y, kClutterGap - kMm);
    }
    covered += geometry::signed_area(v);
  }
  // Pairwise at least the gap apart (brute force over pairs whose boxes come near).
  for (std::size_t i = 0; i < s.polygons.size(); ++i) {
    const auto bi = s.polygons[i].bounds();
    for (std::size_t j = 0; j < i; ++j) {
      const auto bj = s.polygons[j].bounds();
      if (bi.min.x - kClutterGap > bj.max.x || bj.min.x - kClutterGap > bi.max.x || bi.min.y - kClutterGap > bj.max.y ||
          bj.min.y - kClutterGap > bi.max.y) {
        continue;
      }
      double d = std::numeric_limits<double>::infinity();
      const auto& P = s.polygons[i];
      const auto& Q = s.polygons[j];
      for (std::size_t e = 0; e < P.size(); ++e) {
        for (std::size_t f = 0; f < Q.size(); ++f) {
          if (geometry::segments_intersect(P.edge(e), Q.edge(f))) d = 0.0;
        }
        for (const Vec2& u : Q.vertices()) d = std::min(d, geometry::distance(P.edge(e), u));
      }
      for (std::size_t f = 0; f < Q.size(); ++f) {
        for (const Vec2& u : P.vertices()) d = std::min(d, geometry::distance(Q.edge(f), u));
      }
      EXPECT_GE(d, kClutterGap - kContact) << "obstacles " << i << " and " << j;
    }
  }
  const double fraction = covered / ((b.max.x - b.min.x) * (b.max.y - b.min.y));
  EXPECT_GE(fraction, 0.15);
  EXPECT_LE(fraction, 0.20);
}

TEST(StandardWorld, ACommonGoalMustBeFree) {
  sc::StandardWorldOptions o;
  o.world = "open";
  o.robots = 20;
  o.goal = Vec2{0.5, -0.25};
  const sc::Scenario s = sc::standard_world(o);
  ASSERT_TRUE(s.goal);
  for (const auto& r : s.robots) EXPECT_EQ(r.goal->position, (Vec2{0.5, -0.25}));
  o.goal = Vec2{100.0, 0.0};  // outside the arena
  EXPECT_THROW(sc::standard_world(o), sc::PlacementError);
  try {
    sc::standard_world(o);
  } catch (const sc::PlacementError& e) {
    EXPECT_NE(std::string(e.what()).find("nearest free point"), std::string::npos) << e.what();
  }
}

TEST(StandardWorld, BadOptionsAreRefused) {
  sc::StandardWorldOptions o;
  o.robots = 0;
  EXPECT_THROW(sc::standard_world(o), std::invalid_argument);
  o.robots = 5;
  o.world = "moon";
  EXPECT_THROW(sc::standard_world(o), std::invalid_argument);
  o.world = "open";
  o.area_per_robot_m2 = 0.1;
  EXPECT_THROW(sc::standard_world(o), std::invalid_argument);
  o.area_per_robot_m2 = std::nan("");
  EXPECT_THROW(sc::standard_world(o), std::invalid_argument);
  EXPECT_TRUE(sc::is_standard_world("cave"));
  EXPECT_FALSE(sc::is_standard_world("Cave"));
}

TEST(StandardWorld, ADenserSwarmStillFits) {
  sc::StandardWorldOptions o;
  o.world = "clutter";
  o.robots = 500;
  o.area_per_robot_m2 = sc::kMinAreaPerRobot;
  const sc::Scenario s = sc::standard_world(o);
  EXPECT_EQ(s.robots.size(), 500u);
  const double asked = sc::kMinAreaPerRobot * 500;
  // Grown when it cannot take them, so never denser than asked.
  EXPECT_GE(free_area(s), asked * (1 - kDensityRel));
}

// Writes a scenario with to_yaml (and its map's PNG) and loads it back.
sc::Scenario round_trip(const sc::Scenario& s, const std::string& stem) {
  const fs::path dir = fs::path(::testing::TempDir()) / "formation_test_standard_world";
  fs::create_directories(dir);
  sc::YamlOptions yaml;
  if (s.map) {
    s.map->save_png((dir / (stem + ".png")).string());
    yaml.map_image = stem + ".png";
  }
  const fs::path file = dir / (stem + ".yaml");
  std::ofstream(file) << sc::to_yaml(s, yaml);
  return sc::load(file);
}

TEST(StandardWorld, TheWrittenFileLoadsBackExactly) {
  for (const std::string world : {"open", "cave", "clutter"}) {
    const sc::Scenario s = make(world, 200);
    const sc::Scenario back = round_trip(s, world);
    // Exactly: the file is meant to reproduce the scenario bit for bit.
    EXPECT_EQ(back.name, s.name);
    EXPECT_EQ(back.seed, s.seed);
    EXPECT_EQ(back.bounds->min, s.bounds->min);
    EXPECT_EQ(back.bounds->max, s.bounds->max);
    ASSERT_EQ(back.polygons.size(), s.polygons.size());
    for (std::size_t i = 0; i < s.polygons.size(); ++i)
      EXPECT_EQ(back.polygons[i].vertices(), s.polygons[i].vertices());
    ASSERT_EQ(back.map.has_value(), s.map.has_value()) << world;
    if (s.map) {
      EXPECT_EQ(back.map->origin(), s.map->origin());
      EXPECT_EQ(back.map->size(), s.map->size());
      ASSERT_EQ(back.map->cols(), s.map->cols());
      ASSERT_EQ(back.map->rows(), s.map->rows());
      for (int row = 0; row < s.map->rows(); ++row) {
        for (int col = 0; col < s.map->cols(); ++col) {
          ASSERT_EQ(back.map->occupied(col, row), s.map->occupied(col, row)) << col << ", " << row;
        }
      }
    }
    ASSERT_EQ(back.robots.size(), s.robots.size());
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      EXPECT_EQ(back.robots[i].name, s.robots[i].name);
      EXPECT_EQ(back.robots[i].pose.position, s.robots[i].pose.position) << world << " robot " << i;
      EXPECT_EQ(back.robots[i].pose.theta, s.robots[i].pose.theta) << world << " robot " << i;
      EXPECT_EQ(back.robots[i].goal->position, s.robots[i].goal->position) << world << " robot " << i;
      EXPECT_EQ(back.robots[i].goal->tolerance_m, s.robots[i].goal->tolerance_m);
    }
    EXPECT_EQ(back.controller.type, s.controller.type);
    EXPECT_EQ(back.sim.stop, s.sim.stop);
  }
}

TEST(StandardWorld, ToYamlWritesChangedParameters) {
  sc::Scenario s = make("open", 3);
  s.controller.velocity_potential.k_a = 1.5;
  s.controller.velocity_potential.hold_side = !s.controller.velocity_potential.hold_side;
  const sc::Scenario back = round_trip(s, "params");
  EXPECT_NEAR(back.controller.velocity_potential.k_a, 1.5, 1e-12);
  EXPECT_EQ(back.controller.velocity_potential.hold_side, s.controller.velocity_potential.hold_side);
}

// Every bundled formation reads back from to_yaml as it was: its
// controller (navigator and follower parameters), sim and formation.
TEST(StandardWorld, ToYamlWritesFormationsThatLoadBackTheSame) {
  for (const std::string name : {"ch9-v-hexagon", "ch9-platoon", "ch9-v-circle", "ch9-x80-v-narrow-passage"}) {
    const sc::Scenario s = sc::load(kSource / "scenarios" / "thesis" / (name + ".yaml"));
    ASSERT_TRUE(s.formation) << name;
    const sc::Scenario back = round_trip(s, name);
    EXPECT_EQ(back.controller.type, ::formation::scenario::ControllerType::leader_follower);
    EXPECT_EQ(back.sim.dt_s, s.sim.dt_s);
    EXPECT_EQ(back.sim.max_time_s, s.sim.max_time_s);
    EXPECT_EQ(back.sim.stop, s.sim.stop);
    EXPECT_EQ(back.sim.leader, s.sim.leader);
    EXPECT_EQ(back.controller.velocity_potential.v_max, s.controller.velocity_potential.v_max);
    EXPECT_EQ(back.controller.follower.v_max, s.controller.follower.v_max);
    EXPECT_EQ(back.controller.follower.k, s.controller.follower.k);
    EXPECT_EQ(back.controller.follower.avoid_radius, s.controller.follower.avoid_radius);
    ASSERT_TRUE(back.formation) << name;
    const auto& a = s.formation->params;
    const auto& b = back.formation->params;
    EXPECT_EQ(b.shape, a.shape) << name;
    EXPECT_EQ(b.spacing_m, a.spacing_m);
    EXPECT_EQ(b.angle_rad, a.angle_rad) << name;
    EXPECT_EQ(b.reference, a.reference);
    EXPECT_EQ(b.reconfigure, a.reconfigure);
    EXPECT_EQ(b.min_angle_rad, a.min_angle_rad);
    EXPECT_EQ(b.reopen_distance_m, a.reopen_distance_m);
    EXPECT_EQ(b.settle_time_s, a.settle_time_s);
    ASSERT_EQ(back.formation->leader_motion.has_value(), s.formation->leader_motion.has_value());
    if (s.formation->leader_motion) {
      EXPECT_EQ(back.formation->leader_motion->v, s.formation->leader_motion->v);
      EXPECT_EQ(back.formation->leader_motion->omega, s.formation->leader_motion->omega) << name;
    }
  }
}

TEST(PlaceRobots, NewRobotsInABundledScenariosWorld) {
  sc::Scenario s = sc::load(kSource / "scenarios" / "thesis" / "ch8-concave.yaml");
  const auto goal = s.goal;
  ASSERT_TRUE(goal);
  const sc::Scenario file = s;
  sc::place_robots(s, {40, 3, std::nullopt});
  ASSERT_EQ(s.robots.size(), 40u);
  EXPECT_FALSE(s.formation);
  // The file's controller and sim settings are kept.
  EXPECT_EQ(s.controller.type, file.controller.type);
  EXPECT_EQ(s.controller.velocity_potential.v_max, file.controller.velocity_potential.v_max);
  EXPECT_EQ(s.sim.max_time_s, file.sim.max_time_s);
  EXPECT_EQ(s.sim.stop, file.sim.stop);
  const auto w = s.make_world();
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const Vec2 p = s.robots[i].pose.position;
    EXPECT_GE(brute_clearance(s, p), -kContact) << i;
    EXPECT_GE(w.clearance({p, kRadius}, kRadius), 0.0) << i;
    EXPECT_EQ(s.robots[i].goal->position, goal->position);  // the file's goal, common to all
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE(distance(p, s.robots[j].pose.position), 2 * kRadius - kContact);
  }
  // A world too small for the robots asked is an error, not a hang.
  sc::Scenario again = sc::load(kSource / "scenarios" / "thesis" / "ch8-concave.yaml");
  EXPECT_THROW(sc::place_robots(again, {5000, 3, std::nullopt}), sc::PlacementError);
  // A goal inside the obstacle is refused.
  EXPECT_THROW(sc::place_robots(again, {5, 3, Vec2{3.0, 1.0}}), sc::PlacementError);
}

TEST(PlaceRobots, AFormationKeepsItsLeaderAndPutsTheFollowersInTheirSlots) {
  sc::Scenario s = sc::load(kSource / "scenarios" / "thesis" / "ch9-v-hexagon.yaml");
  const sc::Scenario file = s;
  const sc::RobotSpec leader = s.robots[s.sim.leader];
  sc::place_robots(s, {7, 3, std::nullopt});
  ASSERT_EQ(s.robots.size(), 7u);
  ASSERT_TRUE(s.formation);
  EXPECT_EQ(s.controller.type, ::formation::scenario::ControllerType::leader_follower);
  EXPECT_EQ(s.sim.stop, file.sim.stop);
  EXPECT_EQ(s.sim.max_time_s, file.sim.max_time_s);
  EXPECT_EQ(s.sim.leader, 0u);
  EXPECT_EQ(s.robots[0].name, leader.name);
  EXPECT_EQ(s.robots[0].pose.position, leader.pose.position);
  const auto slots =
      formation::formation::v_slots(6, file.formation->params.spacing_m, file.formation->params.angle_rad);
  for (std::size_t i = 1; i < s.robots.size(); ++i) {
    const Vec2 want = formation::formation::slot_position(leader.pose, slots[i - 1]);
    EXPECT_NEAR(distance(s.robots[i].pose.position, want), 0.0, 1e-12) << i;
    EXPECT_EQ(s.robots[i].pose.theta, leader.pose.theta);
  }
  // Written and read back, it is the same formation of seven.
  const sc::Scenario back = round_trip(s, "v-hexagon-7");
  ASSERT_EQ(back.robots.size(), 7u);
  ASSERT_TRUE(back.formation);
  EXPECT_EQ(back.formation->params.shape, file.formation->params.shape);
  EXPECT_EQ(back.sim.leader, 0u);
  // Slots that leave the arena are refused, with the count that fits.
  sc::Scenario many = file;
  EXPECT_THROW(sc::place_robots(many, {60, 3, std::nullopt}), sc::PlacementError);
}

}  // namespace

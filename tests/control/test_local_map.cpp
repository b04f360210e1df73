#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <queue>
#include <random>
#include <vector>

#include "formation/control/local_map.hpp"
#include "formation/geometry/angle.hpp"

namespace formation::control {
namespace {

using geometry::Pose2;
using geometry::Vec2;

// One reading from a robot at `pose`, its sensor at the centre, along
// `bearing_deg`, ending at `range` (a hit) or seeing nothing to max range.
RangeObservation reading(double bearing_deg, double range, bool hit, double fov_deg = 0.0) {
  RangeObservation r;
  r.bearing_rad = geometry::deg_to_rad(bearing_deg);
  r.range_m = range;
  r.max_range_m = 2.0;
  r.hit = hit;
  r.fov_rad = geometry::deg_to_rad(fov_deg);
  return r;
}

// Marks the cell at world point p by a reading that ends there, taken
// from `from` (default: 0.5 m west of p).
void mark(LocalMap& map, Vec2 p, std::optional<Vec2> from = std::nullopt) {
  const Vec2 o = from.value_or(p - Vec2{0.5, 0.0});
  const RangeObservation r = reading(0.0, distance(o, p), true);
  map.integrate({o, geometry::angle_of(p - o)}, std::span(&r, 1), {});
}

TEST(LocalMap, AReadingMarksWhereItEndsAndABeamThroughClearsIt) {
  LocalMap map;
  EXPECT_TRUE(map.empty());
  mark(map, {1.03, 0.02});
  EXPECT_TRUE(map.occupied(map.cell_of({1.03, 0.02})));
  EXPECT_EQ(map.occupied_count(), 1u);
  // The same cell seen through, from elsewhere, a few times: forgotten (a
  // robot that passed by, not a wall).
  const RangeObservation through = reading(90.0, 2.0, false);
  for (int k = 0; k < 4; ++k) map.integrate({{1.03, -1.0}, 0.0}, std::span(&through, 1), {});
  EXPECT_FALSE(map.occupied(map.cell_of({1.03, 0.02})));
  EXPECT_TRUE(map.empty());
}

TEST(LocalMap, ReadingsOfTeammatesAndBeyondTheHitRangeMarkNothing) {
  LocalMapParams p;
  LocalMap map(p);
  const RangeObservation far = reading(0.0, p.max_hit_range_m + 0.1, true);
  map.integrate({{0, 0}, 0.0}, std::span(&far, 1), {});
  EXPECT_TRUE(map.empty());
  const RangeObservation near = reading(0.0, 0.6, true);
  const geometry::Circle mate{{0.8, 0.0}, 0.19};
  map.integrate({{0, 0}, 0.0}, std::span(&near, 1), std::span(&mate, 1));
  EXPECT_TRUE(map.empty());
  map.integrate({{0, 0}, 0.0}, std::span(&near, 1), {});
  EXPECT_FALSE(map.empty());
}

TEST(LocalMap, CostsGrowFromAMarkedCellAsItsParametersSay) {
  LocalMapParams p;
  LocalMap map(p);
  const Vec2 at{2.01, -0.99};
  mark(map, at);
  const auto c = map.cell_of(at);
  // Brute force: every cell's cost from its centre's distance to the mark's.
  for (int dy = -15; dy <= 15; ++dy) {
    for (int dx = -15; dx <= 15; ++dx) {
      const LocalMap::Cell n{c.x + dx, c.y + dy};
      const double d = distance(map.centre_of(n), map.centre_of(c));
      const CellCost want = d <= p.lethal_radius_m                              ? CellCost::lethal
                            : d <= p.lethal_radius_m + p.inflation_m            ? CellCost::inflated
                            : d <= p.lethal_radius_m + p.inflation_m + p.soft_m ? CellCost::soft
                                                                                : CellCost::free;
      EXPECT_EQ(map.cost(n), want) << dx << "," << dy;
    }
  }
}

// Every cell's cost from its centre's distance to the nearest occupied
// cell's, by brute force over the cells within reach.
CellCost brute_cost(const LocalMap& map, const LocalMapParams& p, LocalMap::Cell c) {
  const double r_soft = p.lethal_radius_m + p.inflation_m + p.soft_m;
  const int reach = static_cast<int>(std::ceil(r_soft / p.cell_m));
  double nearest = std::numeric_limits<double>::infinity();
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const LocalMap::Cell n{c.x + dx, c.y + dy};
      if (map.occupied(n)) nearest = std::min(nearest, distance(map.centre_of(n), map.centre_of(c)));
    }
  }
  return nearest <= p.lethal_radius_m                   ? CellCost::lethal
         : nearest <= p.lethal_radius_m + p.inflation_m ? CellCost::inflated
         : nearest <= r_soft                            ? CellCost::soft
                                                        : CellCost::free;
}

TEST(LocalMap, CostsAgreeWithTheOccupiedCellsHoweverMarksAndClearsInterleaveWithQueries) {
  // A robot among moving neighbours: readings that mark and clear cells,
  // with costs asked for now and then (the soft ring is filled only when a
  // query needs it, and must then be what every change spread at once
  // would have made it).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> range(0.05, 1.5);
  std::bernoulli_distribution hit(0.6), ask(0.15);
  const LocalMapParams p;
  LocalMap map(p);
  std::optional<LocalMap::Cell> lo, hi;  // the box of every cell ever occupied
  int asked = 0, soft_seen = 0;
  for (int step = 0; step < 300; ++step) {
    const Pose2 pose{{u(rng), u(rng)}, geometry::kPi * u(rng)};
    std::vector<RangeObservation> rs;
    for (int k = 0; k < 6; ++k) rs.push_back(reading(180.0 * u(rng), range(rng), hit(rng), k % 2 ? 15.0 : 0.0));
    map.integrate(pose, rs, {});
    for (int y = -60; y <= 60; ++y) {
      for (int x = -60; x <= 60; ++x) {
        if (!map.occupied({x, y})) continue;
        lo = LocalMap::Cell{std::min(lo ? lo->x : x, x), std::min(lo ? lo->y : y, y)};
        hi = LocalMap::Cell{std::max(hi ? hi->x : x, x), std::max(hi ? hi->y : y, y)};
      }
    }
    if (!ask(rng)) continue;
    ++asked;
    // Near the robot now, where the changes were.
    const LocalMap::Cell at = map.cell_of(pose.position);
    for (int dy = -25; dy <= 25; dy += 2) {
      for (int dx = -25; dx <= 25; dx += 2) {
        const LocalMap::Cell c{at.x + dx, at.y + dy};
        const CellCost want = brute_cost(map, p, c);
        soft_seen += want == CellCost::soft;
        ASSERT_EQ(map.cost(c), want) << step << ": " << c.x << "," << c.y;
        ASSERT_EQ(map.costs_at_least(c, CellCost::inflated), want >= CellCost::inflated);
        ASSERT_EQ(map.costs_at_least(c, CellCost::lethal), want == CellCost::lethal);
      }
    }
  }
  EXPECT_GT(asked, 20);
  EXPECT_GT(soft_seen, 100);
  // The box plan_path searches holds every tile a cost ever reached.
  ASSERT_TRUE(lo && map.extent());
  // (The soft disc's farthest cell along an axis.)
  const auto reach = static_cast<int>(std::floor((p.lethal_radius_m + p.inflation_m + p.soft_m) / p.cell_m + 1e-9));
  EXPECT_EQ(map.extent()->first.x, ((lo->x - reach) >> 4) * 16);
  EXPECT_EQ(map.extent()->first.y, ((lo->y - reach) >> 4) * 16);
  EXPECT_EQ(map.extent()->second.x, ((hi->x + reach) >> 4) * 16 + 15);
  EXPECT_EQ(map.extent()->second.y, ((hi->y + reach) >> 4) * 16 + 15);
}

TEST(LocalMap, ANearEchoOfAWideBeamMarksWhereBothItsEdgesEndToo) {
  // A 20 degree beam reads 0.8 m: what echoed may be anywhere across it,
  // 0.14 m either side of the axis.
  const RangeObservation wide = reading(0.0, 0.8, true, 20.0);
  const Vec2 axis_end{0.8, 0.0};
  const Vec2 left_end = 0.8 * geometry::unit(geometry::deg_to_rad(10.0));
  const Vec2 right_end = 0.8 * geometry::unit(geometry::deg_to_rad(-10.0));
  LocalMapParams p;
  p.edge_hit_range_m = 1.0;
  LocalMap map(p);
  map.integrate({{0, 0}, 0.0}, std::span(&wide, 1), {});
  EXPECT_EQ(map.occupied_count(), 3u);
  for (const Vec2 q : {axis_end, left_end, right_end}) EXPECT_TRUE(map.occupied(map.cell_of(q)));
  // Farther than edge_hit_range_m, or with it 0: the axis alone.
  p.edge_hit_range_m = 0.7;
  LocalMap beyond(p);
  beyond.integrate({{0, 0}, 0.0}, std::span(&wide, 1), {});
  EXPECT_EQ(beyond.occupied_count(), 1u);
  EXPECT_TRUE(beyond.occupied(beyond.cell_of(axis_end)));
  p.edge_hit_range_m = 0.0;
  LocalMap axis_only(p);
  axis_only.integrate({{0, 0}, 0.0}, std::span(&wide, 1), {});
  EXPECT_EQ(axis_only.occupied_count(), 1u);
}

TEST(LocalMap, ABlockedCellStaysThroughBeamsAndHitsUntilCleared) {
  LocalMap map;
  const Vec2 at{1.03, 0.02};
  map.mark_blocked(at);
  map.mark_blocked(at);  // once is enough; twice counts once
  EXPECT_EQ(map.occupied_count(), 1u);
  EXPECT_EQ(map.cost(map.cell_of(at + Vec2{0.1, 0.0})), CellCost::lethal);
  // Beams through it, many times, as would clear a sensed cell.
  const RangeObservation through = reading(90.0, 2.0, false);
  for (int k = 0; k < 20; ++k) map.integrate({{1.03, -1.0}, 0.0}, std::span(&through, 1), {});
  EXPECT_TRUE(map.occupied(map.cell_of(at)));
  // A hit there and beams through again: still one occupied cell.
  mark(map, at);
  for (int k = 0; k < 20; ++k) map.integrate({{1.03, -1.0}, 0.0}, std::span(&through, 1), {});
  EXPECT_EQ(map.occupied_count(), 1u);
  EXPECT_EQ(map.cost(map.cell_of(at + Vec2{0.1, 0.0})), CellCost::lethal);
  map.clear();
  EXPECT_TRUE(map.empty());
  EXPECT_EQ(map.cost(map.cell_of(at)), CellCost::free);
}

TEST(LocalMap, SegmentBelowAgreesWithDenseSamplingOfTheSegment) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  LocalMap map;
  for (int k = 0; k < 6; ++k) mark(map, {u(rng), u(rng)});
  for (int trial = 0; trial < 400; ++trial) {
    const Vec2 a{2 * u(rng), 2 * u(rng)}, b{2 * u(rng), 2 * u(rng)};
    bool dense = true;
    for (int s = 0; s <= 20000 && dense; ++s) {
      const Vec2 q = a + (b - a) * (s / 20000.0);
      dense = map.cost(map.cell_of(q)) < CellCost::lethal;
    }
    // The walk visits every cell the segment crosses, so it can only be
    // stricter than sampling (corner grazes sampling steps over).
    if (!dense) {
      EXPECT_FALSE(map.segment_below(a, b, CellCost::lethal)) << trial;
    }
  }
}

TEST(PlanPath, GoesRoundAWallThroughNoLethalCellAndNotMuchLongerThanTheWayRound) {
  LocalMap map;
  for (double y = -2.0; y <= 2.0; y += 0.025) mark(map, {1.0, y});  // a wall x = 1, |y| <= 2
  const auto path = plan_path(map, {0, 0}, {2, 0}, 3.0, 1'000'000);
  ASSERT_TRUE(path);
  EXPECT_EQ(path->front(), (Vec2{0, 0}));
  EXPECT_EQ(path->back(), (Vec2{2, 0}));
  double length = 0.0;
  for (std::size_t k = 1; k < path->size(); ++k) {
    length += distance((*path)[k - 1], (*path)[k]);
    EXPECT_LT(map.cost(map.cell_of((*path)[k])), CellCost::lethal) << k;
    // Neighbouring cells, but for the ends (the points themselves).
    if (k > 1 && k + 1 < path->size()) {
      EXPECT_LE(distance((*path)[k - 1], (*path)[k]), std::sqrt(2.0) * map.cell_m() + 1e-9);
    }
  }
  // Round an end: at least twice the way from (0, 0) to (1, +-(2 + r)); the
  // costs keep it off by the soft margin where there is room, and 8
  // neighbours make it up to 8 % longer than straight, with the arc round
  // the soft margin at the end.
  const LocalMapParams p;
  EXPECT_GT(length, 2.0 * std::hypot(1.0, 2.0 + p.lethal_radius_m));
  EXPECT_LT(length, 1.15 * 2.0 * std::hypot(1.0, 2.0 + p.lethal_radius_m + p.inflation_m + p.soft_m));
}

TEST(PlanPath, NoneOutOfARingAndOneOnceARobotLeftInsideWalksOut) {
  LocalMap map;
  for (int k = 0; k < 400; ++k) {
    const double a = 2.0 * geometry::kPi * k / 400.0;
    mark(map, {1.5 * std::cos(a), 1.5 * std::sin(a)}, Vec2{0, 0});
  }
  EXPECT_FALSE(plan_path(map, {0, 0}, {4, 0}, 3.0, 1'000'000));
  // Inside a lethal zone, a path leaves it.
  LocalMap near;
  mark(near, {0.1, 0.0});
  ASSERT_EQ(near.cost(near.cell_of({0, 0})), CellCost::lethal);
  EXPECT_TRUE(plan_path(near, {0, 0}, {-2, 0}, 3.0, 1'000'000));
}

TEST(PlanPath, RefusesABoxLargerThanItsBudget) {
  LocalMap map;
  mark(map, {0.5, 0.0});
  EXPECT_FALSE(plan_path(map, {0, 0}, {100, 100}, 3.0, 10'000));
}

TEST(PlanPath, TowardAGoalBeyondItsWindowLeavesTheWindowRoundWhatWasSensed) {
  LocalMap map;
  for (double y = -2.0; y <= 2.0; y += 0.025) mark(map, {1.0, y});  // a wall x = 1, |y| <= 2
  // The box to (100, 30) would be 1.5 million cells, over the budget; the
  // window keeps it to 20 m square about the robot.
  ASSERT_FALSE(plan_path(map, {0, 0}, {100, 30}, 3.0, 1'000'000));
  const auto path = plan_path(map, {0, 0}, {100, 30}, 3.0, 1'000'000, 10.0);
  ASSERT_TRUE(path);
  EXPECT_EQ(path->back(), (Vec2{100, 30}));
  const Vec2 exit = (*path)[path->size() - 2];
  EXPECT_NEAR(exit.x, 10.0, map.cell_m());  // it leaves by the side facing the goal
  for (std::size_t k = 0; k + 1 < path->size(); ++k) {
    EXPECT_LT(map.cost(map.cell_of((*path)[k])), CellCost::lethal) << k;
    EXPECT_LE(std::abs((*path)[k].x), 10.0 + map.cell_m()) << k;
    EXPECT_LE(std::abs((*path)[k].y), 10.0 + map.cell_m()) << k;
  }
  // Round the wall's end, not through it: somewhere beyond |y| = 2.
  EXPECT_TRUE(std::any_of(path->begin(), path->end(), [](Vec2 q) { return std::abs(q.y) > 2.0; }));
}

// The cost of a path as plan_path weighs it: each step's length in cells
// times the weight of the cell stepped into.
double path_cost(const LocalMap& map, const std::vector<Vec2>& path) {
  double cost = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const LocalMap::Cell p = map.cell_of(path[k - 1]), q = map.cell_of(path[k]);
    const bool diagonal = p.x != q.x && p.y != q.y;
    cost += (diagonal ? std::sqrt(2.0) : 1.0) * step_weight(map.cost(q));
  }
  return cost;
}

TEST(PlanPath, FindsAsCheapAWayAsDijkstraOverTheWholeBox) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int trial = 0; trial < 40; ++trial) {
    LocalMap map;
    for (int k = 0; k < 12; ++k) mark(map, {u(rng), u(rng)});
    const Vec2 from{-2.0, u(rng)}, to{2.0, u(rng)};
    const auto path = plan_path(map, from, to, 1.0, 1'000'000);
    // Dijkstra over every cell of the same box, by brute force.
    using Cell = LocalMap::Cell;
    const Cell a = map.cell_of(from), b = map.cell_of(to);
    const auto e = map.extent();
    ASSERT_TRUE(e);
    const Cell lo{std::min({a.x - 20, b.x - 20, e->first.x}), std::min({a.y - 20, b.y - 20, e->first.y})};
    const Cell hi{std::max({a.x + 20, b.x + 20, e->second.x}), std::max({a.y + 20, b.y + 20, e->second.y})};
    const int w = hi.x - lo.x + 1, h = hi.y - lo.y + 1;
    std::vector<double> best(static_cast<std::size_t>(w * h), std::numeric_limits<double>::infinity());
    auto at = [&](Cell c) -> double& { return best[static_cast<std::size_t>((c.y - lo.y) * w + (c.x - lo.x))]; };
    using Item = std::pair<double, std::pair<int, int>>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    at(a) = 0.0;
    open.push({0.0, {a.x, a.y}});
    while (!open.empty()) {
      const auto [d, xy] = open.top();
      open.pop();
      const Cell c{xy.first, xy.second};
      if (d > at(c)) continue;
      const bool leaving = map.cost(c) == CellCost::lethal;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell m{c.x + dx, c.y + dy};
          if ((dx == 0 && dy == 0) || m.x < lo.x || m.x > hi.x || m.y < lo.y || m.y > hi.y) continue;
          const CellCost cost = map.cost(m);
          if (cost == CellCost::lethal && !leaving) continue;
          if (dx != 0 && dy != 0 && !leaving && map.cost({c.x + dx, c.y}) == CellCost::lethal &&
              map.cost({c.x, c.y + dy}) == CellCost::lethal) {
            continue;
          }
          const double step = (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0) * step_weight(cost);
          if (d + step < at(m)) {
            at(m) = d + step;
            open.push({d + step, {m.x, m.y}});
          }
        }
      }
    }
    if (!std::isfinite(at(b))) {
      EXPECT_FALSE(path) << trial;
      continue;
    }
    ASSERT_TRUE(path) << trial;
    // The search sums in float: equal up to its rounding.
    EXPECT_NEAR(path_cost(map, *path), at(b), 1e-4 * at(b)) << trial;
  }
}

}  // namespace
}  // namespace formation::control

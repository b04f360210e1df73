#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <queue>
#include <random>
#include <vector>

#include "formation/geometry/angle.hpp"
#include "formation/geometry/shapes.hpp"
#include "formation/world/occupancy_map.hpp"
#include "formation/world/path_search.hpp"
#include "formation/world/world.hpp"

namespace formation::world {
namespace {

using geometry::Circle;
using geometry::kPi;
using geometry::Rect;
using geometry::Vec2;

constexpr double kInflation = 0.21;  // an X80's radius and the 0.02 m margin
constexpr double kCell = 0.05;

World discs(std::vector<Circle> circles, std::optional<Rect> bounds = std::nullopt) {
  return World({}, std::move(circles), bounds, std::nullopt);
}

// Every point of the path (not only its vertices) is clear: sampled finely
// against the world's own clearance query.
void expect_clear(const World& w, const Path& p, double inflation) {
  ASSERT_GE(p.points.size(), 2u);
  for (std::size_t i = 1; i < p.points.size(); ++i) {
    const Vec2 a = p.points[i - 1], b = p.points[i];
    const int n = std::max(1, static_cast<int>(std::ceil(distance(a, b) / 2e-4)));
    for (int k = 0; k <= n; ++k) {
      const Vec2 x = a + (static_cast<double>(k) / n) * (b - a);
      ASSERT_GE(w.signed_distance(x, inflation + 1.0), inflation - 1e-9)
          << "segment " << i << " at " << x.x << ", " << x.y;
    }
  }
  EXPECT_NEAR(p.length_m, polyline_length(p.points), 1e-12);
}

// The length of the shortest way round one disc of radius rho (inflated)
// centred at c, from a to b: two tangents and the arc between them (or the
// straight line when it clears the disc).
double round_disc(Vec2 a, Vec2 b, Vec2 c, double rho) {
  if (geometry::distance(geometry::Segment{a, b}, c) >= rho) return distance(a, b);
  const double da = distance(a, c), db = distance(b, c);
  const double between = std::acos(std::clamp(dot(a - c, b - c) / (da * db), -1.0, 1.0));
  const double arc = between - std::acos(rho / da) - std::acos(rho / db);
  return std::sqrt(da * da - rho * rho) + std::sqrt(db * db - rho * rho) + rho * arc;
}

TEST(PathSearch, OpenWorldIsTheStraightLine) {
  const World w = discs({}, Rect{{-5, -5}, {5, 5}});
  const auto p = shortest_path(w, {-3.0, -2.0}, {4.0, 3.5}, kInflation, kCell);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->points.size(), 2u);
  EXPECT_NEAR(p->length_m, std::hypot(7.0, 5.5), 1e-12);
  // Without bounds too.
  const auto q = shortest_path(World(), {0, 0}, {3, 4}, kInflation, kCell);
  ASSERT_TRUE(q);
  EXPECT_DOUBLE_EQ(q->length_m, 5.0);
}

TEST(PathSearch, RoundOneDiscIsTangentsAndArc) {
  // Discs of several sizes on the straight line and off it, ends at
  // several distances: within 0.1 % of the tangent-arc-tangent length, and
  // never below it.
  for (const double radius : {0.1, 0.4, 1.0, 2.0}) {
    for (const double off : {0.0, -0.55}) {
      for (const double half : {2.5, 4.0}) {
        const Vec2 c{0.13, off};
        const World w = discs({{c, radius}});
        const Vec2 a{-half, 0.0}, b{half, 0.2};
        const double exact = round_disc(a, b, c, radius + kInflation);
        const auto p = shortest_path(w, a, b, kInflation, kCell);
        ASSERT_TRUE(p) << radius << " " << off << " " << half;
        expect_clear(w, *p, kInflation);
        EXPECT_GE(p->length_m, exact - 1e-9);
        EXPECT_LE(p->length_m, exact * 1.001) << "radius " << radius << " off " << off << " half " << half;
      }
    }
  }
}

TEST(PathSearch, BlockedHasNone) {
  // A wall across the arena with a gap narrower than the inflated footprint.
  const Rect bounds{{-4, -3}, {4, 3}};
  const std::vector<geometry::Polygon> closed = {geometry::rect_polygon({{-0.1, -3}, {0.1, -0.2}}),
                                                 geometry::rect_polygon({{-0.1, 0.2}, {0.1, 3}})};
  const World w(closed, {}, bounds, std::nullopt);
  EXPECT_FALSE(shortest_path(w, {-2, 0}, {2, 0}, kInflation, kCell));
  // A gap wide enough: through it, by the two inflated corners.
  const std::vector<geometry::Polygon> open = {geometry::rect_polygon({{-0.1, -3}, {0.1, -0.4}}),
                                               geometry::rect_polygon({{-0.1, 0.4}, {0.1, 3}})};
  const World v(open, {}, bounds, std::nullopt);
  const auto p = shortest_path(v, {-2, 1.5}, {2, 1.5}, kInflation, kCell);
  ASSERT_TRUE(p);
  expect_clear(v, *p, kInflation);
  // Round the corner discs (0.4 - 0.21 = 0.19 below the line y = 0.4 at x = +-0.1).
  const double rho = kInflation;
  const Vec2 c1{-0.1, 0.4}, c2{0.1, 0.4};
  const double t = std::sqrt(norm2(Vec2{-2, 1.5} - c1) - rho * rho);
  // By symmetry: two tangents, the flat 0.2 m under the wall's end, two arcs.
  const double to_tangent = geometry::angle_of(Vec2{-2, 1.5} - c1);
  const double tangent_angle = to_tangent + std::acos(rho / distance(Vec2{-2, 1.5}, c1));
  const double arc = -kPi / 2.0 - (tangent_angle - 2.0 * kPi);
  const double exact = 2.0 * t + 2.0 * rho * std::abs(geometry::wrap_angle(arc)) + distance(c1, c2);
  EXPECT_GE(p->length_m, exact - 1e-9);
  EXPECT_LE(p->length_m, exact * 1.002);
  // An end in an obstacle or outside the bounds: none.
  EXPECT_FALSE(shortest_path(v, {0.0, 2.0}, {2, 1.5}, kInflation, kCell));
  EXPECT_FALSE(shortest_path(v, {-5.0, 0.0}, {2, 1.5}, kInflation, kCell));
  // A closed box round the goal.
  const World boxed({geometry::rect_polygon({{1, 1}, {3, 1.2}}), geometry::rect_polygon({{1, 2.8}, {3, 3}}),
                     geometry::rect_polygon({{1, 1}, {1.2, 3}}), geometry::rect_polygon({{2.8, 1}, {3, 3}})},
                    {}, std::nullopt, std::nullopt);
  EXPECT_FALSE(shortest_path(boxed, {-2, 0}, {2, 2}, kInflation, kCell));
}

// The exact shortest path among disjoint (inflated) discs: the graph of the
// tangent segments between discs and the ends, that no other disc cuts, and
// the arcs between tangent points on each disc (Dijkstra).
double exact_among_discs(const std::vector<Circle>& inflated, Vec2 a, Vec2 b) {
  struct Node {
    Vec2 p;
    int disc;  // -1 for the ends
  };
  std::vector<Node> nodes = {{a, -1}, {b, -1}};
  std::vector<std::vector<std::pair<int, double>>> adj(2);
  auto clear = [&](Vec2 p, Vec2 q, int skip1, int skip2) {
    for (int i = 0; i < static_cast<int>(inflated.size()); ++i) {
      if (i == skip1 || i == skip2) continue;
      if (geometry::distance(geometry::Segment{p, q}, inflated[i].center) < inflated[i].radius - 1e-9) return false;
    }
    return true;
  };
  auto add_node = [&](Vec2 p, int disc) {
    nodes.push_back({p, disc});
    adj.emplace_back();
    return static_cast<int>(nodes.size()) - 1;
  };
  auto link = [&](int i, int j, double d) {
    adj[static_cast<std::size_t>(i)].push_back({j, d});
    adj[static_cast<std::size_t>(j)].push_back({i, d});
  };
  if (clear(a, b, -1, -1)) return distance(a, b);
  // Tangents from an end to each disc.
  for (const int end : {0, 1}) {
    const Vec2 e = nodes[static_cast<std::size_t>(end)].p;
    for (int i = 0; i < static_cast<int>(inflated.size()); ++i) {
      const Circle& c = inflated[static_cast<std::size_t>(i)];
      const double d = distance(e, c.center);
      if (d <= c.radius) continue;
      const double base = geometry::angle_of(e - c.center), half = std::acos(c.radius / d);
      for (const double s : {-1.0, 1.0}) {
        const Vec2 t = c.center + c.radius * geometry::unit(base + s * half);
        if (clear(e, t, i, -1)) link(end, add_node(t, i), distance(e, t));
      }
    }
  }
  // Tangents between two discs: outer and inner.
  for (int i = 0; i < static_cast<int>(inflated.size()); ++i) {
    for (int j = i + 1; j < static_cast<int>(inflated.size()); ++j) {
      const Circle& ci = inflated[static_cast<std::size_t>(i)];
      const Circle& cj = inflated[static_cast<std::size_t>(j)];
      const Vec2 d = cj.center - ci.center;
      const double dist = norm(d), base = geometry::angle_of(d);
      for (const double sj : {1.0, -1.0}) {  // 1: outer, -1: inner
        const double cosv = (ci.radius - sj * cj.radius) / dist;
        if (std::abs(cosv) > 1.0) continue;
        const double half = std::acos(cosv);
        for (const double s : {-1.0, 1.0}) {
          const Vec2 n = geometry::unit(base + s * half);
          const Vec2 ti = ci.center + ci.radius * n;
          const Vec2 tj = cj.center + sj * cj.radius * n;
          if (clear(ti, tj, i, j)) link(add_node(ti, i), add_node(tj, j), distance(ti, tj));
        }
      }
    }
  }
  // Arcs between the tangent points of each disc, both ways round.
  for (int i = 2; i < static_cast<int>(nodes.size()); ++i) {
    for (int j = i + 1; j < static_cast<int>(nodes.size()); ++j) {
      const Node& ni = nodes[static_cast<std::size_t>(i)];
      const Node& nj = nodes[static_cast<std::size_t>(j)];
      if (ni.disc != nj.disc) continue;
      const Circle& c = inflated[static_cast<std::size_t>(ni.disc)];
      const double angle =
          std::abs(geometry::wrap_angle(geometry::angle_of(ni.p - c.center) - geometry::angle_of(nj.p - c.center)));
      link(i, j, c.radius * angle);  // the shorter way round; the longer is never shorter
    }
  }
  std::vector<double> dist(nodes.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[0] = 0.0;
  open.push({0.0, 0});
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > dist[static_cast<std::size_t>(i)]) continue;
    for (const auto& [j, w] : adj[static_cast<std::size_t>(i)]) {
      if (d + w < dist[static_cast<std::size_t>(j)]) {
        dist[static_cast<std::size_t>(j)] = d + w;
        open.push({d + w, j});
      }
    }
  }
  return dist[1];
}

TEST(PathSearch, MatchesTheExactTangentGraphAmongDiscs) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-3.0, 3.0), rad(0.1, 0.8);
  int compared = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 12; ++trial) {
    std::vector<Circle> circles, inflated;
    for (int tries = 0; circles.size() < 5 && tries < 200; ++tries) {
      const Circle c{{pos(rng), pos(rng)}, rad(rng)};
      // Inflated discs kept apart, so every arc between tangents is free.
      const bool apart = std::all_of(inflated.begin(), inflated.end(), [&](const Circle& o) {
        return distance(o.center, c.center) > o.radius + c.radius + 2.0 * kInflation + 0.1;
      });
      if (!apart) continue;
      circles.push_back(c);
      inflated.push_back({c.center, c.radius + kInflation});
    }
    const World w = discs(circles);
    const Vec2 a{-4.0, pos(rng)}, b{4.0, pos(rng)};
    const double exact = exact_among_discs(inflated, a, b);
    const auto p = shortest_path(w, a, b, kInflation, kCell);
    ASSERT_TRUE(p) << trial;
    expect_clear(w, *p, kInflation);
    EXPECT_GE(p->length_m, exact - 1e-9) << trial;
    EXPECT_LE(p->length_m, exact * 1.005) << trial;
    worst = std::max(worst, p->length_m / exact - 1.0);
    ++compared;
  }
  EXPECT_EQ(compared, 12);
  RecordProperty("worst_excess", std::to_string(worst));
}

// Brute force on small worlds of rectangles and a bitmap: Dijkstra over a
// lattice of 0.05 m, each node joined to its 16 neighbours (steps of up to
// two cells and one), segments sampled every millimetre against the
// world's clearance. Its length is an upper bound the search must not
// exceed (beyond its own 0.1 %); where the lattice finds a way with 0.05 m
// to spare, the search finds one too.
std::optional<double> brute_force(const World& w, const Rect& b, Vec2 from, Vec2 to, double inflation) {
  const double h = 0.05;
  const int cols = static_cast<int>(std::round((b.max.x - b.min.x) / h)) + 1;
  const int rows = static_cast<int>(std::round((b.max.y - b.min.y) / h)) + 1;
  auto node = [&](int c, int r) { return Vec2{b.min.x + c * h, b.min.y + r * h}; };
  auto free_segment = [&](Vec2 a, Vec2 q) {
    const int n = std::max(1, static_cast<int>(std::ceil(distance(a, q) / 1e-3)));
    for (int k = 0; k <= n; ++k) {
      if (w.signed_distance(a + (static_cast<double>(k) / n) * (q - a), inflation + 0.1) < inflation) return false;
    }
    return true;
  };
  // The ends join the lattice nodes of their own cell's corners.
  const int n = cols * rows;
  std::vector<double> dist(static_cast<std::size_t>(n) + 1, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  auto corners = [&](Vec2 p) {
    std::vector<int> out;
    const int c = static_cast<int>(std::floor((p.x - b.min.x) / h)),
              r = static_cast<int>(std::floor((p.y - b.min.y) / h));
    for (int dr = 0; dr <= 1; ++dr) {
      for (int dc = 0; dc <= 1; ++dc) {
        if (c + dc >= 0 && r + dr >= 0 && c + dc < cols && r + dr < rows) out.push_back((r + dr) * cols + c + dc);
      }
    }
    return out;
  };
  if (free_segment(from, to)) return distance(from, to);
  for (const int k : corners(from)) {
    const Vec2 p = node(k % cols, k / cols);
    if (free_segment(from, p)) {
      dist[static_cast<std::size_t>(k)] = distance(from, p);
      open.push({dist[static_cast<std::size_t>(k)], k});
    }
  }
  std::vector<std::uint8_t> at_goal(static_cast<std::size_t>(n), 0);
  for (const int k : corners(to)) at_goal[static_cast<std::size_t>(k)] = 1;
  double best = std::numeric_limits<double>::infinity();
  while (!open.empty()) {
    const auto [d, k] = open.top();
    open.pop();
    if (d > dist[static_cast<std::size_t>(k)] || d >= best) continue;
    const Vec2 p = node(k % cols, k / cols);
    if (at_goal[static_cast<std::size_t>(k)] && free_segment(p, to)) best = std::min(best, d + distance(p, to));
    for (int dr = -2; dr <= 2; ++dr) {
      for (int dc = -2; dc <= 2; ++dc) {
        // The 16 steps of whole cells that no shorter step divides.
        if ((dc == 0 && dr == 0) || std::gcd(std::abs(dc), std::abs(dr)) != 1) continue;
        const int c = k % cols + dc, r = k / cols + dr;
        if (c < 0 || r < 0 || c >= cols || r >= rows) continue;
        const int m = r * cols + c;
        const Vec2 q = node(c, r);
        const double nd = d + distance(p, q);
        if (nd < dist[static_cast<std::size_t>(m)] && free_segment(p, q)) {
          dist[static_cast<std::size_t>(m)] = nd;
          open.push({nd, m});
        }
      }
    }
  }
  if (!std::isfinite(best)) return std::nullopt;
  return best;
}

TEST(PathSearch, AgreesWithBruteForceOnSmallWorlds) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(0.3, 2.7), side(0.2, 0.9);
  int found = 0;
  for (int trial = 0; trial < 6; ++trial) {
    std::vector<geometry::Polygon> rects;
    for (int i = 0; i < 3; ++i) {
      const Vec2 c{pos(rng), pos(rng)};
      const Vec2 half{0.5 * side(rng), 0.5 * side(rng)};
      rects.push_back(geometry::rect_polygon({c - half, c + half}));
    }
    // Half the worlds also have a bitmap: a blob of 0.1 m cells.
    std::optional<OccupancyMap> map;
    if (trial % 2 == 1) {
      std::vector<std::uint8_t> cells(30 * 30, 0);
      const int bc = static_cast<int>(pos(rng) * 10.0), br = static_cast<int>(pos(rng) * 10.0);
      for (int r = 0; r < 30; ++r) {
        for (int c = 0; c < 30; ++c) {
          if ((c - bc) * (c - bc) + (r - br) * (r - br) <= 16) cells[static_cast<std::size_t>(r * 30 + c)] = 1;
        }
      }
      map = OccupancyMap(30, 30, std::move(cells), {0.0, 0.0}, {3.0, 3.0});
    }
    const Rect bounds{{0.0, 0.0}, {3.0, 3.0}};
    const World w(rects, {}, bounds, map);
    const Vec2 a{0.3, 0.3}, b{2.7, 2.7};
    const auto mine = shortest_path(w, a, b, kInflation, kCell);
    const auto brute = brute_force(w, bounds, a, b, kInflation);
    const auto roomy = brute_force(w, bounds, a, b, kInflation + 0.05);
    if (mine) {
      expect_clear(w, *mine, kInflation);
      ++found;
      if (brute) {
        EXPECT_LE(mine->length_m, *brute * 1.001) << trial;
      }
    }
    if (roomy) {
      EXPECT_TRUE(mine) << trial << ": the lattice finds a way with room to spare";
    }
  }
  EXPECT_GT(found, 0);
}

}  // namespace
}  // namespace formation::world

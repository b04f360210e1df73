#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "formation/geometry/angle.hpp"
#include "formation/geometry/ray.hpp"
#include "formation/geometry/shapes.hpp"
#include "formation/world/occupancy_map.hpp"
#include "formation/world/world.hpp"
#include "support/random_star.hpp"
#include "support/thrown.hpp"

namespace formation::world {
namespace {

using geometry::Circle;
using geometry::kPi;
using geometry::kTwoPi;
using geometry::Polygon;
using geometry::Ray;
using geometry::Rect;
using geometry::Vec2;

constexpr double kTol = 1e-9;
constexpr double kInf = std::numeric_limits<double>::infinity();

// A random simple polygon (tests/support/random_star.hpp), validated.
Polygon random_star(std::mt19937_64& rng, Vec2 centre, double r_min, double r_max) {
  std::vector<Vec2> v = ::formation::testing::random_star(rng, centre, r_min, r_max, 10);
  auto poly = geometry::try_make_polygon(std::move(v));
  EXPECT_TRUE(poly.has_value());
  return *poly;
}

// The world's pieces kept apart, for the brute-force answers.
struct Scene {
  std::vector<Polygon> polygons;
  std::vector<Circle> circles;
  std::optional<Rect> bounds;
  Rect area;  // where the obstacles were scattered
};

// Obstacles scattered over a box whose corner is not on the 1 m grid (so grid
// lines fall anywhere), overlapping each other at times and poking out of the
// bounds at times.
Scene random_scene(std::mt19937_64& rng, bool with_bounds) {
  std::uniform_real_distribution<double> corner(-40.0, 40.0);
  std::uniform_real_distribution<double> half(2.0, 9.0);
  std::uniform_int_distribution<int> n_polygons(1, 6);
  std::uniform_int_distribution<int> n_circles(0, 5);
  Scene s;
  const Vec2 centre{corner(rng), corner(rng)};
  const Vec2 h{half(rng), half(rng)};
  s.area = {centre - h, centre + h};
  std::uniform_real_distribution<double> x(s.area.min.x, s.area.max.x);
  std::uniform_real_distribution<double> y(s.area.min.y, s.area.max.y);
  std::uniform_real_distribution<double> circle_radius(0.1, 1.5);
  for (int i = n_polygons(rng); i > 0; --i) s.polygons.push_back(random_star(rng, {x(rng), y(rng)}, 0.2, 2.5));
  for (int i = n_circles(rng); i > 0; --i) s.circles.push_back({{x(rng), y(rng)}, circle_radius(rng)});
  if (with_bounds) s.bounds = Rect{s.area.min - Vec2{1.0, 1.0}, s.area.max + Vec2{1.0, 1.0}};
  return s;
}

World make_world(const Scene& s) { return World(s.polygons, s.circles, s.bounds, std::nullopt); }

std::vector<geometry::Segment> wall_edges(const Rect& b) {
  const Vec2 c[4] = {b.min, {b.max.x, b.min.y}, b.max, {b.min.x, b.max.y}};
  return {{c[0], c[1]}, {c[1], c[2]}, {c[2], c[3]}, {c[3], c[0]}};
}

// Everything solid is met at once from inside it: polygons and circles (as
// geometry::cast_ray answers) and the outside of the bounds.
std::optional<double> brute_cast(const Scene& s, const Ray& r) {
  double best = kInf;
  for (const Polygon& p : s.polygons) {
    if (auto t = geometry::cast_ray(r, p)) best = std::min(best, *t);
  }
  for (const Circle& c : s.circles) {
    if (auto t = geometry::cast_ray(r, c)) best = std::min(best, *t);
  }
  if (s.bounds) {
    if (!s.bounds->contains(r.origin)) best = 0.0;
    for (const auto& e : wall_edges(*s.bounds)) {
      if (auto t = geometry::cast_ray(r, e)) best = std::min(best, *t);
    }
  }
  if (best > r.max_range) return std::nullopt;
  return best;
}

double distance_to_rect(const Rect& r, Vec2 p) {
  const double dx = std::max({r.min.x - p.x, 0.0, p.x - r.max.x});
  const double dy = std::max({r.min.y - p.y, 0.0, p.y - r.max.y});
  return std::hypot(dx, dy);
}

// Uncapped: min over the obstacles' own signed distances; the bounds count
// as the distance to the walls inside and minus the distance back in outside.
double brute_signed_distance(const Scene& s, Vec2 p) {
  double best = kInf;
  for (const Polygon& poly : s.polygons) best = std::min(best, geometry::signed_distance(poly, p));
  for (const Circle& c : s.circles) best = std::min(best, geometry::signed_distance(c, p));
  if (s.bounds) {
    const Rect& b = *s.bounds;
    if (b.contains(p)) {
      best = std::min({best, p.x - b.min.x, b.max.x - p.x, p.y - b.min.y, b.max.y - p.y});
    } else {
      best = std::min(best, -distance_to_rect(b, p));
    }
  }
  return best;
}

const Vec2 kAxes[4] = {{1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}, {0.0, -1.0}};

// Rays from anywhere around the extent (often outside the grid), in random
// directions or exactly along an axis, with short to world-spanning ranges.
Ray random_ray(std::mt19937_64& rng, const Rect& around) {
  std::uniform_real_distribution<double> x(around.min.x - 6.0, around.max.x + 6.0);
  std::uniform_real_distribution<double> y(around.min.y - 6.0, around.max.y + 6.0);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_int_distribution<int> kind(0, 9);
  const double ranges[] = {0.3, 1.5, 4.0, 12.0, 500.0};
  std::uniform_int_distribution<int> pick_range(0, 4);
  const int k = kind(rng);
  const Vec2 dir = k < 4 ? kAxes[k] : geometry::unit(angle(rng));
  return {{x(rng), y(rng)}, dir, ranges[pick_range(rng)]};
}

void expect_same_hit(const std::optional<RayHit>& got, const std::optional<double>& want, const Ray& r,
                     const std::string& where) {
  ASSERT_EQ(got.has_value(), want.has_value())
      << where << ": origin (" << r.origin.x << ", " << r.origin.y << ") dir (" << r.direction.x << ", "
      << r.direction.y << ") range " << r.max_range << " got " << (got ? got->distance : -1.0) << " want "
      << (want ? *want : -1.0);
  if (!got) return;
  ASSERT_NEAR(got->distance, *want, kTol) << where;
  ASSERT_NEAR(got->point.x, r.at(*want).x, kTol) << where;
  ASSERT_NEAR(got->point.y, r.at(*want).y, kTol) << where;
}

// What load_png says of a file it must refuse.
std::string load_error(const std::string& path, geometry::Vec2 origin, geometry::Vec2 size) {
  return ::formation::testing::thrown<MapError>([&] { OccupancyMap::load_png(path, origin, size); });
}

TEST(WorldCastRay, MatchesBruteForceInRandomWorlds) {
  std::mt19937_64 rng(1);
  int hits = 0;
  int misses = 0;
  for (int w = 0; w < 40; ++w) {
    const Scene s = random_scene(rng, w % 2 == 0);
    const World world = make_world(s);
    for (int i = 0; i < 250; ++i) {
      const Ray r = random_ray(rng, world.extent());
      const auto want = brute_cast(s, r);
      expect_same_hit(world.cast_ray(r), want, r, "world " + std::to_string(w) + " ray " + std::to_string(i));
      if (HasFatalFailure()) return;
      (want ? hits : misses)++;
    }
  }
  EXPECT_GT(hits, 2000);
  EXPECT_GT(misses, 2000);
}

TEST(WorldCastRay, AxisAlignedRaysOnGridLines) {
  // Bounds on whole metres put the grid lines on whole metres too; rays that
  // start on them and run along them must still see what lies on the lines.
  std::mt19937_64 rng(2);
  const Rect bounds{{0.0, 0.0}, {12.0, 9.0}};
  const auto on_lines = geometry::try_make_polygon({{3, 2}, {6, 2}, {6, 5}, {3, 5}});
  ASSERT_TRUE(on_lines.has_value());
  Scene s;
  s.polygons = {*on_lines, random_star(rng, {9.0, 6.0}, 0.5, 1.5)};
  s.circles = {{{2.0, 7.0}, 1.0}, {{10.0, 2.0}, 0.5}};
  s.bounds = bounds;
  s.area = bounds;
  const World world = make_world(s);
  std::uniform_int_distribution<int> ix(-2, 14);
  std::uniform_int_distribution<int> iy(-2, 11);
  std::uniform_real_distribution<double> frac(0.0, 1.0);
  const double ranges[] = {0.5, 2.0, 5.0, 30.0};
  for (int i = 0; i < 2000; ++i) {
    // On a vertical grid line, a horizontal one, or a crossing.
    Vec2 o{static_cast<double>(ix(rng)), static_cast<double>(iy(rng))};
    if (i % 3 == 1) o.x += frac(rng);
    if (i % 3 == 2) o.y += frac(rng);
    for (Vec2 d : kAxes) {
      const Ray r{o, d, ranges[i % 4]};
      expect_same_hit(world.cast_ray(r), brute_cast(s, r), r, "ray " + std::to_string(i));
      if (HasFatalFailure()) return;
    }
  }
  // Along the top side of the square from the left: met at its corner.
  const auto along = world.cast_ray({{1.0, 5.0}, {1.0, 0.0}, 10.0});
  ASSERT_TRUE(along.has_value());
  EXPECT_NEAR(along->distance, 2.0, kTol);
  // Along the bottom wall, from inside the arena's corner: met at once.
  const auto wall = world.cast_ray({{0.0, 0.0}, {1.0, 0.0}, 10.0});
  ASSERT_TRUE(wall.has_value());
  EXPECT_NEAR(wall->distance, 0.0, kTol);
}

TEST(WorldCastRay, FromInsideSolidIsMetAtOnce) {
  const auto sq = geometry::try_make_polygon({{0, 0}, {4, 0}, {4, 4}, {0, 4}});
  ASSERT_TRUE(sq.has_value());
  const World world({*sq}, {{{10, 10}, 1.0}}, Rect{{-5, -5}, {15, 15}}, std::nullopt);
  for (Vec2 d : {Vec2{1, 0}, Vec2{0, -1}, geometry::unit(2.5)}) {
    // Inside the polygon, inside the circle, beyond the walls.
    for (Vec2 o : {Vec2{1, 1}, Vec2{10.2, 9.9}, Vec2{-6, 3}, Vec2{16, 16}}) {
      const auto hit = world.cast_ray({o, d, 3.0});
      ASSERT_TRUE(hit.has_value()) << o.x << ", " << o.y;
      EXPECT_NEAR(hit->distance, 0.0, kTol) << o.x << ", " << o.y;
      EXPECT_NEAR(hit->point.x, o.x, kTol);
    }
  }
}

TEST(WorldCastRay, EmptyWorldSeesNothing) {
  const World world;
  std::mt19937_64 rng(3);
  for (int i = 0; i < 200; ++i) {
    const Ray r = random_ray(rng, {{-5, -5}, {5, 5}});
    EXPECT_FALSE(world.cast_ray(r).has_value());
  }
  EXPECT_NEAR(world.signed_distance({0.5, 0.5}, 3.0), 3.0, kTol);
}

TEST(WorldCastRay, RangeCutsOffSharply) {
  const World world({}, {{{5.0, 0.3}, 1.0}}, std::nullopt, std::nullopt);
  const auto hit = world.cast_ray({{0.0, 0.0}, {1.0, 0.0}, 10.0});
  ASSERT_TRUE(hit.has_value());
  const double t = 5.0 - std::sqrt(1.0 - 0.09);
  EXPECT_NEAR(hit->distance, t, kTol);
  EXPECT_TRUE(world.cast_ray({{0.0, 0.0}, {1.0, 0.0}, t + 1e-6}).has_value());
  EXPECT_FALSE(world.cast_ray({{0.0, 0.0}, {1.0, 0.0}, t - 1e-6}).has_value());
}

TEST(WorldSignedDistance, MatchesBruteForceUpToTheCap) {
  std::mt19937_64 rng(4);
  const double caps[] = {0.05, 0.5, 2.0, 10.0, 100.0};
  int capped = 0;
  int below = 0;
  int negative = 0;
  for (int w = 0; w < 40; ++w) {
    const Scene s = random_scene(rng, w % 2 == 1);
    const World world = make_world(s);
    const Rect ext = world.extent();
    std::uniform_real_distribution<double> x(ext.min.x - 4.0, ext.max.x + 4.0);
    std::uniform_real_distribution<double> y(ext.min.y - 4.0, ext.max.y + 4.0);
    for (int i = 0; i < 250; ++i) {
      const Vec2 p{x(rng), y(rng)};
      const double cap = caps[i % 5];
      const double want = brute_signed_distance(s, p);
      const double got = world.signed_distance(p, cap);
      if (want < cap) {
        ASSERT_NEAR(got, want, kTol) << "world " << w << " point (" << p.x << ", " << p.y << ") cap " << cap;
        ++below;
        if (want < 0.0) ++negative;
      } else {
        ASSERT_NEAR(got, cap, kTol) << "world " << w << " point (" << p.x << ", " << p.y << ") cap " << cap;
        ++capped;
      }
    }
  }
  EXPECT_GT(capped, 1000);
  EXPECT_GT(below, 1000);
  EXPECT_GT(negative, 300);
}

TEST(WorldSignedDistance, OutsideTheBoundsIsNegative) {
  const World world({}, {}, Rect{{0, 0}, {10, 5}}, std::nullopt);
  EXPECT_NEAR(world.signed_distance({5, 2}, 10.0), 2.0, kTol);
  EXPECT_NEAR(world.signed_distance({9.5, 2.5}, 10.0), 0.5, kTol);
  EXPECT_NEAR(world.signed_distance({5, 2}, 1.0), 1.0, kTol);
  EXPECT_NEAR(world.signed_distance({-1, 2}, 10.0), -1.0, kTol);
  EXPECT_NEAR(world.signed_distance({5, 7}, 10.0), -2.0, kTol);
  // Beyond a corner: as far in as the corner is.
  EXPECT_NEAR(world.signed_distance({13, 9}, 10.0), -5.0, kTol);
  EXPECT_NEAR(world.signed_distance({10, 5}, 10.0), 0.0, kTol);
}

TEST(WorldClearance, OfADisc) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> radius(0.05, 0.6);
  for (int w = 0; w < 20; ++w) {
    const Scene s = random_scene(rng, w % 2 == 0);
    const World world = make_world(s);
    const Rect ext = world.extent();
    std::uniform_real_distribution<double> x(ext.min.x - 2.0, ext.max.x + 2.0);
    std::uniform_real_distribution<double> y(ext.min.y - 2.0, ext.max.y + 2.0);
    for (int i = 0; i < 200; ++i) {
      const Circle disc{{x(rng), y(rng)}, radius(rng)};
      const double cap = (i % 2 == 0) ? 0.3 : 5.0;
      const double want = std::min(brute_signed_distance(s, disc.center) - disc.radius, cap);
      ASSERT_NEAR(world.clearance(disc, cap), want, kTol) << "world " << w << " disc " << i;
    }
  }
  // A disc touching a circle obstacle has zero clearance; overlapping, negative.
  const World one({}, {{{0, 0}, 1.0}}, std::nullopt, std::nullopt);
  EXPECT_NEAR(one.clearance({{1.5, 0}, 0.5}, 2.0), 0.0, kTol);
  EXPECT_NEAR(one.clearance({{1.4, 0}, 0.5}, 2.0), -0.1, kTol);
  EXPECT_NEAR(one.clearance({{3.0, 0}, 0.5}, 2.0), 1.5, kTol);
  EXPECT_NEAR(one.clearance({{9.0, 0}, 0.5}, 2.0), 2.0, kTol);
}

TEST(WorldQueries, SignedDistanceAndRayCastAgree) {
  // From a free point no ray meets anything nearer than the signed distance;
  // from inside an obstacle every ray meets it at once.
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  int free_points = 0;
  int solid_points = 0;
  for (int w = 0; w < 20; ++w) {
    const Scene s = random_scene(rng, w % 2 == 0);
    const World world = make_world(s);
    const Rect ext = world.extent();
    std::uniform_real_distribution<double> x(ext.min.x - 1.0, ext.max.x + 1.0);
    std::uniform_real_distribution<double> y(ext.min.y - 1.0, ext.max.y + 1.0);
    for (int i = 0; i < 200; ++i) {
      const Vec2 p{x(rng), y(rng)};
      const double sd = world.signed_distance(p, 50.0);
      const Ray r{p, geometry::unit(angle(rng)), 60.0};
      const auto hit = world.cast_ray(r);
      if (sd < -kTol) {
        ASSERT_TRUE(hit.has_value());
        ASSERT_NEAR(hit->distance, 0.0, kTol);
        ++solid_points;
      } else if (sd > kTol) {
        if (hit) {
          ASSERT_GE(hit->distance, sd - kTol);
        }
        ASSERT_FALSE(world.cast_ray({p, r.direction, sd * 0.999}).has_value());
        ++free_points;
      }
    }
  }
  EXPECT_GT(free_points, 1000);
  EXPECT_GT(solid_points, 100);
}

TEST(OccupancyMap, HandBuiltCellsSitRowZeroAtTheBottom) {
  // 4 x 3 cells of 0.5 m over [1, 3] x [-2, -0.5]; rows listed bottom first.
  std::vector<std::uint8_t> cells(12, 0);
  cells[0 * 4 + 0] = 1;  // bottom-left
  cells[0 * 4 + 3] = 1;  // bottom-right
  cells[2 * 4 + 1] = 1;  // top row, second column
  const OccupancyMap map(4, 3, cells, {1.0, -2.0}, {2.0, 1.5});
  EXPECT_EQ(map.cols(), 4);
  EXPECT_EQ(map.rows(), 3);
  EXPECT_NEAR(map.cell_size().x, 0.5, kTol);
  EXPECT_NEAR(map.cell_size().y, 0.5, kTol);
  EXPECT_TRUE(map.occupied(0, 0));
  EXPECT_TRUE(map.occupied(3, 0));
  EXPECT_TRUE(map.occupied(1, 2));
  EXPECT_FALSE(map.occupied(0, 2));
  EXPECT_FALSE(map.occupied(1, 0));
  // Outside the image is free.
  EXPECT_FALSE(map.occupied(-1, 0));
  EXPECT_FALSE(map.occupied(4, 0));
  EXPECT_FALSE(map.occupied(0, 3));
  const Rect r = map.cell_rect(1, 2);
  EXPECT_NEAR(r.min.x, 1.5, kTol);
  EXPECT_NEAR(r.min.y, -1.0, kTol);
  EXPECT_NEAR(r.max.x, 2.0, kTol);
  EXPECT_NEAR(r.max.y, -0.5, kTol);

  // Points: the lowest cell of column 0 is solid, its top cell free.
  EXPECT_LT(map.signed_distance({1.25, -1.75}, 1.0), 0.0);
  EXPECT_GT(map.signed_distance({1.25, -0.75}, 1.0), 0.0);
  EXPECT_LT(map.signed_distance({1.75, -0.75}, 1.0), 0.0);
  EXPECT_LT(map.signed_distance({2.75, -1.9}, 1.0), 0.0);
  EXPECT_NEAR(map.signed_distance({1.25, -1.6}, 1.0), -0.1, kTol);
  EXPECT_NEAR(map.signed_distance({1.25, -1.25}, 1.0), 0.25, kTol);
  EXPECT_NEAR(map.signed_distance({0.0, -1.75}, 1.0), 1.0, kTol);
  EXPECT_NEAR(map.signed_distance({0.0, -1.75}, 0.5), 0.5, kTol);

  // Rays: along the bottom row from the left, from inside a cell, up column 1.
  const auto left = map.cast_ray({{0.0, -1.75}, {1, 0}, 5.0});
  ASSERT_TRUE(left.has_value());
  EXPECT_NEAR(*left, 1.0, kTol);
  const auto inside = map.cast_ray({{1.25, -1.75}, {1, 0}, 5.0});
  ASSERT_TRUE(inside.has_value());
  EXPECT_NEAR(*inside, 0.0, kTol);
  const auto gap = map.cast_ray({{1.6, -1.75}, {1, 0}, 5.0});
  ASSERT_TRUE(gap.has_value());
  EXPECT_NEAR(*gap, 0.9, kTol);
  const auto up = map.cast_ray({{1.75, -3.0}, {0, 1}, 5.0});
  ASSERT_TRUE(up.has_value());
  EXPECT_NEAR(*up, 2.0, kTol);
  EXPECT_FALSE(map.cast_ray({{1.75, -3.0}, {0, 1}, 1.9}).has_value());
  EXPECT_FALSE(map.cast_ray({{1.25, -0.75}, {0, 1}, 5.0}).has_value());
  const auto back = map.cast_ray({{5.0, -1.75}, {-1, 0}, 5.0});
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(*back, 2.0, kTol);
}

struct RandomMap {
  OccupancyMap map;
  std::vector<Polygon> occupied_cells;
};

RandomMap random_map(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> cols(3, 40);
  std::uniform_int_distribution<int> rows(3, 30);
  std::uniform_real_distribution<double> corner(-20.0, 20.0);
  std::uniform_real_distribution<double> side(2.0, 15.0);
  std::bernoulli_distribution solid(0.2);
  const int c = cols(rng);
  const int r = rows(rng);
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(c * r));
  for (auto& v : cells) v = solid(rng) ? 1 : 0;
  OccupancyMap map(c, r, cells, {corner(rng), corner(rng)}, {side(rng), side(rng)});
  std::vector<Polygon> polys;
  for (int row = 0; row < r; ++row) {
    for (int col = 0; col < c; ++col) {
      if (map.occupied(col, row)) polys.push_back(geometry::rect_polygon(map.cell_rect(col, row)));
    }
  }
  return {std::move(map), std::move(polys)};
}

TEST(OccupancyMap, CastRayMatchesBruteForceOverCells) {
  std::mt19937_64 rng(7);
  int hits = 0;
  int misses = 0;
  for (int m = 0; m < 30; ++m) {
    const RandomMap rm = random_map(rng);
    const Rect box{rm.map.origin(), rm.map.origin() + rm.map.size()};
    std::uniform_real_distribution<double> x(box.min.x, box.max.x);
    std::uniform_real_distribution<double> y(box.min.y, box.max.y);
    for (int i = 0; i < 100; ++i) {
      Ray r = random_ray(rng, box);
      // Every other ray with a random direction is aimed into the map.
      if (i % 2 == 1 && std::abs(r.direction.x) != 1.0 && std::abs(r.direction.y) != 1.0) {
        r.direction = geometry::unit(geometry::angle_of(Vec2{x(rng), y(rng)} - r.origin));
      }
      double want = kInf;
      for (const Polygon& p : rm.occupied_cells) {
        if (auto t = geometry::cast_ray(r, p)) want = std::min(want, *t);
      }
      const auto got = rm.map.cast_ray(r);
      ASSERT_EQ(got.has_value(), want <= r.max_range)
          << "map " << m << " ray " << i << " got " << (got ? *got : -1.0) << " want " << want;
      if (got) {
        ASSERT_NEAR(*got, want, kTol) << "map " << m << " ray " << i;
        ++hits;
      } else {
        ++misses;
      }
    }
  }
  EXPECT_GT(hits, 500);
  EXPECT_GT(misses, 800);
}

TEST(OccupancyMap, ClearanceFieldIsTheChessboardDistanceToTheNearestOccupiedCell) {
  std::mt19937_64 rng(9);
  for (int m = 0; m < 30; ++m) {
    const RandomMap rm = random_map(rng);
    const OccupancyMap& map = rm.map;
    for (int r = 0; r < map.rows(); ++r) {
      for (int c = 0; c < map.cols(); ++c) {
        int want = 255;
        for (int rr = 0; rr < map.rows(); ++rr) {
          for (int cc = 0; cc < map.cols(); ++cc) {
            if (map.occupied(cc, rr)) want = std::min(want, std::max(std::abs(cc - c), std::abs(rr - r)));
          }
        }
        ASSERT_EQ(map.clear_cells(c, r), want) << "map " << m << " cell " << c << "," << r;
      }
    }
  }
}

TEST(OccupancyMap, SignedDistanceMatchesBruteForceOverCells) {
  std::mt19937_64 rng(8);
  const double caps[] = {0.1, 1.0, 5.0, 50.0};
  int negative = 0;
  for (int m = 0; m < 30; ++m) {
    const RandomMap rm = random_map(rng);
    const Rect box{rm.map.origin(), rm.map.origin() + rm.map.size()};
    std::uniform_real_distribution<double> x(box.min.x - 3.0, box.max.x + 3.0);
    std::uniform_real_distribution<double> y(box.min.y - 3.0, box.max.y + 3.0);
    for (int i = 0; i < 100; ++i) {
      const Vec2 p{x(rng), y(rng)};
      const double cap = caps[i % 4];
      double want = kInf;
      for (const Polygon& c : rm.occupied_cells) want = std::min(want, geometry::signed_distance(c, p));
      ASSERT_NEAR(rm.map.signed_distance(p, cap), std::min(want, cap), kTol)
          << "map " << m << " point (" << p.x << ", " << p.y << ") cap " << cap;
      if (want < 0.0) ++negative;
    }
  }
  EXPECT_GT(negative, 100);
}

TEST(OccupancyMap, WorldIncludesTheMap) {
  std::mt19937_64 rng(9);
  const RandomMap rm = random_map(rng);
  const Circle c{rm.map.origin() + rm.map.size() * 0.5, 0.7};
  const World world({}, {c}, std::nullopt, rm.map);
  const Rect ext = world.extent();
  EXPECT_LE(ext.min.x, rm.map.origin().x);
  EXPECT_GE(ext.max.y, rm.map.origin().y + rm.map.size().y);
  for (int i = 0; i < 1000; ++i) {
    const Ray r = random_ray(rng, ext);
    double want = kInf;
    for (const Polygon& p : rm.occupied_cells) {
      if (auto t = geometry::cast_ray(r, p)) want = std::min(want, *t);
    }
    if (auto t = geometry::cast_ray(r, c)) want = std::min(want, *t);
    const auto got = world.cast_ray(r);
    ASSERT_EQ(got.has_value(), want <= r.max_range) << "ray " << i;
    if (got) {
      ASSERT_NEAR(got->distance, want, kTol) << "ray " << i;
    }
    const Vec2 p = r.origin;
    double sd = geometry::signed_distance(c, p);
    for (const Polygon& cell : rm.occupied_cells) sd = std::min(sd, geometry::signed_distance(cell, p));
    ASSERT_NEAR(world.signed_distance(p, 3.0), std::min(sd, 3.0), kTol) << "point " << i;
  }
}

// Writes a w x h PNG through cairo, pixel (x, y) with y down from the top,
// given as premultiplied ARGB.
template <class Pixel>
std::string write_png(const std::string& name, cairo_format_t format, int w, int h, Pixel pixel) {
  cairo_surface_t* s = cairo_image_surface_create(format, w, h);
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(s);
  unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::uint32_t px = pixel(x, y);
      std::memcpy(data + y * stride + 4 * x, &px, 4);
    }
  }
  cairo_surface_mark_dirty(s);
  const std::string path = ::testing::TempDir() + "/formation_test_world_" + name + ".png";
  EXPECT_EQ(cairo_surface_write_to_png(s, path.c_str()), CAIRO_STATUS_SUCCESS);
  cairo_surface_destroy(s);
  return path;
}

// A 20 x 10 image: white, with a black block at x in [4, 8), y in [2, 5)
// (image rows, from the top).
bool in_black_block(int x, int y) { return x >= 4 && x < 8 && y >= 2 && y < 5; }

TEST(OccupancyMapPng, BlackSquareOnWhiteIsPlacedByOriginAndSize) {
  for (cairo_format_t format : {CAIRO_FORMAT_ARGB32, CAIRO_FORMAT_RGB24}) {
    const std::string path =
        write_png(format == CAIRO_FORMAT_ARGB32 ? "argb" : "rgb", format, 20, 10,
                  [](int x, int y) -> std::uint32_t { return in_black_block(x, y) ? 0xff000000u : 0xffffffffu; });
    // 20 x 10 pixels over 4 m x 2 m from (-1, 2): 0.2 m cells.
    const std::optional<OccupancyMap> map = OccupancyMap::load_png(path, {-1.0, 2.0}, {4.0, 2.0});
    EXPECT_EQ(map->cols(), 20);
    EXPECT_EQ(map->rows(), 10);
    EXPECT_NEAR(map->cell_size().x, 0.2, kTol);
    EXPECT_NEAR(map->cell_size().y, 0.2, kTol);
    for (int y = 0; y < 10; ++y) {
      for (int x = 0; x < 20; ++x) {
        // The image's top line is the map's top row.
        ASSERT_EQ(map->occupied(x, 9 - y), in_black_block(x, y)) << "pixel " << x << ", " << y;
      }
    }
    // The block covers x in [-0.2, 0.6] and, counted from the bottom, rows
    // 5..7: y in [3.0, 3.6].
    const World world({}, {}, std::nullopt, *map);
    EXPECT_LT(world.signed_distance({-0.1, 3.5}, 1.0), 0.0);
    EXPECT_LT(world.signed_distance({0.5, 3.1}, 1.0), 0.0);
    // Inside, each cell counts on its own: as deep as the side of its cell.
    EXPECT_NEAR(world.signed_distance({0.1, 3.3}, 1.0), -0.1, kTol);
    EXPECT_NEAR(world.signed_distance({0.1, 2.4}, 1.0), 0.6, kTol);
    EXPECT_NEAR(world.signed_distance({1.0, 3.3}, 1.0), 0.4, kTol);
    EXPECT_NEAR(world.signed_distance({0.1, 3.9}, 1.0), 0.3, kTol);
    const auto hit = world.cast_ray({{0.1, 0.0}, {0.0, 1.0}, 10.0});
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->distance, 3.0, kTol);
  }
}

TEST(OccupancyMapPng, DarkAndOpaqueIsOccupied) {
  // One pixel per case, premultiplied ARGB.
  const std::uint32_t cases[] = {
      0xff4d4d4du,  // dark grey (0.3): occupied
      0xffb3b3b3u,  // light grey (0.7): free
      0x00000000u,  // transparent: free
      0xcc000000u,  // black at alpha 0.8: occupied
      0x4d000000u,  // black at alpha 0.3: free
      0xff0000ffu,  // pure blue (luminance 0.07): occupied
      0xff00ff00u,  // pure green (luminance 0.72): free
  };
  const bool expected[] = {true, false, false, true, false, true, false};
  const std::string path = write_png("levels", CAIRO_FORMAT_ARGB32, 7, 1, [&](int x, int) { return cases[x]; });
  const std::optional<OccupancyMap> map = OccupancyMap::load_png(path, {0.0, 0.0}, {7.0, 1.0});
  for (int x = 0; x < 7; ++x) EXPECT_EQ(map->occupied(x, 0), expected[x]) << "pixel " << x;
}

TEST(OccupancyMapPng, UnreadableFilesGiveAReason) {
  std::string why;
  const std::string missing = ::testing::TempDir() + "/formation_no_such_map.png";
  why = load_error(missing, {0, 0}, {1, 1});
  EXPECT_NE(why.find(missing), std::string::npos) << why;

  const std::string not_png = ::testing::TempDir() + "/formation_not_a_png.png";
  {
    std::ofstream out(not_png);
    out << "this is not an image\n";
  }
  why = load_error(not_png, {0, 0}, {1, 1});
  EXPECT_NE(why.find(not_png), std::string::npos) << why;
  EXPECT_NE(why.find("is not a PNG file"), std::string::npos) << why;
  EXPECT_EQ(why.find("memory"), std::string::npos) << why;

  // A netpbm map (as ROS map_server writes) is named as such.
  const std::string pgm = ::testing::TempDir() + "/formation_map.pgm";
  {
    std::ofstream out(pgm, std::ios::binary);
    out << "P5\n2 2\n255\n" << std::string(4, '\0');
  }
  why = load_error(pgm, {0, 0}, {1, 1});
  EXPECT_NE(why.find("PGM"), std::string::npos) << why;

  // A real PNG cut short is damaged, not "out of memory".
  const std::string good = write_png("whole", CAIRO_FORMAT_ARGB32, 64, 64,
                                     [](int x, int y) { return (x * y) % 7 == 0 ? 0xff000000u : 0xffffffffu; });
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_GT(bytes.size(), 60u);
  const std::string cut = ::testing::TempDir() + "/formation_cut.png";
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  why = load_error(cut, {0, 0}, {1, 1});
  EXPECT_NE(why.find("damaged or cut short"), std::string::npos) << why;
}

}  // namespace
}  // namespace formation::world

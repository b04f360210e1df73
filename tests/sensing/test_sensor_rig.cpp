// The fast read of a robot's sensors (SensorRig, its cull grid, the
// distance fields) against brute force over the same rays.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "formation/geometry/angle.hpp"
#include "formation/robot/robot_model.hpp"
#include "formation/world/world.hpp"
#include "sensing/range_sensing.hpp"
#include "support/random_star.hpp"

namespace formation::sensing {
namespace {

using geometry::Circle;
using geometry::Pose2;
using geometry::Vec2;

struct RobotSensorCheck {
  int world;
  int query;
  std::size_t sensor;
  std::string where() const {
    return "world " + std::to_string(world) + " query " + std::to_string(query) + " sensor " + std::to_string(sensor);
  }
};

// A random world: star polygons, circles, optionally bounds and a bitmap.
world::World random_world(std::mt19937_64& rng, double half) {
  std::uniform_real_distribution<double> coord(-half, half);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<geometry::Polygon> polys;
  std::vector<Circle> circles;
  const int n_poly = static_cast<int>(u01(rng) * 6);
  for (int i = 0; i < n_poly; ++i) {
    if (auto p = geometry::try_make_polygon(::formation::testing::random_star(rng, {coord(rng), coord(rng)}, 0.2, 1.5)))
      polys.push_back(*p);
  }
  const int n_circ = static_cast<int>(u01(rng) * 6);
  for (int i = 0; i < n_circ; ++i) circles.push_back({{coord(rng), coord(rng)}, 0.1 + u01(rng)});
  std::optional<geometry::Rect> bounds;
  if (u01(rng) < 0.5) bounds = geometry::Rect{{-half - 1.0, -half - 1.0}, {half + 1.0, half + 1.0}};
  std::optional<world::OccupancyMap> map;
  if (u01(rng) < 0.5) {
    const int cols = 20 + static_cast<int>(u01(rng) * 40);
    const int rows = 20 + static_cast<int>(u01(rng) * 40);
    std::vector<std::uint8_t> cells(static_cast<std::size_t>(cols) * rows);
    for (auto& c : cells) c = u01(rng) < 0.08 ? 1 : 0;
    map.emplace(cols, rows, std::move(cells), Vec2{-half, -half}, Vec2{2.0 * half, 1.7 * half});
  }
  return world::World(std::move(polys), std::move(circles), bounds, std::move(map));
}

TEST(SensorRig, RaysSpanEachBeamFromItsMount) {
  const robot::RobotModel m = robot::x80();
  const SensorRig rig(m);
  ASSERT_EQ(rig.sensor_count(), m.sensors.size());
  EXPECT_EQ(rig.ray_count(), 6u * 3u + 7u * 2u);
  EXPECT_NEAR(rig.reach(), std::hypot(0.14, 0.14) + 2.55, 1e-12);
  const Pose2 pose{{1.0, -2.0}, 0.7};
  for (std::size_t i = 0; i < m.sensors.size(); ++i) {
    std::vector<geometry::Ray> rays(rig.rays_of(i));
    rig.rays(i, pose, rays);
    const Pose2 mount = pose.compose(m.sensors[i].mount);
    for (std::size_t k = 0; k < rays.size(); ++k) {
      EXPECT_NEAR(distance(rays[k].origin, mount.position), 0.0, 1e-12);
      const double frac = static_cast<double>(k) / static_cast<double>(rays.size() - 1) - 0.5;
      EXPECT_NEAR(
          geometry::angle_diff(geometry::angle_of(rays[k].direction), mount.theta + frac * m.sensors[i].fov_rad), 0.0,
          1e-12);
      EXPECT_EQ(rays[k].max_range, m.sensors[i].max_range_m);
    }
  }
}

TEST(SensorRig, CullGridKeepsEveryRayADiscMeetsAndFewOthers) {
  std::mt19937_64 rng(77);
  const robot::RobotModel model = robot::x80();
  const SensorRig rig(model, 0.3);
  const Pose2 at_origin{{0.0, 0.0}, 0.0};
  std::vector<geometry::Ray> rays;
  for (std::size_t i = 0; i < rig.sensor_count(); ++i) {
    std::vector<geometry::Ray> r(rig.rays_of(i));
    rig.rays(i, at_origin, r);
    rays.insert(rays.end(), r.begin(), r.end());
  }
  ASSERT_EQ(rays.size(), rig.ray_count());
  std::uniform_real_distribution<double> coord(-3.6, 3.6);
  std::size_t kept = 0;
  std::size_t met = 0;
  const int n = 200000;
  for (int q = 0; q < n; ++q) {
    // Most within the grid's radius, some beyond it (tried against every ray).
    const double radius = std::uniform_real_distribution<double>(0.0, q % 10 == 0 ? 0.9 : 0.3)(rng);
    const Circle disc{{coord(rng), coord(rng)}, radius};
    const std::uint64_t* mask = rig.rays_near(disc.center, disc.radius);
    for (std::size_t k = 0; k < rays.size(); ++k) {
      const bool in_mask = mask != nullptr && ((mask[k / 64] >> (k % 64)) & 1u) != 0;
      kept += in_mask;
      if (!geometry::cast_ray(rays[k], disc)) continue;
      ++met;
      ASSERT_TRUE(in_mask) << "disc (" << disc.center.x << ", " << disc.center.y << ") r " << disc.radius << " ray "
                           << k;
    }
  }
  EXPECT_GT(met, 20000u);
  // The grid is worth having: it keeps a few rays per disc, not all 32.
  EXPECT_LT(static_cast<double>(kept) / n, 4.0);
}

TEST(ReadSensorsFast, MatchesBruteForceOverTheRigsRaysInRandomWorlds) {
  std::mt19937_64 rng(2024);
  const robot::RobotModel model = robot::x80();
  const SensorRig rig(model);
  const SensorRig plain_rig(model, SensorRig::kNoCullGrid);
  SensingScratch scratch;
  int hits = 0;
  int robot_hits = 0;
  for (int w = 0; w < 60; ++w) {
    const double half = std::uniform_real_distribution<double>(2.0, 8.0)(rng);
    const world::World world = random_world(rng, half);
    // Robots scattered densely, some overlapping one another (sensing must
    // not care), of several radii.
    std::uniform_real_distribution<double> coord(-half, half);
    std::vector<Circle> discs;
    const int n = std::uniform_int_distribution<int>(1, 120)(rng);
    for (int i = 0; i < n; ++i)
      discs.push_back({{coord(rng), coord(rng)}, std::uniform_real_distribution<double>(0.05, 0.6)(rng)});
    for (int q = 0; q < 20; ++q) {
      const std::size_t self = std::uniform_int_distribution<std::size_t>(0, discs.size() - 1)(rng);
      const Pose2 pose{discs[self].center, std::uniform_real_distribution<double>(-geometry::kPi, geometry::kPi)(rng)};
      std::vector<RangeReading> fast(model.sensors.size());
      random::Stream noise(1, 0, 1);
      read_sensors(world, rig, discs, self, pose, noise, scratch, fast);
      // Without the cull grid, every disc against every ray: the same.
      std::vector<RangeReading> plain(model.sensors.size());
      random::Stream noise_plain(1, 0, 1);
      read_sensors(world, plain_rig, discs, self, pose, noise_plain, scratch, plain);
      for (std::size_t i = 0; i < plain.size(); ++i) {
        ASSERT_EQ(plain[i].range_m, fast[i].range_m) << i;
        ASSERT_EQ(plain[i].hit, fast[i].hit) << i;
      }
      for (std::size_t i = 0; i < model.sensors.size(); ++i) {
        std::vector<geometry::Ray> rays(rig.rays_of(i));
        rig.rays(i, pose, rays);
        std::optional<double> want;
        bool by_robot = false;
        for (const geometry::Ray& r : rays) {
          const auto t = cast_ray(world, {discs, self}, r);
          if (t && (!want || *t < *want)) {
            want = t;
            by_robot = !world.cast_ray(r) || world.cast_ray(r)->distance > *t;
          }
        }
        const RobotSensorCheck c{w, q, i};
        ASSERT_EQ(fast[i].hit, want.has_value()) << c.where();
        if (want) {
          ASSERT_EQ(fast[i].range_m, std::clamp(*want, model.sensors[i].min_range_m, model.sensors[i].max_range_m))
              << c.where();
          ++hits;
          robot_hits += by_robot;
        } else {
          ASSERT_EQ(fast[i].range_m, model.sensors[i].max_range_m) << c.where();
        }
      }
    }
  }
  EXPECT_GT(hits, 3000);
  EXPECT_GT(robot_hits, 1000);
}

}  // namespace
}  // namespace formation::sensing

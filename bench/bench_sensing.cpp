// Micro-benchmarks of what a swarm step spends its time on: reading an X80's
// 13 sensors (32 rays) among neighbours at the bench density of one robot
// per 2.5 m^2, single rays through an occupancy bitmap, and rebuilding and
// querying the robot index. Figures are reported, never asserted.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "formation/geometry/angle.hpp"
#include "formation/robot/robot_model.hpp"
#include "formation/world/world.hpp"
#include "random/stream.hpp"
#include "sensing/range_sensing.hpp"
#include "world/disc_index.hpp"

namespace {

using formation::geometry::Circle;
using formation::geometry::Pose2;
using formation::geometry::Vec2;

constexpr double kAreaPerRobot = 2.5;  // m^2

// Robots on a jittered lattice at the bench density, none overlapping.
std::vector<Pose2> crowd(std::size_t n, double& side) {
  side = std::sqrt(static_cast<double>(n) * kAreaPerRobot);
  const double pitch = std::sqrt(kAreaPerRobot);
  const auto per_row = static_cast<std::size_t>(std::ceil(side / pitch));
  formation::random::Stream rng(7, 0, 0);
  std::vector<Pose2> poses;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = (static_cast<double>(i % per_row) + 0.5) * pitch + 0.6 * (rng.uniform() - 0.5);
    const double y = (static_cast<double>(i / per_row) + 0.5) * pitch + 0.6 * (rng.uniform() - 0.5);
    poses.push_back({{x, y}, formation::geometry::wrap_angle(6.283185307179586 * rng.uniform())});
  }
  return poses;
}

// A bitmap of 0.2 m cells with random round boulders covering about a third.
formation::world::OccupancyMap boulders(double side) {
  const double cell = 0.2;
  const int n = static_cast<int>(std::ceil(side / cell));
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(n) * n, 0);
  formation::random::Stream rng(11, 0, 0);
  const int count = static_cast<int>(side * side / 12.0);
  for (int b = 0; b < count; ++b) {
    const double cx = rng.uniform() * n, cy = rng.uniform() * n, r = 2.0 + 6.0 * rng.uniform();
    for (int y = std::max(0, static_cast<int>(cy - r)); y < std::min(n, static_cast<int>(cy + r) + 1); ++y) {
      for (int x = std::max(0, static_cast<int>(cx - r)); x < std::min(n, static_cast<int>(cx + r) + 1); ++x) {
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) occ[static_cast<std::size_t>(y) * n + x] = 1;
      }
    }
  }
  return {n, n, std::move(occ), {0.0, 0.0}, {n * cell, n * cell}};
}

void read_all(benchmark::State& state, const formation::world::World& world, const std::vector<Pose2>& poses) {
  const formation::robot::RobotModel model = formation::robot::x80();
  // Culling for robots of this model, as the simulation does.
  const formation::sensing::SensorRig rig(model, model.radius_m);
  std::vector<Vec2> centers;
  for (const Pose2& p : poses) centers.push_back(p.position);
  formation::world::DiscIndex index;
  index.rebuild(centers, 1.0);
  formation::sensing::SensingScratch scratch;
  formation::random::Stream noise(1, 0, 1);
  std::vector<Circle> nearby;
  std::vector<formation::sensing::RangeReading> out(model.sensors.size());
  std::size_t id = 0;
  std::uint64_t rays = 0;
  for (auto _ : state) {
    const Pose2& pose = poses[id];
    nearby.clear();
    index.visit_near(pose.position, rig.reach() + model.radius_m, [&](const formation::world::DiscIndex::Entry& e) {
      if (e.id != id) nearby.push_back({e.center, model.radius_m});
    });
    rays +=
        formation::sensing::read_sensors(world, rig, nearby, static_cast<std::size_t>(-1), pose, noise, scratch, out);
    benchmark::DoNotOptimize(out.data());
    id = (id + 1) % poses.size();
  }
  state.counters["reads_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
}

void BM_ReadSensorsOpenCrowd(benchmark::State& state) {
  double side = 0.0;
  const auto poses = crowd(static_cast<std::size_t>(state.range(0)), side);
  const formation::world::World world({}, {}, formation::geometry::Rect{{-1.0, -1.0}, {side + 1.0, side + 1.0}},
                                      std::nullopt);
  read_all(state, world, poses);
}
BENCHMARK(BM_ReadSensorsOpenCrowd)->Arg(1000)->Arg(10000);

void BM_ReadSensorsBitmapCrowd(benchmark::State& state) {
  double side = 0.0;
  auto poses = crowd(static_cast<std::size_t>(state.range(0)), side);
  formation::world::World world({}, {}, std::nullopt, boulders(side));
  // Robots stand only where the bitmap is free.
  std::erase_if(poses, [&](const Pose2& p) { return world.clearance({p.position, 0.19}, 0.2) < 0.0; });
  read_all(state, world, poses);
}
BENCHMARK(BM_ReadSensorsBitmapCrowd)->Arg(1000)->Arg(10000);

void BM_BitmapCastRay(benchmark::State& state) {
  const formation::world::OccupancyMap map = boulders(100.0);
  formation::random::Stream rng(3, 0, 0);
  std::vector<formation::geometry::Ray> rays;
  for (int i = 0; i < 4096; ++i) {
    rays.push_back({{100.0 * rng.uniform(), 100.0 * rng.uniform()},
                    formation::geometry::unit(6.283185307179586 * rng.uniform()),
                    static_cast<double>(state.range(0)) / 100.0});
  }
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(map.cast_ray(rays[k]));
    k = (k + 1) % rays.size();
  }
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BitmapCastRay)->Arg(80)->Arg(255)->Arg(2000);  // range in cm: IR, sonar, long

void BM_DiscIndexRebuild(benchmark::State& state) {
  double side = 0.0;
  const auto poses = crowd(static_cast<std::size_t>(state.range(0)), side);
  std::vector<Vec2> centers;
  for (const Pose2& p : poses) centers.push_back(p.position);
  formation::world::DiscIndex index;
  for (auto _ : state) {
    index.rebuild(centers, 1.0);
    benchmark::ClobberMemory();
  }
  state.counters["robots_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(centers.size()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DiscIndexRebuild)->Arg(1000)->Arg(100000);

void BM_DiscIndexQuery(benchmark::State& state) {
  double side = 0.0;
  const auto poses = crowd(100000, side);
  std::vector<Vec2> centers;
  for (const Pose2& p : poses) centers.push_back(p.position);
  formation::world::DiscIndex index;
  index.rebuild(centers, 1.0);
  const double reach = static_cast<double>(state.range(0)) / 100.0;
  std::size_t id = 0;
  for (auto _ : state) {
    std::size_t near = 0;
    const Vec2 p = centers[id];
    index.visit_near(
        p, reach, [&](const formation::world::DiscIndex::Entry& e) { near += norm2(e.center - p) <= reach * reach; });
    benchmark::DoNotOptimize(near);
    id = (id + 7919) % centers.size();
  }
}
BENCHMARK(BM_DiscIndexQuery)->Arg(100)->Arg(293);  // reach in cm: contacts, sensing

}  // namespace

BENCHMARK_MAIN();

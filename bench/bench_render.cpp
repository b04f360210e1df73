// Rendering costs: one 2000-robot frame, and the replay of a 20-robot,
// 3000-step run. Figures are reported, never asserted.

#include <benchmark/benchmark.h>

#include <cmath>
#include <exception>
#include <filesystem>

#include "formation/geometry/angle.hpp"
#include "formation/render/final_image.hpp"
#include "formation/render/replay.hpp"
#include "render/scene_builder.hpp"

namespace {

using formation::geometry::Pose2;

// A recording of n robots on concentric circles in a 60 m arena with a few
// obstacles, `frames` frames long; made by hand so only drawing is timed.
formation::sim::Recording circling(std::size_t n, std::size_t frames) {
  formation::sim::Recording rec;
  rec.dt_s = 0.1;
  for (std::size_t id = 0; id < n; ++id) {
    rec.robots.push_back(
        {"r" + std::to_string(id + 1), formation::sim::Role::member, formation::robot::x80(), std::nullopt});
  }
  for (std::size_t f = 0; f < frames; ++f) {
    rec.times.push_back(0.1 * static_cast<double>(f));
    for (std::size_t id = 0; id < n; ++id) {
      const double ring = 3.0 + 0.5 * static_cast<double>(id % 50);
      const double a = 0.05 * static_cast<double>(f) / ring +
                       formation::geometry::kTwoPi * static_cast<double>(id) / static_cast<double>(n);
      rec.poses.push_back({{ring * std::cos(a), ring * std::sin(a)}, a + formation::geometry::kPi / 2});
      rec.twists.push_back({0.05, 0.05 / ring});
    }
  }
  return rec;
}

formation::world::World arena() {
  std::vector<formation::geometry::Circle> circles{{{0, 0}, 1.5}, {{10, 10}, 2.0}, {{-12, 8}, 1.0}};
  return formation::world::World({}, std::move(circles), formation::geometry::Rect{{-30, -30}, {30, 30}}, std::nullopt);
}

void frame_2000_robots(benchmark::State& state) {
  const auto world = arena();
  const auto rec = circling(2000, 100);
  formation::render::SceneOptions so;
  so.trail_window_s = 10.0;
  formation::render::ImageOptions opt;
  formation::render::PixelBuffer pixels;
  for (auto _ : state) {
    const auto scene = formation::render::scene_at(world, rec, rec.frame_count() - 1, "bench", so);
    try {
      formation::render::draw_pixels(scene, opt, pixels);
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      break;
    }
    benchmark::DoNotOptimize(pixels.data.data());
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void replay_20_robots_3000_steps(benchmark::State& state) {
  const auto world = arena();
  const auto rec = circling(20, 3001);
  const std::string path = (std::filesystem::temp_directory_path() / "bench_replay.html").string();
  for (auto _ : state) {
    try {
      formation::render::write_replay(world, rec, path);
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
  }
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove(path);
}

}  // namespace

BENCHMARK(frame_2000_robots)->Unit(benchmark::kMillisecond);
BENCHMARK(replay_20_robots_3000_steps)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

// The sense-decide-act step of one X80 (13 sensors, 30 rays, the
// velocity-potential controller, the motion and its contact checks) in the
// thesis' worlds. Figures are reported, never asserted.

#include <benchmark/benchmark.h>

#include <string>

#include "formation/scenario/scenario.hpp"

namespace {

void robot_step(benchmark::State& state, const std::string& name, const std::string& controller) {
  const auto file = formation::scenario::resolve(name);
  if (!file) {
    state.SkipWithError(("no bundled scenario " + name).c_str());
    return;
  }
  const auto scn = formation::scenario::load(*file, {{"controller.type", controller, {}}});
  auto sim = formation::scenario::make_simulation(scn);
  std::uint64_t rays = 0;
  for (auto _ : state) {
    if (sim->done()) {
      // A finished run starts again, outside the timing.
      state.PauseTiming();
      rays += sim->rays_cast();
      sim = formation::scenario::make_simulation(scn);
      state.ResumeTiming();
    }
    sim->step();
  }
  rays += sim->rays_cast();
  state.counters["robot_steps_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(sim->robot_count()), benchmark::Counter::kIsRate);
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(robot_step, concave_velocity_potential, std::string("thesis/ch8-concave"),
                  std::string("velocity_potential"));
BENCHMARK_CAPTURE(robot_step, concave_apf, std::string("thesis/ch8-concave"), std::string("apf"));
BENCHMARK_CAPTURE(robot_step, narrow_passage_velocity_potential, std::string("thesis/ch8-narrow-passage"),
                  std::string("velocity_potential"));

BENCHMARK_MAIN();

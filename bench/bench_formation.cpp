// One step of a whole formation: a leader driving straight and N followers
// in a V (every X80 sensor cast, the leader's corridor measured, each
// follower's law, avoidance and braking, the motions and contact checks).
// Figures are reported, never asserted.

#include <benchmark/benchmark.h>

#include <memory>

#include "formation/control/leader_follower.hpp"
#include "formation/formation/shapes.hpp"
#include "formation/sim/simulation.hpp"

namespace {

namespace fm = formation;

std::unique_ptr<fm::sim::Simulation> make_team(std::size_t followers) {
  fm::formation::FormationParams p;  // a V, 0.75 m, 30 deg: the thesis' X80 experiments
  const fm::geometry::Pose2 leader{{5.0, 0.0}, 0.0};
  std::vector<fm::sim::RobotSetup> robots;
  fm::sim::RobotSetup lead;
  lead.name = "leader";
  lead.role = formation::sim::Role::leader;
  lead.pose = leader;
  lead.controller = std::make_unique<fm::control::PrescribedMotion>(0.6, 0.0);
  robots.push_back(std::move(lead));
  const auto slots = fm::formation::v_slots(followers, p.spacing_m, p.angle_rad);
  for (std::size_t i = 0; i < followers; ++i) {
    fm::sim::RobotSetup f;
    f.name = "follower";
    f.role = formation::sim::Role::follower;
    f.pose = {fm::formation::slot_position(leader, slots[i]), 0.0};
    f.controller = std::make_unique<fm::control::FormationFollower>(fm::control::LeaderFollowerParams{},
                                                                    fm::control::VelocityPotentialParams{});
    robots.push_back(std::move(f));
  }
  fm::sim::SimConfig config;
  config.max_time_s = 1e6;
  config.stop = fm::sim::StopCondition::max_time;
  config.formation = p;
  return std::make_unique<fm::sim::Simulation>(fm::world::World{}, std::move(robots), config);
}

void formation_step(benchmark::State& state) {
  const auto followers = static_cast<std::size_t>(state.range(0));
  auto sim = make_team(followers);
  for (auto _ : state) sim->step();
  state.counters["robot_steps_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(followers + 1), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(formation_step)->Arg(5)->Arg(50)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();

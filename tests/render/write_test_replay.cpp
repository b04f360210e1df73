// Writes replay.html of a fixed run for the browser test (tests/browser/):
// robots circling a hexagon at 0.4 m/s, simulated with constant commands.
// usage: write_test_replay OUT.html [ROBOTS=5] [SECONDS=30] [MAX_BYTES=2000000]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "formation/control/controller.hpp"
#include "formation/render/replay.hpp"
#include "formation/robot/robot_model.hpp"
#include "formation/sim/recording.hpp"
#include "formation/sim/simulation.hpp"

namespace {

using namespace formation;

// The same (v, omega) whatever it observes.
class ConstantCommand : public control::Controller {
 public:
  ConstantCommand(double v, double omega) : cmd_{v, omega} {}
  control::Command decide(const control::Observation&) override { return cmd_; }
  std::string_view type() const override { return "constant"; }

 private:
  control::Command cmd_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 5) {
    std::fprintf(stderr, "usage: %s OUT.html [ROBOTS] [SECONDS] [MAX_BYTES]\n", argv[0]);
    return 2;
  }
  const std::string out = argv[1];
  const int robots = argc > 2 ? std::atoi(argv[2]) : 5;
  const double seconds = argc > 3 ? std::atof(argv[3]) : 30.0;
  const long long max_bytes = argc > 4 ? std::atoll(argv[4]) : 2'000'000;
  if (robots < 1 || robots > 64 || !(seconds > 0.0) || max_bytes < 1) {
    std::fprintf(stderr, "write_test_replay: 1..64 robots, a positive duration and size\n");
    return 2;
  }

  // A 12 m x 12 m arena with a hexagon of 1.5 m circumradius in the middle.
  std::vector<geometry::Vec2> hex;
  for (int k = 0; k < 6; ++k) hex.push_back(1.5 * geometry::unit(k * geometry::kPi / 3.0 + geometry::kPi / 6.0));
  std::vector<geometry::Polygon> polygons;
  polygons.push_back(*geometry::try_make_polygon(hex));
  world::World world(std::move(polygons), {{{4.5, 4.5}, 0.4}}, geometry::Rect{{-6.0, -6.0}, {6.0, 6.0}}, std::nullopt);

  // Up to 16 robots share a ring 2.2 m out, close enough for the side
  // rangers to see the hexagon; more go on a second ring at 4 m.
  std::vector<sim::RobotSetup> setups;
  constexpr double kV = 0.4;
  for (int id = 0; id < robots; ++id) {
    const int ring = id < 16 ? 0 : 1;
    const int on_ring = ring == 0 ? std::min(robots, 16) : robots - 16;
    const int slot = ring == 0 ? id : id - 16;
    const double radius = ring == 0 ? 2.2 : 4.0;
    const double phase = geometry::kTwoPi * slot / on_ring;
    sim::RobotSetup s;
    s.name = id == 0 ? "leader" : "robot" + std::to_string(id + 1);
    s.role = id == 0  ? ::formation::sim::Role::leader
             : id < 3 ? ::formation::sim::Role::follower
                      : ::formation::sim::Role::navigator;
    s.model = robot::x80();
    s.pose = {radius * geometry::unit(phase), geometry::wrap_angle(phase + geometry::kPi / 2.0)};
    s.goal = sim::Goal{{5.0, -5.0}, 0.3};
    s.controller = std::make_unique<ConstantCommand>(kV, kV / radius);
    setups.push_back(std::move(s));
  }
  sim::SimConfig config;
  config.dt_s = 0.1;
  config.max_time_s = seconds;
  config.stop = sim::StopCondition::max_time;
  sim::Simulation simulation(std::move(world), std::move(setups), config);
  sim::Recorder recorder(simulation);
  while (!simulation.done()) {
    simulation.step();
    recorder.after_step(simulation);
  }
  recorder.finish(simulation);

  render::ReplayOptions opt;
  opt.max_bytes = static_cast<std::size_t>(max_bytes);
  opt.title = "test: " + std::to_string(robots) + " robots round a hexagon";
  try {
    render::write_replay(simulation.world(), recorder.recording(), out, opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "write_test_replay: %s\n", e.what());
    return 1;
  }
  std::printf("%s: %zu frames\n", out.c_str(), recorder.recording().frame_count());
  return 0;
}

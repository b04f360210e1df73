// Twenty X80s cross a field with three posts in it, each driven by a
// controller written here (head for the goal, keep right of whatever is
// ahead), then the same field with the library's own navigator. It shows
// the library's loop around a controller of your own: the simulation
// senses for it, calls decide() for every robot every step, carries the
// commands out and measures the run.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "formation/control/controller.hpp"
#include "formation/control/velocity_potential.hpp"
#include "formation/geometry/angle.hpp"
#include "formation/sim/simulation.hpp"
#include "formation/world/world.hpp"

namespace {

using formation::control::Command;
using formation::control::Observation;

class KeepRight : public formation::control::Controller {
 public:
  explicit KeepRight(long& decisions) : decisions_(decisions) {}

  Command decide(const Observation& obs) override {
    ++decisions_;
    if (!obs.goal) return {};
    const auto to_goal = *obs.goal - obs.pose.position;
    const double error = formation::geometry::angle_diff(std::atan2(to_goal.y, to_goal.x), obs.pose.theta);
    // The nearest reading within 45 degrees of the nose.
    double ahead = kLookM;
    for (const auto& r : obs.ranges) {
      if (r.hit && std::abs(r.bearing_rad) <= std::numbers::pi / 4.0) ahead = std::min(ahead, r.range_m);
    }
    const double room = std::clamp((ahead - kStopM) / (kLookM - kStopM), 0.0, 1.0);
    const double v = kCruiseMps * room * std::max(0.0, std::cos(error));
    // Toward the goal, and to the right the nearer something is ahead.
    const double omega = std::clamp(room * 1.5 * error - kSwerveRadps * (1.0 - room), -1.0, 1.0);
    return {v, omega};
  }
  std::string_view type() const override { return "keep_right"; }

 private:
  static constexpr double kLookM = 0.8;        // readings nearer than this slow and turn it [m]
  static constexpr double kStopM = 0.15;       // ... and at this it stops [m]
  static constexpr double kCruiseMps = 0.3;    // [m/s]
  static constexpr double kSwerveRadps = 0.8;  // [rad/s]
  long& decisions_;
};

// The field, its robots each driven by a controller from `make`, run to
// its end; prints what happened.
template <class Make>
void cross_the_field(const char* title, Make make) {
  namespace geo = formation::geometry;
  constexpr int kRobots = 20;
  std::vector<formation::sim::RobotSetup> robots;
  for (int i = 0; i < kRobots; ++i) {
    // Two files down the west side, each robot bound for the same place on
    // the east.
    const double x = i % 2 == 0 ? -5.0 : -4.0;
    const double y = -4.5 + static_cast<double>(i / 2);
    formation::sim::RobotSetup r;
    r.name = "robot" + std::to_string(i);
    r.pose = {{x, y}, 0.0};
    r.goal = formation::sim::Goal{{x + 9.0, y}, 0.2};
    r.controller = make();
    robots.push_back(std::move(r));
  }
  const std::vector<geo::Circle> posts{{{0.0, 2.5}, 0.5}, {{0.0, -2.5}, 0.5}, {{1.5, 0.0}, 0.4}};
  const formation::world::World world({}, posts, geo::Rect{{-6.0, -6.0}, {6.0, 6.0}}, std::nullopt);
  formation::sim::SimConfig config;
  config.max_time_s = 200.0;
  formation::sim::Simulation sim(world, std::move(robots), config);
  while (!sim.done()) sim.step();

  const auto& m = sim.metrics();
  const std::string_view why = formation::sim::to_string(*sim.stop_reason());
  std::printf("%s: %lld steps, arrived %zu/%d at %.1f s (%.*s), contacts %lld with robots, %lld with posts\n", title,
              static_cast<long long>(sim.tick()), m.arrived_count, kRobots, sim.time(), static_cast<int>(why.size()),
              why.data(), static_cast<long long>(m.robot_collisions), static_cast<long long>(m.obstacle_collisions));
}

}  // namespace

int main() {
  long decisions = 0;
  cross_the_field("keep_right", [&decisions] { return std::make_unique<KeepRight>(decisions); });
  std::printf("keep_right decided %ld times\n", decisions);
  cross_the_field("velocity_potential", [] { return std::make_unique<formation::control::VelocityPotential>(); });
  return 0;
}

#include "formation/scenario/controller_limits.hpp"

#include <algorithm>
#include <cmath>

namespace formation::scenario {

// The same choice of controller per robot as make_simulation's.
std::vector<ControllerLimits> controller_limits(const Scenario& s, const sim::Simulation& sim) {
  const control::VelocityPotentialParams& vp = s.controller.velocity_potential;
  std::vector<ControllerLimits> out;
  out.reserve(sim.robot_count());
  for (std::size_t id = 0; id < sim.robot_count(); ++id) {
    ControllerLimits l{vp.v_max, vp.omega_max};
    if (s.controller.type == "leader_follower" && s.formation) {
      if (id != s.sim.leader) {
        l = {s.controller.follower.v_max, s.controller.follower.omega_max};
      } else if (s.formation->leader_motion) {
        const robot::RobotModel& drive = sim.model(id);
        l = {std::min(std::abs(s.formation->leader_motion->v), drive.v_max_mps),
             std::min(std::abs(s.formation->leader_motion->omega), drive.omega_max_radps)};
      }
    } else if (s.controller.type == "apf") {
      l = {s.controller.apf.v_max, s.controller.apf.omega_max};
    }
    out.push_back(l);
  }
  return out;
}

}  // namespace formation::scenario

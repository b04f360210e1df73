#pragma once

#include <vector>

#include "formation/scenario/scenario.hpp"
#include "formation/sim/simulation.hpp"

namespace formation::scenario {

/// The speed and turn-rate limits a robot's controller runs with.
struct ControllerLimits {
  double v_max_mps = 0.0;        ///< [m/s]; >= 0
  double omega_max_radps = 0.0;  ///< [rad/s]; >= 0
};

/// By robot id, the limits of the controllers make_simulation(s) gives the
/// robots of `sim` (built from s): the navigator's v_max and omega_max
/// (velocity_potential, self_organizing, a formation's navigating leader),
/// apf's, a follower's controller.follower ones, and for a prescribed
/// leader its |v| and |omega|, each within its drive's limit (the drive
/// carries out no more).
std::vector<ControllerLimits> controller_limits(const Scenario& s, const sim::Simulation& sim);

}  // namespace formation::scenario

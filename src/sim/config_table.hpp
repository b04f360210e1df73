#pragma once

#include <span>

#include "formation/control/param_table.hpp"
#include "formation/sim/simulation.hpp"

namespace formation::sim {

/// The keys of the scenario's `sim` section, one row a member of SimConfig;
/// the members set from elsewhere (the seed, the leader, --threads, ...)
/// have no key and say where they come from.
std::span<const control::ParamField<SimConfig>> sim_fields();

}  // namespace formation::sim

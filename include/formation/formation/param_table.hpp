#pragma once

#include <span>

#include "formation/control/param_table.hpp"
#include "formation/formation/team.hpp"

namespace formation::formation {

/// The keys of the scenario's `formation` section that set FormationParams,
/// one row a member (angles typed in degrees). The section's `leader` and
/// `leader_motion` are the scenario's, not the team's.
std::span<const control::ParamField<FormationParams>> formation_fields();

}  // namespace formation::formation

#pragma once

#include <limits>
#include <span>
#include <string_view>
#include <variant>

#include "formation/control/apf.hpp"
#include "formation/control/leader_follower.hpp"
#include "formation/control/velocity_potential.hpp"

namespace formation::control {

/// One tunable of a controller's parameter struct: the scenario key, its
/// unit, a line of documentation, and the member it sets. Numbers are
/// checked against [min, max] (min excluded when min_exclusive).
template <class P>
struct ParamField {
  std::string_view key;
  std::string_view unit;
  std::string_view doc;
  std::variant<double P::*, bool P::*> member;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
};

/// The keys of `controller.params` for type velocity_potential.
std::span<const ParamField<VelocityPotentialParams>> velocity_potential_fields();
/// The keys of `controller.params` for type apf.
std::span<const ParamField<ApfParams>> apf_fields();
/// The keys of `controller.follower` for type leader_follower.
std::span<const ParamField<LeaderFollowerParams>> leader_follower_fields();

}  // namespace formation::control

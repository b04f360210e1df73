#pragma once

#include <string_view>

namespace formation::sim {

/// What a robot is in a run: it navigates on its own, leads or follows a
/// formation, or is a member of a self-organizing swarm.
enum class Role { navigator, leader, follower, member };

/// Its name in metrics.json and the pictures' legends ("navigator", ...).
constexpr std::string_view to_string(Role r) {
  switch (r) {
    case Role::navigator:
      return "navigator";
    case Role::leader:
      return "leader";
    case Role::follower:
      return "follower";
    case Role::member:
      return "member";
  }
  return "navigator";
}

}  // namespace formation::sim

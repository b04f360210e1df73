#include "formation/formation/shapes.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace formation::formation {

using geometry::Vec2;

std::vector<Slot> platoon_slots(std::size_t followers, double spacing_m) {
  std::vector<Slot> slots;
  for (std::size_t i = 1; i <= followers; ++i) slots.push_back({static_cast<double>(i) * spacing_m, 0.0});
  return slots;
}

std::vector<Slot> v_slots(std::size_t followers, double spacing_m, double angle_rad) {
  std::vector<Slot> slots;
  for (std::size_t i = 1; i <= followers; ++i) {
    const double rank = 1.0 + static_cast<double>((i - 1) / 2);
    slots.push_back({spacing_m * rank, i % 2 == 0 ? angle_rad : -angle_rad});
  }
  return slots;
}

Vec2 slot_position(const geometry::Pose2& leader, const Slot& slot) {
  return leader.position - slot.rho_d_m * geometry::unit(leader.theta + slot.alpha_d_rad);
}

std::vector<std::size_t> assign_slots(const geometry::Pose2& leader, const std::vector<Vec2>& followers,
                                      const std::vector<Slot>& slots) {
  assert(slots.size() >= followers.size());
  struct Pair {
    double d;
    std::size_t follower;
    std::size_t slot;
  };
  std::vector<Pair> pairs;
  pairs.reserve(followers.size() * slots.size());
  for (std::size_t f = 0; f < followers.size(); ++f) {
    for (std::size_t s = 0; s < slots.size(); ++s) {
      pairs.push_back({distance(followers[f], slot_position(leader, slots[s])), f, s});
    }
  }
  // Ties broken by follower, then slot, so the result never depends on sort internals.
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.d != b.d ? a.d < b.d : a.follower != b.follower ? a.follower < b.follower : a.slot < b.slot;
  });
  constexpr std::size_t kFree = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> slot_of(followers.size(), kFree);
  std::vector<bool> taken(slots.size(), false);
  for (const Pair& p : pairs) {
    if (slot_of[p.follower] != kFree || taken[p.slot]) continue;
    slot_of[p.follower] = p.slot;
    taken[p.slot] = true;
  }
  return slot_of;
}

std::optional<double> v_angle_for_width(double width_m, std::size_t robots, double spacing_m, double max_angle_rad,
                                        double min_angle_rad) {
  if (robots < 2 || !(spacing_m > 0.0) || !(width_m > 0.0)) return std::nullopt;
  // The reconfiguration rule of DESIGN.md (thesis section 9.2): a quarter of the
  // passage against half the length of the V's arms.
  const double arg = (width_m / 4.0) / (static_cast<double>(robots - 1) * spacing_m / 2.0);
  const double angle = arg >= 1.0 ? max_angle_rad : std::min(std::asin(arg), max_angle_rad);
  if (angle < min_angle_rad) return std::nullopt;
  return angle;
}

}  // namespace formation::formation

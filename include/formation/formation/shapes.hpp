#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "formation/geometry/pose2.hpp"

namespace formation::formation {

/// A follower's place in a formation, relative to the leader, in the
/// follower law's own terms (thesis section 4.2): rho_d the distance to the
/// leader [m] and alpha_d the bearing at which the follower sees the leader
/// when both head the same way [rad]. alpha_d > 0 puts the follower behind
/// and to the right of the leader, alpha_d < 0 behind and to the left.
struct Slot {
  double rho_d_m = 0.0;
  double alpha_d_rad = 0.0;
};

/// A platoon (single file): follower i (1-based) at rho_d = i * spacing,
/// alpha_d = 0 (appendix I.2).
std::vector<Slot> platoon_slots(std::size_t followers, double spacing_m);

/// A V (appendix I.4.5): follower i (1-based) on the +angle side for even
/// i and the -angle side for odd i, at rho_d = spacing (1 + floor((i-1)/2)),
/// so the arms grow one spacing per pair. angle_rad in [0, pi/2).
std::vector<Slot> v_slots(std::size_t followers, double spacing_m, double angle_rad);

/// Where a slot is in the world for a leader at `leader`: the point rho_d
/// from the leader, back along the direction theta_L + alpha_d.
geometry::Vec2 slot_position(const geometry::Pose2& leader, const Slot& slot);

/// Gives each follower a slot, nearest pairs first (greedy), so followers
/// take the slots they start near, not their order in the file. Returns,
/// for each follower, the index of its slot. Precondition: slots.size() >=
/// followers.size().
std::vector<std::size_t> assign_slots(const geometry::Pose2& leader, const std::vector<geometry::Vec2>& followers,
                                      const std::vector<Slot>& slots);

/// The V half-angle that fits a passage of width w [m] for n robots at
/// spacing rho (thesis: asin((w/4) / ((n-1) rho / 2)) [rad]), capped at
/// max_angle_rad; nullopt when it is below min_angle_rad (single file).
std::optional<double> v_angle_for_width(double width_m, std::size_t robots, double spacing_m, double max_angle_rad,
                                        double min_angle_rad);

}  // namespace formation::formation

#include "formation/control/leader_follower.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "formation/geometry/angle.hpp"

namespace formation::control {

using geometry::wrap_angle;

PolarState polar_state(const geometry::Pose2& follower, const geometry::Pose2& leader) {
  const geometry::Vec2 d = leader.position - follower.position;
  PolarState s;
  s.rho = norm(d);
  s.alpha = wrap_angle(std::atan2(d.y, d.x) - follower.theta);                  // fig. 4.22
  s.psi = wrap_angle(s.alpha + follower.theta - leader.theta + geometry::kPi);  // eq. 4.99
  return s;
}

PolarState polar_rates(const PolarState& s, double v_f, double omega_f, double v_l, double omega_l) {
  // eq. 4.104: the follower's and the leader's contributions.
  const double lateral = (v_f * std::sin(s.alpha) + v_l * std::sin(s.psi)) / s.rho;
  return {-v_f * std::cos(s.alpha) - v_l * std::cos(s.psi), lateral - omega_f, lateral - omega_l};
}

namespace {
// One scale for both components, so the command keeps its direction in
// (v, omega) at the drive limits.
Command saturate(Command c, const LeaderFollowerParams& p) {
  const double scale =
      std::min({1.0, p.v_max / std::max(std::abs(c.v), 1e-12), p.omega_max / std::max(std::abs(c.omega), 1e-12)});
  return {c.v * scale, c.omega * scale};
}

// The state both laws use, guarded at their singular set: cos(alpha) = 0
// keeps its sign at a floor, rho a floor of its own.
struct Guarded {
  double cos_a;
  double rho;
  double e_rho;
  double e_alpha;
};
Guarded guarded(const PolarState& s, double rho_d, double alpha_d, const LeaderFollowerParams& p) {
  const double c = std::cos(s.alpha);
  return {c >= 0.0 ? std::max(c, p.min_cos_alpha) : std::min(c, -p.min_cos_alpha), std::max(s.rho, p.min_rho),
          s.rho - rho_d, wrap_angle(s.alpha - alpha_d)};
}
}  // namespace

Command follower_command(const PolarState& s, double rho_d, double alpha_d, double v_l, double omega_l,
                         const LeaderFollowerParams& p) {
  (void)omega_l;  // eq. 4.112: rho and alpha do not depend on the leader's turn rate
  const auto [cos_a, rho, e_rho, e_alpha] = guarded(s, rho_d, alpha_d, p);
  // eq. 4.112
  const double v = (p.k * e_rho - v_l * std::cos(s.psi)) / cos_a;
  const double omega = (std::sin(s.alpha) / cos_a) * (p.k * e_rho - v_l * std::cos(s.psi)) / rho +
                       v_l * std::sin(s.psi) / rho + p.k * e_alpha;
  return saturate({v, omega}, p);
}

Command pd_follower_command(const PolarState& s, double rho_d, double alpha_d, double v_l,
                            const LeaderFollowerParams& p) {
  const auto [cos_a, rho, e_rho, e_alpha] = guarded(s, rho_d, alpha_d, p);
  const double c = std::cos(s.alpha);
  const double tan_a = std::sin(s.alpha) / cos_a;
  // Appendix J, FollowerVelocity and FollowerAngVelocity; k_d < 1 keeps the
  // first denominator at least 1 - k_d.
  const double v = p.k_p / (1.0 + p.k_d * c) * e_rho - std::cos(s.psi) / cos_a * v_l;
  const double omega = p.k_p * tan_a / rho * e_rho + p.k_p / (1.0 + p.k_d) * e_alpha +
                       (1.0 + p.k_d) * (-std::cos(s.psi) * tan_a + std::sin(s.psi)) / rho * v_l;
  return saturate({v, omega}, p);
}

geometry::Vec2 desired_position(const geometry::Pose2& reference, double rho_d, double alpha_d) {
  return reference.position - rho_d * geometry::unit(reference.theta + alpha_d);
}

namespace {
// Hits outside the lane but within this of its axis (ahead or behind)
// may be of something that crosses it between the rays [rad].
constexpr double kSlantRad = 60.0 * geometry::kPi / 180.0;

// A blocked follower turns to face its slot when it is farther off the
// nose than kFacingRad, until it is within kFacedRad [rad].
constexpr double kFacingRad = 20.0 * geometry::kPi / 180.0;
constexpr double kFacedRad = 10.0 * geometry::kPi / 180.0;

// Remembered hits farther than this from the robot are forgotten [m].
constexpr double kMemoryReach = 1.0;

// A reading within this of the range at which its beam meets a teammate's
// footprint is taken as a reading of that teammate [m].
constexpr double kMateRangeTolerance = 0.05;

// True when a teammate explains reading r: its footprint lies in the beam
// (the axis within half the opening, widened by the disc's own angle) and
// at the range read.
bool on_teammate(const Observation& obs, const RangeObservation& r) {
  const geometry::Vec2 sensor = obs.pose.position + rotate(r.mount, obs.pose.theta);
  const double axis = obs.pose.theta + r.bearing_rad;
  return std::any_of(obs.teammates.begin(), obs.teammates.end(), [&](const geometry::Circle& m) {
    const geometry::Vec2 d = m.center - sensor;
    const double dist = norm(d);
    if (dist <= m.radius) return true;
    const double off = std::abs(geometry::angle_diff(std::atan2(d.y, d.x), axis));
    if (off > 0.5 * r.fov_rad + std::asin(m.radius / dist)) return false;
    return r.range_m >= dist - m.radius - kMateRangeTolerance && r.range_m <= dist + m.radius;
  });
}

// The follower's map: cells this near what was sensed would put the
// footprint in contact; readings farther than kMapHitRange mark nothing
// (a sonar's echo that far may come from well off its axis) [m].
constexpr double kMapHitRange = 1.6;
// A line of sight over the map ignores its first kSightSkipM: the robot
// may be nearer a wall than a cell's half-diagonal [m].
constexpr double kSightSkipM = 0.15;
// The leader's trail is searched within kTrailSearchM of the follower for
// the nearest point in sight, trying at most kTrailChecks points; the target
// is the farthest point in sight within kTrailLookaheadM along it [m].
constexpr double kTrailSearchM = 3.0;
constexpr std::size_t kTrailChecks = 40;
constexpr double kTrailLookaheadM = 1.0;
// With the leader arrived, a follower this near its slot stands [m].
constexpr double kInSlotM = 0.05;
// ... and turns on the spot toward it while it is more than this off its
// nose [rad].
constexpr double kPointTurnRad = geometry::kPi / 4.0;

// Toward a fixed point: turn to face it, then drive at it, slowing as k
// times the distance (the rate eq. 4.105 lets rho's error decay at).
Command point_command(const geometry::Pose2& pose, geometry::Vec2 point, const LeaderFollowerParams& p) {
  const geometry::Vec2 d = point - pose.position;
  const double error = geometry::angle_diff(std::atan2(d.y, d.x), pose.theta);
  const double v = std::abs(error) > kPointTurnRad ? 0.0 : std::min(p.v_max, p.k * norm(d)) * std::cos(error);
  return {v, std::clamp(2.0 * error, -p.omega_max, p.omega_max)};
}

VelocityPotentialParams avoidance_params(VelocityPotentialParams vp, const LeaderFollowerParams& p) {
  // The follower's own limits and reach: the navigator it blends in sees
  // only what is nearer than avoid_radius, and brakes as the follower does.
  vp.v_max = p.v_max;
  vp.omega_max = p.omega_max;
  vp.obstacle_radius = p.avoid_radius;
  vp.brake_distance = p.stop_distance;
  // A reflex toward the slot, from this step's readings: the way there is
  // the formation's business, not a path of the follower's own.
  vp.variant = NavigatorVariant::thesis;
  return vp;
}
}  // namespace

FormationFollower::FormationFollower(const LeaderFollowerParams& p, const VelocityPotentialParams& avoidance)
    : p_(p), avoid_(avoidance_params(avoidance, p)) {}

std::optional<geometry::Vec2> FormationFollower::trail_target(const Observation& obs, geometry::Vec2 slot) {
  const std::span<const geometry::Vec2> trail = obs.formation->trail;
  if (!map_ || map_->empty() || trail.empty()) return std::nullopt;
  const geometry::Vec2 p = obs.pose.position;
  auto in_sight = [&](geometry::Vec2 to) { return clear_beyond(*map_, p, to, kSightSkipM, CellCost::lethal); };
  if (in_sight(slot)) return std::nullopt;
  // The trail's last rho_d is where the leader and the robots ahead are
  // now: not a place to head for.
  std::size_t end = trail.size();
  for (double back = 0.0; end > 1 && back < obs.formation->rho_d; --end)
    back += distance(trail[end - 1], trail[end - 2]);
  // Only forward from where it has come along the trail: a trail that
  // loops (the leader explored) would otherwise be gone round for ever.
  const std::size_t dropped = obs.formation->trail_dropped;
  const std::size_t from = trail_reached_ > dropped ? std::min(trail_reached_ - dropped, end) : 0;
  nearest_.clear();
  for (std::size_t k = from; k < end; ++k) {
    const double d2 = norm2(trail[k] - p);
    if (d2 <= kTrailSearchM * kTrailSearchM) nearest_.emplace_back(d2, k);
  }
  const std::size_t checks = std::min(nearest_.size(), kTrailChecks);
  std::partial_sort(nearest_.begin(), nearest_.begin() + static_cast<std::ptrdiff_t>(checks), nearest_.end());
  for (std::size_t c = 0; c < checks; ++c) {
    const std::size_t i = nearest_[c].second;
    if (!in_sight(trail[i])) continue;
    trail_reached_ = dropped + i;
    // From there along the way the leader took, as far ahead as is in sight.
    return farthest_in_sight(trail, i, end, kTrailLookaheadM, i, in_sight);
  }
  return std::nullopt;
}

Command FormationFollower::decide(const Observation& obs) {
  if (!obs.formation) return {};
  const FormationTarget& f = *obs.formation;
  const PolarState s = polar_state(obs.pose, f.reference_pose);
  // alpha_d is the bearing with both robots heading the same way; while
  // their headings differ (a turning leader) the slot is where the follower
  // sees the leader at alpha_d + (theta_L - theta_F), so the law holds the
  // slot in the leader's frame, not rotated with the follower's heading.
  const double alpha_d = p_.leader_frame ? wrap_angle(f.alpha_d + f.reference_pose.theta - obs.pose.theta) : f.alpha_d;
  const geometry::Vec2 slot = desired_position(f.reference_pose, f.rho_d, f.alpha_d);
  // With the leader at its goal the law of eq. 4.112 can stall: with rho
  // right and alpha off, the leader-frame law only turns on the spot (its
  // alpha error does not depend on the follower's heading), far from the
  // slot at a long rho. The slot stands still then, and is driven to as a
  // point, and held.
  if (f.leader_arrived && distance(obs.pose.position, slot) <= kInSlotM) return {};
  const Command track = f.leader_arrived ? point_command(obs.pose, slot, p_)
                        : p_.pd          ? pd_follower_command(s, f.rho_d, alpha_d, f.reference_v, p_)
                                         : follower_command(s, f.rho_d, alpha_d, f.reference_v, f.reference_omega, p_);
  if (p_.follow_trail) {
    if (!map_ && hit_within(obs.ranges, kMapHitRange)) {
      LocalMapParams mp;
      mp.lethal_radius_m = obs.radius_m;
      mp.max_hit_range_m = kMapHitRange;
      // Axis ends only: a follower's map serves its line of sight along
      // the trail, and beam edges marked at a narrow gap's jambs close
      // the gap to it (a V of five, a 0.96 m gap: the last follower stood
      // at the jamb's end).
      mp.edge_hit_range_m = 0.0;
      map_ = std::make_unique<LocalMap>(mp);
    }
    if (map_) map_->integrate(obs.pose, obs.ranges, obs.teammates);
  }
  // Out of sight of its slot, the follower heads along the leader's trail
  // (below): the tracking law would drive it at the wall between them.
  std::optional<geometry::Vec2> via;
  if (p_.follow_trail) via = trail_target(obs, slot);
  const geometry::Vec2 heading_for = via ? *via : slot;
  // The avoidance navigator heads there too, around what is near; it runs
  // every period, on the trail too, so its turn commitment follows the robot.
  to_slot_ = obs;
  to_slot_.formation.reset();
  to_slot_.goal = heading_for;
  const Command avoid = avoid_.decide(to_slot_);
  Command c;
  if (via) {
    // On the trail the point ahead is in sight over the map, on a way the
    // leader took: drive at it as at a point, the brake below keeping the
    // room. The reflex navigator's vortex there turns the robot toward a
    // wall it is beside, the brake turns it back, and at a jamb's end it
    // dithers between the two for ever.
    c = point_command(obs.pose, *via, p_);
  } else {
    const int k = nearest_obstacle(obs, p_.avoid_radius, geometry::deg_to_rad(avoid_.params().view_half_angle_deg));
    double beta = 0.0;
    if (k >= 0) {
      const double d = obs.ranges[static_cast<std::size_t>(k)].range_m;
      beta = std::clamp((p_.avoid_radius - d) / std::max(p_.avoid_radius - p_.avoid_full, 1e-9), 0.0, 1.0);
    }
    c = {(1.0 - beta) * track.v + beta * avoid.v, (1.0 - beta) * track.omega + beta * avoid.omega};
  }
  // Brake for what is in the way: a hit inside the lane the footprint
  // sweeps ahead (or behind), plus stop_distance, leaves that much room.
  const double lane = obs.radius_m + p_.stop_distance;
  double ahead = std::numeric_limits<double>::infinity();
  double behind = ahead;
  // The least room ahead (x >= 0) or behind, never below zero, and the
  // side (+1 left, -1 right) of the point that leaves it.
  int ahead_side = 0;
  int behind_side = 0;
  auto keep_room = [&](double x, double room, double y) {
    double& least = x >= 0.0 ? ahead : behind;
    if (std::max(room, 0.0) < least) {
      least = std::max(room, 0.0);
      (x >= 0.0 ? ahead_side : behind_side) = y >= 0.0 ? 1 : -1;
    }
  };
  // A point in the robot's frame: inside the lane its room is exact. Outside
  // it but within kSlantRad of the lane's axis it is one sample of something
  // that may cross the lane between the rays (a wall met at a slant), so its
  // own distance is kept as room; a point more abeam (a wall alongside) is
  // not in the way.
  auto brake_for = [&](geometry::Vec2 h) {
    if (std::abs(h.y) < lane) {
      keep_room(h.x, std::abs(h.x) - std::sqrt(lane * lane - h.y * h.y), h.y);
    } else if (std::atan2(std::abs(h.y), std::abs(h.x)) < kSlantRad) {
      keep_room(h.x, norm(h) - lane, h.y);
    }
  };
  // Hits of earlier periods, in the world frame: an obstacle that has
  // passed into a blind sector between the sensors stays in the lane.
  // Points left farther behind than kMemoryReach are dropped too: the
  // robot cannot reach them within a braking horizon, and static ones are
  // seen again on the way back.
  std::erase_if(memory_, [&](const Remembered& m) {
    return m.time_s < obs.time_s - p_.hit_memory - 1e-9 || m.time_s >= obs.time_s ||
           norm2(m.point - obs.pose.position) > kMemoryReach * kMemoryReach;
  });
  for (const Remembered& m : memory_) {
    // One under the robot's own footprint is stale (it has moved there).
    const geometry::Vec2 h = rotate(m.point - obs.pose.position, -obs.pose.theta);
    if (norm2(h) > obs.radius_m * obs.radius_m) brake_for(h);
  }
  for (const RangeObservation& r : obs.ranges) {
    if (!r.hit) continue;
    // A reading at the sensor's minimum may be of something nearer still
    // (the X80's infrared reads 0.1 m for anything closer): brake as if
    // it were at the sensor.
    const bool at_minimum = at_floor(r);
    const geometry::Vec2 h = r.mount + r.range_m * geometry::unit(r.bearing_rad);
    brake_for(at_minimum ? r.mount : h);
    // Teammates move, so a reading they explain is not remembered; nor is
    // one at the minimum, which says only that something is near.
    if (p_.hit_memory > 0.0 && !at_minimum && !on_teammate(obs, r)) {
      memory_.push_back({obs.pose.position + rotate(h, obs.pose.theta), obs.time_s});
    }
  }
  // Teammates' footprints, from their communicated poses: seen or not
  // by the sensors (which have blind sectors), they are in the lane or not.
  for (const geometry::Circle& m : obs.teammates) {
    const geometry::Vec2 h = rotate(m.center - obs.pose.position, -obs.pose.theta);
    const double reach = lane + m.radius;
    if (std::abs(h.y) >= reach) continue;
    keep_room(h.x, std::abs(h.x) - std::sqrt(reach * reach - h.y * h.y), h.y);
  }
  const double v_law = c.v;
  c.v = std::clamp(c.v, -behind / p_.brake_time, ahead / p_.brake_time);
  // Blocked while the reference is behind (backing toward it, as eq.
  // 4.112 does for a follower facing away): turn on the spot toward it
  // instead, the discontinuous move Brockett's theorem calls for.
  // Blocked: turn on the spot (the discontinuous move Brockett's theorem
  // calls for). Not facing the slot, turn to face it; facing it, turn away
  // from what blocks the way, until the lane is clear. Either turn keeps
  // its direction while it lasts, or the readings' sweep would flip it
  // every period.
  const geometry::Vec2 to_slot = *to_slot_.goal - obs.pose.position;
  const double facing = geometry::angle_diff(std::atan2(to_slot.y, to_slot.x), obs.pose.theta);
  const bool blocked = std::abs(c.v) < 0.5 * std::abs(v_law);
  if (!blocked || (!turning_away_ && std::abs(facing) < kFacedRad)) blocked_turn_ = 0;
  if (blocked_turn_ == 0 && blocked) {
    turning_away_ = std::abs(facing) <= kFacingRad;
    const int side = v_law >= 0.0 ? ahead_side : behind_side;
    blocked_turn_ = !turning_away_ ? (facing >= 0.0 ? 1 : -1) : (side > 0 ? -1 : 1);
  }
  if (blocked_turn_ != 0) {
    c.v = 0.0;
    c.omega = blocked_turn_ * p_.omega_max;
  }
  return c;
}

}  // namespace formation::control

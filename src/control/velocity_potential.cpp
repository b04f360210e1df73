#include "formation/control/velocity_potential.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "formation/geometry/angle.hpp"

namespace formation::control {

using geometry::angle_diff;
using geometry::kPi;
using geometry::unit;
using geometry::Vec2;

namespace {
// Beyond this heading error a turn keeps its direction [rad] ...
constexpr double kCommitTurnRad = kPi / 2.0;
// Readings this far off the nose count as "ahead" for braking [rad].
constexpr double kAheadHalfAngleRad = 50.0 * kPi / 180.0;
// ... until the error is below this [rad].
constexpr double kReleaseTurnRad = kPi / 4.0;
}  // namespace

namespace {
// The range of the nearest hit among both sets of readings from a sensor
// within kAheadHalfAngleRad of the nose (infinity: none), for braking.
double nearest_ahead(std::span<const RangeObservation> a, std::span<const RangeObservation> b) {
  double ahead = std::numeric_limits<double>::infinity();
  for (const auto set : {a, b}) {
    for (const RangeObservation& r : set) {
      if (r.hit && std::abs(geometry::wrap_angle(r.bearing_rad)) <= kAheadHalfAngleRad)
        ahead = std::min(ahead, r.range_m);
    }
  }
  return ahead;
}

// The index of the nearest reading among `ranges` that counts as an
// obstacle and is nearer than best_range (which it lowers), or -1.
int nearest_in(std::span<const RangeObservation> ranges, double view_half_angle_rad, double& best_range) {
  int best = -1;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const RangeObservation& r = ranges[i];
    if (!r.hit || std::abs(geometry::wrap_angle(r.bearing_rad)) > view_half_angle_rad + 1e-9) continue;
    // The nearest, not the last one under the limit (a fault of appendix L).
    if (r.range_m < best_range) {
      best_range = r.range_m;
      best = static_cast<int>(i);
    }
  }
  return best;
}
}  // namespace

int nearest_obstacle(const Observation& obs, double max_range_m, double view_half_angle_rad) {
  double best_range = max_range_m;
  return nearest_in(obs.ranges, view_half_angle_rad, best_range);
}

Command VelocityPotential::decide(const Observation& obs, std::span<const RangeObservation> extra) {
  if (!obs.goal) return {};
  return p_.variant == NavigatorVariant::thesis ? decide_thesis(obs, extra) : decide_with_memory(obs, extra);
}

Command VelocityPotential::decide_thesis(const Observation& obs, std::span<const RangeObservation> extra) {
  const Vec2 to_goal = *obs.goal - obs.pose.position;
  const double theta = obs.pose.theta;
  const double rho_g = norm(to_goal);                       // eq. 4.53
  const double theta_a = std::atan2(to_goal.y, to_goal.x);  // eq. 4.54
  const double f_g = std::exp(-rho_g / p_.goal_radius);     // eq. 4.56
  const Vec2 u_a = p_.v_max * unit(theta_a);                // eq. 4.57-4.58
  const Vec2 v_a = p_.k_a * (1.0 - f_g) * u_a;              // eq. 4.59

  Vec2 resultant = v_a;
  double turn_gain = p_.k_a * (1.0 - f_g);  // eq. 4.60
  // The nearest obstacle among the sensed readings, then the extra ones.
  double nearest_range = p_.obstacle_radius;
  const int k_sensed = nearest_in(obs.ranges, view_half_angle_rad_, nearest_range);
  const int k_extra = nearest_in(extra, view_half_angle_rad_, nearest_range);
  const RangeObservation* nearest = k_extra >= 0    ? &extra[static_cast<std::size_t>(k_extra)]
                                    : k_sensed >= 0 ? &obs.ranges[static_cast<std::size_t>(k_sensed)]
                                                    : nullptr;
  if (!nearest) {
    side_ = 0;
  } else {
    // Eq. 4.64 leaves the tangent's sign open. Each reading's vortex turns
    // so that its tangent points ahead of the robot: an obstacle on the left
    // keeps it on the robot's left (the robot circles it counter-clockwise), one
    // on the right on its right (clockwise). One dead
    // ahead gives no side of its own: keep the side chosen before
    // (hold_side), or at first sight turn toward the goal's side.
    const double b_near = geometry::wrap_angle(nearest->bearing_rad);
    const bool frontal = std::abs(b_near) <= front_half_angle_rad_;
    if (!frontal || side_ == 0 || !p_.hold_side) {
      if (b_near != 0.0 && !(frontal && p_.hold_side)) {
        side_ = b_near > 0.0 ? 1 : -1;
      } else {
        side_ = angle_diff(theta_a, theta) < 0.0 ? 1 : -1;
      }
    }
    // Appendix G's MATLAB code drops the attraction while an obstacle is in
    // view, so the robot follows the vortex alone until it is clear.
    if (p_.ignore_goal_near_obstacle) resultant = {};
    // Potential flows superpose: with sum_readings every reading in range
    // adds its spiral vortex; otherwise only the nearest does (the thesis).
    auto add_vortex = [&](const RangeObservation& r) {
      if (!p_.sum_readings && &r != nearest) return;
      const double b = geometry::wrap_angle(r.bearing_rad);
      if (!r.hit || r.range_m >= p_.obstacle_radius || std::abs(b) > view_half_angle_rad_ + 1e-9) return;
      // A reading of 0 would make 1/rho infinite; sensors' floors are far above this.
      const double rho_o = std::max(r.range_m, 1e-3);
      const double theta_o = theta + b;                          // bearing from the sensor's mounting
      const double f_o = std::exp(-rho_o / p_.obstacle_radius);  // eq. 4.62
      const double mag = 1.0 / rho_o;                            // eq. 4.61
      const double theta_n = theta_o - kPi;                      // eq. 4.63
      const int side = std::abs(b) <= front_half_angle_rad_ ? side_ : (b > 0.0 ? 1 : -1);
      const double theta_t = theta_n + side * kPi / 2.0;  // eq. 4.64
      const Vec2 u_n = mag * unit(theta_n);               // eq. 4.65
      const Vec2 u_t = mag * unit(theta_t);               // eq. 4.66
      resultant += f_o * (p_.k_n * u_n + p_.k_t * u_t);   // eq. 4.69-4.70 (without 4.70's stray '=')
    };
    for (const RangeObservation& r : obs.ranges) add_vortex(r);
    for (const RangeObservation& r : extra) add_vortex(r);
    const double rho_near = std::max(nearest->range_m, 1e-3);
    turn_gain = p_.k_o * std::exp(-rho_near / p_.obstacle_radius);  // eq. 4.71, with the obstacle relation
  }
  Command c = steer(obs, resultant, turn_gain);
  // Never drive faster than lets it stop short of what is ahead.
  if (p_.brake_distance > 0.0) {
    const double ahead = nearest_ahead(obs.ranges, extra);
    c.v = std::min(c.v, std::max(0.0, ahead - p_.brake_distance) / p_.turn_time);
  }
  return c;
}

Command VelocityPotential::steer(const Observation& obs, Vec2 resultant, double turn_gain) {
  const double theta = obs.pose.theta;
  const double desired = std::atan2(resultant.y, resultant.x);  // eq. 4.54 / 4.67, atan2 for every quadrant
  double heading_error = angle_diff(desired, theta);            // eq. 4.55 / 4.68, wrapped
  // A heading more than a quarter turn away is turned to on the spot, and
  // the turn keeps its direction until the heading error is below an
  // eighth of a turn: the readings change as the sensors turn with the
  // robot, and re-choosing the shorter way every step makes it dither.
  if (committed_turn_ != 0 && std::abs(heading_error) < kReleaseTurnRad) committed_turn_ = 0;
  if (committed_turn_ == 0 && std::abs(heading_error) > kCommitTurnRad) committed_turn_ = heading_error > 0.0 ? 1 : -1;
  if (committed_turn_ != 0) heading_error = committed_turn_ * std::abs(heading_error);
  double v = std::min(norm(resultant), p_.v_max);
  // Speed and heading error: (1 + cos)/2 keeps the robot rolling while it
  // turns (it sweeps its sensors, as the fluid particle it imitates would)
  // and stops it only for a heading straight behind.
  if (p_.align_speed) v *= 0.5 * (1.0 + std::cos(heading_error));
  const double omega = std::clamp(turn_gain * heading_error / p_.turn_time, -p_.omega_max, p_.omega_max);
  return {v, omega};
}

namespace {
// The path is searched within the map's extent and the robot and goal
// grown by this [m] (room to go round what was sensed near either).
constexpr double kPlanMargin = 3.0;
// The most cells a search covers (a box 50 m square at 0.05 m cells), and
// how far from the robot it looks [m]: a goal farther than that is headed
// for from where the cheapest way leaves the box, so a robot in a large
// world still plans (round what it sensed near it) instead of finding its
// box over budget and forgetting its map.
constexpr std::size_t kMaxPlanCells = 1'000'000;
constexpr double kPlanWindowM = 24.0;
// The path ahead checked every step for what was sensed on it since it was
// planned [m], and the points searched for the robot's place on it.
constexpr double kCheckAheadM = 3.0;
constexpr std::size_t kPlaceSearch = 80;
// A carrot's line of sight ignores the cells this near the robot [m]: the
// robot may be nearer a wall than the path's margin, and the line from it
// must still count as free.
constexpr double kSightSkipM = 0.3;
// A remembered point within this of a beam's edge counts as in the beam [rad].
constexpr double kBeamSlackRad = 2.0 * kPi / 180.0;
// Readings nearer than this push the robot off whatever the target's
// direction [m].
constexpr double kCloseM = 0.2;
// A reading that ends this near a teammate's footprint is of that teammate [m].
constexpr double kTeammateSlackM = 0.1;
// Held below this speed [m/s] by the cone brake for this long [s], the
// robot brakes only for what is in its own way, and creeps through it at
// no more than kCreepMps [m/s]: a passage barely wider than the robot has
// what the beams do not see at its sides. Stopped by either brake for
// kHeldS while it means to move, it turns in place toward the target.
constexpr double kMovingMps = 0.01;
constexpr double kHeldS = 2.0;
constexpr double kCreepMps = 0.05;
// An obstacle farther than this from the straight way to the goal (beyond
// the footprint) is not in that way [m].
constexpr double kWayClearM = 0.1;
// Meaning to move for this long [s] without getting farther than
// kHeadwayM [m] from where it was, the robot marks the way toward its
// target blocked and plans anew.
constexpr double kStuckS = 10.0;
constexpr double kHeadwayM = 0.15;
}  // namespace

Vec2 VelocityPotential::carrot(const Observation& obs) {
  const Vec2 p = obs.pose.position;
  const Vec2 goal = *obs.goal;
  auto in_sight = [&](Vec2 to) {
    return clear_beyond(memory_->map, p, to, kSightSkipM, CellCost::inflated) &&
           memory_->map.segment_below(p, to, CellCost::lethal);
  };
  if (!memory_) return goal;
  // With plan_after_s, the field alone heads for the goal while the robot
  // makes headway; a path is planned from a stall on, and kept until the
  // goal is in sight.
  if (!planning_ && no_progress_s_ < p_.plan_after_s) return goal;
  if (memory_->map.empty() || in_sight(goal)) {
    memory_->path.clear();
    planning_ = false;
    return goal;
  }
  planning_ = true;
  bool replan = memory_->path.empty() || obs.time_s - memory_->planned_at_s >= p_.replan_period - 1e-9;
  if (!replan) {
    // Where the robot is along the path, then whether what was sensed since
    // it was planned lies on the way ahead.
    const std::size_t end = std::min(memory_->path.size(), memory_->path_index + kPlaceSearch);
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = memory_->path_index; k < end; ++k) {
      const double d = norm2(memory_->path[k] - p);
      if (d < best) {
        best = d;
        memory_->path_index = k;
      }
    }
    double along = 0.0;
    for (std::size_t k = memory_->path_index + 1; k < memory_->path.size() && along < kCheckAheadM; ++k) {
      along += distance(memory_->path[k - 1], memory_->path[k]);
      if (memory_->map.costs_at_least(memory_->map.cell_of(memory_->path[k]), CellCost::lethal)) {
        replan = true;
        break;
      }
    }
  }
  if (replan) {
    auto planned = plan_path(memory_->map, p, goal, kPlanMargin, kMaxPlanCells, kPlanWindowM);
    if (!planned) {
      // Nothing passable in what is remembered (a gap the beams' spread
      // closed, a robot that stood in it): forget, and sense afresh.
      memory_->map.clear();
      memory_->path.clear();
      return goal;
    }
    memory_->path = std::move(*planned);
    memory_->path_index = 0;
    memory_->planned_at_s = obs.time_s;
  }
  // The farthest point within the lookahead that the robot can head for
  // straight, looked for from the far end back; at least the next one.
  const std::vector<Vec2>& path = memory_->path;
  const std::size_t next = std::min(memory_->path_index + 1, path.size() - 1);
  return farthest_in_sight(path, memory_->path_index, path.size(), p_.lookahead, next, in_sight);
}

namespace {
// Whether reading r ends on the footprint of a teammate it is told of.
bool on_teammate(const Observation& obs, const RangeObservation& r) {
  if (!r.hit || obs.teammates.empty()) return false;
  const Vec2 end = obs.pose.position + rotate(r.mount + r.range_m * unit(r.bearing_rad), obs.pose.theta);
  return std::any_of(obs.teammates.begin(), obs.teammates.end(),
                     [&](const geometry::Circle& t) { return distance(end, t.center) <= t.radius + kTeammateSlackM; });
}
}  // namespace

std::span<const RangeObservation> VelocityPotential::remembered_readings(const Observation& obs, double reach) {
  std::size_t n = 0;
  if (!memory_ || memory_->map.empty()) return {};
  // The nearest remembered point in each sector around the robot, as a
  // reading from its rim, where no beam of this step looks (what a beam
  // sees, it reads now, and a cell it passes through it has cleared).
  std::array<double, kMemorySectors> best;
  best.fill(std::numeric_limits<double>::infinity());
  std::array<double, kMemorySectors> bearing{};
  const double r = obs.radius_m;
  memory_->map.visit_occupied(obs.pose.position, r + reach, [&](Vec2 q) {
    const Vec2 local = obs.pose.to_local(q);
    const double d = norm(local);
    const double b = std::atan2(local.y, local.x);
    for (const RangeObservation& beam : obs.ranges) {
      if (std::abs(angle_diff(b, beam.bearing_rad)) <= 0.5 * beam.fov_rad + kBeamSlackRad) return;
    }
    const auto k =
        static_cast<std::size_t>(std::clamp((b + kPi) / (2.0 * kPi) * kMemorySectors, 0.0, kMemorySectors - 1.0));
    if (d < best[k]) {
      best[k] = d;
      bearing[k] = b;
    }
  });
  for (std::size_t k = 0; k < kMemorySectors; ++k) {
    if (!std::isfinite(best[k])) continue;
    RangeObservation& m = memory_->remembered[n++];
    m.bearing_rad = bearing[k];
    m.mount = r * unit(bearing[k]);
    // A cell's centre lies up to half its diagonal from what was sensed.
    m.range_m = std::max(0.0, best[k] - r - 0.5 * std::sqrt(2.0) * p_.map_cell);
    m.max_range_m = reach;
    m.hit = true;
  }
  return {memory_->remembered.data(), n};
}

Command VelocityPotential::decide_with_memory(const Observation& obs, std::span<const RangeObservation> extra) {
  // Headway toward the goal, for plan_after_s: the nearest the robot has
  // come to it, and how long since it last came kHeadwayM nearer. A goal
  // that has moved is a new one.
  if (p_.plan_after_s > 0.0) {
    const double to_goal_m = distance(*obs.goal, obs.pose.position);
    if (distance(*obs.goal, progress_goal_) > kHeadwayM) {
      progress_goal_ = *obs.goal;
      progress_m_ = std::numeric_limits<double>::infinity();
    }
    if (to_goal_m < progress_m_ - kHeadwayM) {
      progress_m_ = to_goal_m;
      no_progress_s_ = 0.0;
    } else {
      no_progress_s_ += obs.dt_s;
    }
  }
  // What is sensed now goes into the map before deciding. The map is made
  // at the first obstacle within reach, so a robot in the open keeps none.
  if (!memory_ && hit_within(obs.ranges, p_.map_hit_range)) {
    LocalMapParams mp;
    mp.cell_m = p_.map_cell;
    mp.lethal_radius_m = obs.radius_m;
    mp.inflation_m = p_.map_margin;
    mp.max_hit_range_m = p_.map_hit_range;
    // Among neighbours it cannot tell from the terrain, each echo's edges
    // would mark phantom robots that linger where they passed.
    if (sensed_neighbours_) mp.edge_hit_range_m = 0.0;
    memory_ = std::make_unique<Memory>(Memory{LocalMap(mp), {}, 0, -1e300, {}});
  }
  if (memory_) memory_->map.integrate(obs.pose, obs.ranges, obs.teammates);
  const Vec2 target = carrot(obs);

  const Vec2 p = obs.pose.position;
  const double theta = obs.pose.theta;
  const Vec2 to_target = target - p;
  const bool to_goal = target == *obs.goal;
  const double rho_g = distance(*obs.goal, p);                       // eq. 4.53, to the goal itself
  const double theta_a = std::atan2(to_target.y, to_target.x);       // eq. 4.54, toward the target
  const double f_g = std::exp(-rho_g / p_.goal_radius);              // eq. 4.56
  Vec2 resultant = p_.k_a * (1.0 - f_g) * p_.v_max * unit(theta_a);  // eq. 4.57-4.59
  double turn_gain = p_.k_a * (1.0 - f_g);                           // eq. 4.60

  // Every reading in range adds its source and vortex (potential flows
  // superpose). A sensed obstacle's vortex turns the way the target lies,
  // so the robot goes round it on the side its path takes; a neighbour's
  // turns as in the thesis (by the side it is on), which lets two robots
  // pass each other. The terms reach only path_obstacle_radius: the path
  // keeps the robot clear of the rest, and near a wall the vortex no
  // longer outweighs the attraction from a metre off.
  const double reach = p_.path_obstacle_radius;
  double nearest = reach;
  auto add_vortex = [&](const RangeObservation& r, Sensed what) {
    const double b = geometry::wrap_angle(r.bearing_rad);
    if (!r.hit || r.range_m >= reach || std::abs(b) > view_half_angle_rad_ + 1e-9) return;
    const double rho_o = std::max(r.range_m, 1e-3);
    const double theta_o = theta + b;
    const double f_o = std::exp(-rho_o / reach);  // eq. 4.62
    const double mag = 1.0 / rho_o;               // eq. 4.61
    const double theta_n = theta_o - kPi;         // eq. 4.63
    int side = b > 0.0 ? 1 : -1;
    if (what != Sensed::neighbour) {
      // The tangent nearer the target's direction (eq. 4.64's open sign).
      const double ahead = std::cos(theta_n + kPi / 2.0 - theta_a);
      side = ahead > 1e-6 ? 1 : ahead < -1e-6 ? -1 : (side_ != 0 ? side_ : side);
      side_ = side;
    }
    // Each sensed obstacle's term is weighted by how much the flow toward
    // the target runs into it: a wall alongside the way is already a
    // streamline of that flow and needs no correction, and one behind must
    // not keep the robot off a goal beside it. Nearer than kCloseM every
    // obstacle counts in full: the path's margin was lost.
    // What may be a robot (with neighbours sensed, not told of) counts in
    // full too: it may be coming. Heading for the goal itself, though,
    // what lies beyond it or off the straight way to it is not run into,
    // whatever it is: a goal beside a wall is reached, not circled at the
    // wall's arm's length.
    double weight = 1.0;
    if (what == Sensed::obstacle || (what == Sensed::unknown && to_goal)) {
      double into = std::max(0.0, std::cos(theta_o - theta_a));
      if (to_goal) {
        const Vec2 q = p + rotate(r.mount + r.range_m * unit(r.bearing_rad), theta);
        const Vec2 u = unit(theta_a);
        if (dot(q - p, u) > rho_g || std::abs(cross(u, q - p)) >= obs.radius_m + kWayClearM) into = 0.0;
      }
      weight = std::max({0.0, into, 1.0 - rho_o / kCloseM});
    }
    const Vec2 u_n = mag * unit(theta_n);                       // eq. 4.65
    const Vec2 u_t = mag * unit(theta_n + side * kPi / 2.0);    // eq. 4.64, 4.66
    resultant += weight * f_o * (p_.k_n * u_n + p_.k_t * u_t);  // eq. 4.69
    nearest = std::min(nearest, rho_o);
  };
  for (const RangeObservation& r : obs.ranges) {
    add_vortex(r, on_teammate(obs, r) ? Sensed::neighbour : sensed_neighbours_ ? Sensed::unknown : Sensed::obstacle);
  }
  for (const RangeObservation& r : extra) add_vortex(r, Sensed::neighbour);
  for (const RangeObservation& r : remembered_readings(obs, reach))
    add_vortex(r, sensed_neighbours_ ? Sensed::unknown : Sensed::obstacle);
  if (nearest < reach) turn_gain = std::max(turn_gain, p_.k_o * std::exp(-nearest / reach));  // eq. 4.71
  Command c = steer(obs, resultant, turn_gain);
  if (c.v <= 0.0 || p_.brake_distance <= 0.0) return c;
  // Brake, as the thesis variant does, for the nearest reading within
  // kAheadHalfAngleRad of the nose: what comes from the side (a neighbour)
  // is slowed for before it is in the way. Where that holds the robot
  // still for kHeldS while its own footprint's way is clear (a passage
  // barely wider than the robot), brake only for what is in that way:
  // live readings, and what the map holds there (obstacles in the beams'
  // blind sectors, seen before).
  const double in_cone = nearest_ahead(obs.ranges, extra);
  double ahead = std::numeric_limits<double>::infinity();
  // How far a disc of radius `half_width` about the robot's centre goes
  // straight ahead before it touches a point (robot frame).
  auto note_hit = [&](Vec2 local, double half_width) {
    const double y = std::abs(local.y);
    if (local.x <= 0.0 || y >= half_width) return;
    ahead = std::min(ahead, std::max(0.0, local.x - std::sqrt(half_width * half_width - y * y)));
  };
  // A reading at its sensor's floor may be of something up to the mounting.
  auto note_reading = [&](const RangeObservation& r) {
    if (r.hit) note_hit(at_floor(r) ? r.mount : r.mount + r.range_m * unit(r.bearing_rad), obs.radius_m);
  };
  for (const RangeObservation& r : obs.ranges) note_reading(r);
  for (const RangeObservation& r : extra) note_reading(r);
  if (memory_ && !memory_->map.empty()) {
    // A cell's centre may lie up to half a cell off what was sensed: the
    // map's corridor is narrower by that, so a passage that fits the
    // footprint is not braked shut by its walls' cells.
    const double map_half_width = obs.radius_m - 0.5 * p_.map_cell;
    const double look = obs.radius_m + c.v * p_.turn_time + p_.brake_distance;
    for (double s = 0.0; s <= look + 1e-9; s += p_.map_cell) {
      const Vec2 at = p + s * unit(theta);
      if (const auto q = memory_->map.nearest_occupied(at, obs.radius_m))
        note_hit(obs.pose.to_local(*q), map_half_width);
    }
  }
  auto cap = [&](double range) { return std::max(0.0, range - p_.brake_distance) / p_.turn_time; };
  const double by_cone = cap(std::min(in_cone, ahead));
  const double by_way = cap(ahead);
  if (by_cone >= kMovingMps || by_way < kMovingMps) {
    held_s_ = 0.0;
  } else {
    held_s_ += obs.dt_s;
  }
  const double meant = c.v;
  c.v = std::min(c.v, held_s_ > kHeldS ? std::min(by_way, kCreepMps) : by_cone);
  // Stopped where the readings' vortices balance to a heading into what is
  // ahead, the robot would stand dithering for ever; the target is on a
  // path planned round what was sensed, so facing it faces the way out.
  stopped_s_ = meant >= kMovingMps && c.v < kMovingMps ? stopped_s_ + obs.dt_s : 0.0;
  if (stopped_s_ > kHeldS)
    c.omega = std::clamp(2.0 * angle_diff(theta_a, theta) / p_.turn_time, -p_.omega_max, p_.omega_max);
  // Meaning to move and held in one place (a passage the beams saw open
  // that the footprint cannot pass, a wedge it stalls in), the robot has
  // learned what its beams could not tell it: the way toward the target is
  // shut. It remembers that for good and plans round it.
  if (distance(p, anchor_) > kHeadwayM) {
    anchor_ = p;
    stuck_s_ = 0.0;
  } else if (memory_ && meant >= kMovingMps) {
    stuck_s_ += obs.dt_s;
    if (stuck_s_ > kStuckS) {
      memory_->map.mark_blocked(p + (obs.radius_m + p_.brake_distance) * unit(theta_a));
      memory_->path.clear();
      stuck_s_ = 0.0;
    }
  }
  return c;
}

}  // namespace formation::control

#include "formation/formation/team.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace formation::formation {

using geometry::Pose2;
using geometry::Vec2;

std::string_view to_string(ShapeKind k) {
  switch (k) {
    case ShapeKind::platoon:
      return "platoon";
    case ShapeKind::v:
      return "v";
    case ShapeKind::custom:
      return "custom";
  }
  return "custom";
}

std::optional<double> Corridor::width() const {
  if (left_m && right_m) return *left_m + *right_m;
  if (left_m) return 2.0 * *left_m;
  if (right_m) return 2.0 * *right_m;
  return std::nullopt;
}

Corridor measure_corridor(std::span<const Vec2> hits, double ahead_m, double behind_m, double side_m) {
  Corridor c;
  for (const Vec2& h : hits) {
    if (h.x < -behind_m || h.x > ahead_m || std::abs(h.y) > side_m) continue;
    // Measured across the leader's own heading, not along a world axis
    // (the thesis' passage width was a difference of world y).
    if (h.y >= 0.0) {
      c.left_m = c.left_m ? std::min(*c.left_m, h.y) : h.y;
    } else {
      c.right_m = c.right_m ? std::min(*c.right_m, -h.y) : -h.y;
    }
  }
  return c;
}

namespace {
// A trail gains a point each time its robot has moved this far [m].
constexpr double kTrailStep = 0.02;
// The leader's hits are remembered one a cell this wide [m], at most
// kSeenKept of them.
constexpr double kSeenCell = 0.05;
constexpr std::size_t kSeenKept = 200'000;

std::uint64_t seen_key(Vec2 q) {
  const auto cx = static_cast<std::int64_t>(std::floor(q.x / kSeenCell));
  const auto cy = static_cast<std::int64_t>(std::floor(q.y / kSeenCell));
  return (static_cast<std::uint64_t>(cx) << 32) ^ static_cast<std::uint32_t>(cy);
}

// A follower's slot in the leader's frame when every robot heads the same
// way: rho back along alpha (the inverse of the polar state).
Vec2 offset(const Slot& s) { return {-s.rho_d_m * std::cos(s.alpha_d_rad), -s.rho_d_m * std::sin(s.alpha_d_rad)}; }
}  // namespace

Team::Team(const FormationParams& p, std::size_t leader, std::vector<std::size_t> followers,
           std::span<const Pose2> poses)
    : p_(p),
      leader_(leader),
      followers_(std::move(followers)),
      rank_(poses.size(), 0),
      poses_(poses.begin(), poses.end()),
      trails_(poses.size()) {
  assert(leader_ < poses.size());
  assert(p_.shape != ShapeKind::custom || p_.custom.size() >= followers_.size());
  const std::size_t n = followers_.size();
  // The nominal slots' places in the leader's frame, chained for custom
  // slots kept from the predecessor.
  std::vector<Slot> slots;
  if (p_.shape == ShapeKind::platoon) slots = platoon_slots(n, p_.spacing_m);
  if (p_.shape == ShapeKind::v) slots = v_slots(n, p_.spacing_m, p_.angle_rad);
  if (p_.shape == ShapeKind::custom) {
    Vec2 at{};
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 o = offset(p_.custom[i]);
      at = p_.reference == Reference::predecessor ? at + o : o;
      custom_half_width_m_ = std::max(custom_half_width_m_, std::abs(at.y));
      slots.push_back({norm(at), std::atan2(-at.y, -at.x)});
    }
  }
  std::vector<Vec2> starts;
  for (std::size_t id : followers_) starts.push_back(poses[id].position);
  const std::vector<std::size_t> slot_of = assign_slots(poses[leader_], starts, slots);
  robot_of_rank_.assign(n + 1, leader_);
  for (std::size_t f = 0; f < n; ++f) {
    rank_[followers_[f]] = slot_of[f] + 1;
    robot_of_rank_[slot_of[f] + 1] = followers_[f];
  }
  shape_ = nominal();
  trails_[leader_].push_back(poses[leader_].position);
  leader_path_.push_back(poses[leader_].position);
  for (std::size_t id : followers_) trails_[id].push_back(poses[id].position);
}

void Team::record(std::span<const Pose2> poses) {
  assert(poses.size() == poses_.size());
  std::copy(poses.begin(), poses.end(), poses_.begin());
  // Enough of each trail for a spacing and then some; older points go.
  const auto keep = static_cast<std::size_t>(std::ceil(2.0 * p_.spacing_m / kTrailStep)) + 2;
  for (std::size_t id = 0; id < trails_.size(); ++id) {
    std::vector<Vec2>& t = trails_[id];
    if (t.empty() || distance(t.back(), poses[id].position) < kTrailStep) continue;
    t.push_back(poses[id].position);
    if (t.size() > keep) t.erase(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(t.size() - keep));
  }
  if (distance(leader_path_.back(), poses[leader_].position) >= kPathStep) {
    leader_path_.push_back(poses[leader_].position);
    // Dropped a tenth at a time, so the copy is rare.
    if (leader_path_.size() > kPathKept + kPathKept / 10) {
      leader_path_dropped_ += leader_path_.size() - kPathKept;
      leader_path_.erase(leader_path_.begin(), leader_path_.end() - static_cast<std::ptrdiff_t>(kPathKept));
    }
  }
}

void Team::rerank_from_front(std::span<const Pose2> poses) {
  assert(poses.size() == rank_.size());
  if (shape_.kind == ShapeKind::custom) return;
  const Vec2 at = poses[leader_].position;
  // In a V, ranks r and r + 1 share a row when r is odd: no trade there.
  const bool v = shape_.kind == ShapeKind::v;
  for (std::size_t r = v ? 2 : 1; r + 1 <= followers_.size(); r += v ? 2 : 1) {
    const std::size_t ahead = robot_of_rank_[r];
    const std::size_t behind = robot_of_rank_[r + 1];
    if (distance(poses[behind].position, at) + kRerankMarginM < distance(poses[ahead].position, at)) {
      std::swap(robot_of_rank_[r], robot_of_rank_[r + 1]);
      rank_[ahead] = r + 1;
      rank_[behind] = r;
    }
  }
}

ShapeState Team::nominal() const { return {p_.shape, p_.shape == ShapeKind::v ? p_.angle_rad : 0.0}; }

ShapeState Team::fit(std::optional<double> width) const {
  if (!width) return nominal();
  switch (p_.shape) {
    case ShapeKind::platoon:
      return nominal();
    case ShapeKind::v: {
      const auto a = v_angle_for_width(*width, followers_.size() + 1, p_.spacing_m, p_.angle_rad, p_.min_angle_rad);
      return a ? ShapeState{ShapeKind::v, *a} : ShapeState{ShapeKind::platoon, 0.0};
    }
    case ShapeKind::custom:
      // The V rule's margin: a quarter of the corridor per side of the shape.
      return *width >= 4.0 * custom_half_width_m_ ? nominal() : ShapeState{ShapeKind::platoon, 0.0};
  }
  return nominal();
}

void Team::remember(std::span<const geometry::Circle> leader_hits) {
  for (const geometry::Circle& h : leader_hits) {
    const auto [it, added] = seen_at_.try_emplace(seen_key(h.center), seen_.size());
    if (added) {
      seen_.push_back(h);
    } else if (h.radius < seen_[it->second].radius) {
      seen_[it->second] = h;  // the nearer reading places it better
    }
  }
  // A long run forgets its oldest half.
  if (seen_.size() > kSeenKept) {
    seen_.erase(seen_.begin(), seen_.begin() + static_cast<std::ptrdiff_t>(seen_.size() / 2));
    seen_at_.clear();
    for (std::size_t k = 0; k < seen_.size(); ++k) seen_at_.emplace(seen_key(seen_[k].center), k);
  }
}

bool Team::narrower(const ShapeState& a, const ShapeState& b) {
  auto extent = [](const ShapeState& s) {
    if (s.kind == ShapeKind::platoon) return 0.0;
    if (s.kind == ShapeKind::v) return s.angle_rad;
    return std::numeric_limits<double>::infinity();
  };
  return extent(a) < extent(b);
}

void Team::update(double time_s, double leader_travel_m, std::span<const Vec2> leader_hits) {
  corridor_ = measure_corridor(leader_hits, p_.view_ahead_m, p_.view_behind_m, p_.view_side_m);
  if (!p_.reconfigure) return;
  const ShapeState want = fit(corridor_.width());
  // A change of angle smaller than a step is no change; a change of kind,
  // or back to the nominal shape, always is.
  const bool differs = (want.kind != shape_.kind || want == nominal())
                           ? !(want == shape_)
                           : std::abs(want.angle_rad - shape_.angle_rad) >= p_.angle_step_rad - 1e-12;
  auto change = [&](std::string why) {
    events_.push_back({time_s, shape_, want, std::move(why)});
    shape_ = want;
    wider_since_m_ = -1.0;
  };
  if (differs && narrower(want, shape_)) {
    // Narrowing is for safety: at once.
    const Corridor& c = corridor_;
    std::string why = c.left_m && c.right_m ? fmt::format("passage {:.2f} m wide", *c.width())
                      : c.left_m            ? fmt::format("obstacle {:.2f} m to the left", *c.left_m)
                                            : fmt::format("obstacle {:.2f} m to the right", *c.right_m);
    change(std::move(why));
    return;
  }
  if (differs && narrower(shape_, want)) {
    // Widening waits until the leader has gone far enough with room, so
    // the whole team is past what narrowed it and a flickering reading
    // does not open and close the shape.
    const double reopen =
        p_.reopen_distance_m > 0.0 ? p_.reopen_distance_m : static_cast<double>(followers_.size()) * p_.spacing_m;
    if (wider_since_m_ < 0.0) wider_since_m_ = leader_travel_m;
    if (leader_travel_m - wider_since_m_ >= reopen) {
      const std::optional<double> w = corridor_.width();
      change(w ? fmt::format("corridor {:.2f} m wide for {:.2f} m", *w, reopen)
               : fmt::format("clear for {:.2f} m", reopen));
    }
    return;
  }
  wider_since_m_ = -1.0;
}

FollowerTarget Team::target(std::size_t robot) const {
  assert(robot < rank_.size() && rank_[robot] > 0);
  FollowerTarget t = target_of_rank(rank_[robot]);
  // At rest the slots turn with the shape's heading, not the leader's.
  if (rest_heading_) t.alpha_d_rad = geometry::wrap_angle(t.alpha_d_rad + *rest_heading_ - poses_[leader_].theta);
  return t;
}

FollowerTarget Team::target_of_rank(std::size_t r) const {
  assert(r >= 1 && r < robot_of_rank_.size());
  const bool chained = p_.reference == Reference::predecessor;
  auto robot_of = [&](std::size_t rank) { return robot_of_rank_[rank]; };
  switch (shape_.kind) {
    case ShapeKind::platoon:
      if (chained) return on_trail(robot_of(r - 1));
      return {leader_, static_cast<double>(r) * p_.spacing_m, 0.0};
    case ShapeKind::v: {
      const double alpha = r % 2 == 0 ? shape_.angle_rad : -shape_.angle_rad;  // appendix I.4.5
      if (chained) return {robot_of(r > 2 ? r - 2 : 0), p_.spacing_m, alpha};
      return {leader_, p_.spacing_m * (1.0 + static_cast<double>((r - 1) / 2)), alpha};
    }
    case ShapeKind::custom: {
      const Slot& s = p_.custom[r - 1];
      return {chained ? robot_of(r - 1) : leader_, s.rho_d_m, s.alpha_d_rad};
    }
  }
  return {leader_, p_.spacing_m, 0.0};
}

bool Team::slots_blocked(double heading, double clearance_m, std::span<const geometry::Circle> seen,
                         bool surely) const {
  const Pose2 at{poses_[leader_].position, heading};
  std::vector<Vec2> slot(robot_of_rank_.size(), at.position);  // by rank; 0: the leader
  for (std::size_t r = 1; r < slot.size(); ++r) {
    const FollowerTarget t = target_of_rank(r);
    slot[r] = slot_position(at, {t.rho_d_m, t.alpha_d_rad});
    // The way in: from the slot ahead in a platoon's file or a V's arm, or
    // from the leader for custom slots.
    const std::size_t ahead = shape_.kind == ShapeKind::platoon ? r - 1
                              : shape_.kind == ShapeKind::v     ? (r > 2 ? r - 2 : 0)
                                                                : 0;
    const geometry::Segment way{slot[ahead], slot[r]};
    for (const geometry::Circle& q : seen) {
      const double d = distance(geometry::closest_point(way, q.center), q.center);
      if ((surely ? d + q.radius : d - q.radius) < clearance_m) return true;
    }
  }
  return false;
}

void Team::settle(bool leader_arrived, double footprint_m, double margin_m) {
  if (!leader_arrived) {
    rest_heading_.reset();
    return;
  }
  if (rest_heading_ || p_.reference == Reference::predecessor) return;
  // Only what is within the shape's reach of the leader matters; and where
  // the leader's footprint has been there was nothing: a hit there is an
  // echo placed off what made it, or was a robot.
  const Vec2 at = poses_[leader_].position;
  double reach = 0.0;
  for (std::size_t r = 1; r < robot_of_rank_.size(); ++r) reach = std::max(reach, target_of_rank(r).rho_d_m);
  reach += footprint_m + margin_m;
  std::vector<Vec2> way;
  for (const Vec2& w : leader_path_) {
    if (distance(w, at) <= reach + footprint_m + kPathStep) way.push_back(w);
  }
  const double f2 = footprint_m * footprint_m;
  std::vector<geometry::Circle> seen;
  for (const geometry::Circle& q : seen_) {
    if (distance(q.center, at) > reach + q.radius) continue;
    const bool on_way = std::any_of(way.begin(), way.end(), [&](Vec2 w) { return norm2(w - q.center) < f2; });
    if (!on_way) seen.push_back(q);
  }
  const double own = poses_[leader_].theta;
  rest_heading_ = own;
  if (!slots_blocked(own, footprint_m, seen, true)) return;
  const int steps = static_cast<int>(std::lround(geometry::kPi / kRestStep));
  for (int k = 1; k <= steps; ++k) {
    for (const int sign : {1, -1}) {
      const double h = geometry::wrap_angle(own + sign * k * kRestStep);
      if (!slots_blocked(h, footprint_m + margin_m, seen, false)) {
        rest_heading_ = h;
        return;
      }
    }
  }
}

FollowerTarget Team::on_trail(std::size_t ahead) const {
  // Walk back along the trail from where the robot ahead is now until a
  // spacing of path is behind; a trail too short (the start) goes on
  // straight back from its oldest point, along the robot's heading.
  const Pose2& a = poses_[ahead];
  const std::vector<Vec2>& t = trails_[ahead];
  double left = p_.spacing_m;
  Vec2 at = a.position;
  for (auto it = t.rbegin(); it != t.rend(); ++it) {
    const double d = distance(at, *it);
    if (d >= left) {
      at = at + (*it - at) * (left / d);
      left = 0.0;
      break;
    }
    left -= d;
    at = *it;
  }
  if (left > 0.0) at = at - left * geometry::unit(a.theta);
  // As (rho_d, alpha_d) from the robot ahead: slot = a - rho unit(theta + alpha).
  const Vec2 chord = a.position - at;
  const double rho = norm(chord);
  // A trail that loops back on itself leaves no clear place: keep the
  // spacing straight behind.
  if (rho < 0.5 * p_.spacing_m) return {ahead, p_.spacing_m, 0.0};
  return {ahead, rho, geometry::wrap_angle(std::atan2(chord.y, chord.x) - a.theta)};
}

Vec2 Team::slot_point(std::size_t robot, std::span<const Pose2> poses) const {
  const FollowerTarget t = target(robot);
  return slot_position(poses[t.reference], {t.rho_d_m, t.alpha_d_rad});
}

}  // namespace formation::formation

#pragma once

#include "formation/geometry/angle.hpp"
#include "formation/geometry/vec2.hpp"

namespace formation::geometry {

/// A position [m] and heading [rad, (-pi, pi]] in the plane.
struct Pose2 {
  Vec2 position;
  double theta = 0.0;

  /// A point given in this pose's frame, expressed in the parent frame.
  Vec2 to_world(Vec2 local) const { return position + rotate(local, theta); }
  /// A point given in the parent frame, expressed in this pose's frame.
  Vec2 to_local(Vec2 world) const { return rotate(world - position, -theta); }
  /// A pose given in this pose's frame, expressed in the parent frame.
  Pose2 compose(const Pose2& local) const { return {to_world(local.position), wrap_angle(theta + local.theta)}; }

  friend bool operator==(const Pose2&, const Pose2&) = default;
};

}  // namespace formation::geometry

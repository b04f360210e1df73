#pragma once

#include "formation/geometry/pose2.hpp"

namespace formation::robot {

/// A unicycle command: forward speed [m/s] and turn rate [rad/s, CCW].
struct Twist {
  double v = 0.0;
  double omega = 0.0;
};

/// Limits a command to |v| <= v_max and |omega| <= omega_max, each clipped
/// on its own (a controller that wants its direction kept scales first).
Twist clamp_twist(Twist cmd, double v_max, double omega_max);

/// The pose after driving a constant twist for dt seconds, integrated
/// exactly: a circular arc, or a straight line when omega is (near) zero.
geometry::Pose2 integrate_arc(const geometry::Pose2& pose, Twist twist, double dt);

/// The constant twist that carries `from` nearest to `to` in dt (> 0): the
/// arc turning by their heading difference whose chord is the distance
/// between them, backwards when `to` lies behind. The inverse of
/// integrate_arc for any pose it can reach.
Twist arc_between(const geometry::Pose2& from, const geometry::Pose2& to, double dt);

}  // namespace formation::robot

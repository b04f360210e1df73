#include "formation/control/self_organizing.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "formation/geometry/angle.hpp"

namespace formation::control {

RangeObservation neighbour_reading(const geometry::Pose2& pose, double radius_m, const geometry::Circle& neighbour,
                                   double max_range_m) {
  const geometry::Vec2 local = pose.to_local(neighbour.center);
  const double bearing = geometry::angle_of(local);
  const double gap = std::max(0.0, norm(local) - radius_m - neighbour.radius);
  RangeObservation r;
  r.mount = radius_m * geometry::unit(bearing);
  r.bearing_rad = bearing;
  r.range_m = std::min(gap, max_range_m);
  r.max_range_m = max_range_m;
  r.hit = gap <= max_range_m;
  return r;
}

Command SelfOrganizing::decide(const Observation& obs) {
  if (p_.neighbours == NeighbourSource::sensed || obs.teammates.empty()) return navigator_.decide(obs);
  // The nearest neighbours told of, as readings; on the stack, so a swarm
  // of any size allocates nothing here.
  std::array<RangeObservation, kMaxNeighbours> readings;
  std::size_t n = 0;
  for (const geometry::Circle& c : obs.teammates) {
    const RangeObservation r = neighbour_reading(obs.pose, obs.radius_m, c, p_.communication_radius);
    if (!r.hit) continue;
    if (n < readings.size()) {
      readings[n++] = r;
    } else {
      // Full: replace the farthest kept, if this one is nearer.
      auto far =
          std::max_element(readings.begin(), readings.end(),
                           [](const RangeObservation& a, const RangeObservation& b) { return a.range_m < b.range_m; });
      if (r.range_m < far->range_m) *far = r;
    }
  }
  return navigator_.decide(obs, std::span<const RangeObservation>(readings.data(), n));
}

}  // namespace formation::control

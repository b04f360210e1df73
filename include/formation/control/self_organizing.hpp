#pragma once

#include <string_view>

#include "formation/control/controller.hpp"
#include "formation/control/velocity_potential.hpp"

namespace formation::control {

/// How a self-organizing robot knows of its neighbours.
enum class NeighbourSource {
  sensed,        ///< only through its range sensors, as in the thesis (chapter 10)
  communicated,  ///< also from the footprints of robots within the communication radius
};

/// Parameters of the self-organizing swarm member beyond its navigator's.
struct SelfOrganizingParams {
  NeighbourSource neighbours = NeighbourSource::sensed;
  /// Robots whose centres are this near are told each other's footprints,
  /// with `communicated` [m]; > 0.
  double communication_radius = 2.0;
};

/// The self-organizing swarm member of thesis section 4.3 and chapter 10:
/// a velocity-potential navigator to the goal to which every neighbour is
/// an obstacle, so each robot keeps a safety zone around itself and the
/// team organizes itself with no leader. With `sensed` it is exactly the
/// velocity potential on the range readings (which see the neighbours);
/// with `communicated` each neighbour it is told of is also an obstacle
/// reading, from its own rim toward the neighbour's, at their footprints'
/// gap, so neighbours the sensors miss (between beams, behind) count.
class SelfOrganizing final : public Controller {
 public:
  /// The most neighbours taken as readings: the nearest ones.
  static constexpr std::size_t kMaxNeighbours = 16;

  SelfOrganizing(const VelocityPotentialParams& navigation, const SelfOrganizingParams& p)
      : navigator_(navigation, p.neighbours == NeighbourSource::sensed), p_(p) {}
  Command decide(const Observation& obs) override;
  std::string_view type() const override { return "self_organizing"; }
  std::optional<CommandLimits> limits() const override { return navigator_.limits(); }
  const SelfOrganizingParams& params() const { return p_; }

 private:
  VelocityPotential navigator_;
  SelfOrganizingParams p_;
};

/// The reading a neighbour's footprint gives a robot at `pose` of footprint
/// radius `radius_m`: from the robot's rim along the bearing of the
/// neighbour's centre, at the gap between the two footprints (0 when they
/// touch), within `max_range_m`.
RangeObservation neighbour_reading(const geometry::Pose2& pose, double radius_m, const geometry::Circle& neighbour,
                                   double max_range_m);

}  // namespace formation::control

#pragma once

// The robots simulated: the plant a Simulation drives unless it is given
// real ones. Private to the sim layer, which builds it and hands it the
// loop's state it reads.

#include <cstdint>
#include <span>
#include <vector>

#include "formation/geometry/shapes.hpp"
#include "formation/plant/plant.hpp"
#include "formation/robot/robot_model.hpp"
#include "formation/world/world.hpp"
#include "random/stream.hpp"
#include "sensing/range_sensing.hpp"
#include "sim/worker_pool.hpp"
#include "world/disc_index.hpp"

namespace formation::sim::detail {

/// What the simulated plant reads of the loop, which keeps it for the
/// plant's life: the robots' models and the index of their poses at the
/// step's start (the loop rebuilds it after every act).
struct SimulatedRobots {
  std::span<const robot::RobotModel> models;  ///< the distinct models
  std::span<const std::uint32_t> model_of;    ///< by robot id, into models
  std::span<const geometry::Pose2> poses;     ///< by robot id, at the step's start
  const world::DiscIndex* index = nullptr;    ///< of those poses' centres
};

/// Senses the world as it is at the step's start (each sensor's rays cast
/// against the world and the other robots' footprints, with the robot's own
/// seeded noise stream), carries the commands out as exact arcs within the
/// drive limits, and stalls a motion that would overlap an obstacle, a wall
/// or another robot (the robot only turns on the spot, as in Stage),
/// reporting the contact. Motions are carried out in id order against the
/// poses already reached, so no two footprints ever overlap and the
/// outcome does not depend on the thread count.
class SimulatedPlant final : public plant::Plant {
 public:
  /// `seed` seeds every robot's noise stream; `pool` is the loop's.
  SimulatedPlant(const world::World& world, const SimulatedRobots& robots, std::uint64_t seed, WorkerPool& pool);

  void sense(std::size_t id, std::span<robot::RangeReading> out, int worker) override;
  void act(std::span<const robot::Twist> commands, double dt, const plant::Motion& motion) override;
  bool reports_contacts() const override { return true; }
  void stop() noexcept override {}

  /// Rays cast so far (for benchmarks).
  std::uint64_t rays_cast() const;

 private:
  // One worker's buffers, reused every step.
  struct Scratch {
    sensing::SensingScratch sensing;
    std::vector<geometry::Circle> nearby;
    std::uint64_t rays = 0;
  };
  double radius(std::size_t id) const { return robots_.models[robots_.model_of[id]].radius_m; }
  bool blocked_by_world(const geometry::Circle& disc, geometry::Vec2 from) const;
  bool blocked_by_robot(std::size_t id, const geometry::Circle& disc, geometry::Vec2 from, double reach,
                        std::span<const geometry::Pose2> poses) const;

  const world::World& world_;
  SimulatedRobots robots_;
  WorkerPool& pool_;
  double max_radius_ = 0.0;               // of any robot [m]
  std::vector<sensing::SensorRig> rigs_;  // by model
  std::vector<random::Stream> noise_;
  std::vector<Scratch> scratch_;  // by worker
  std::vector<geometry::Pose2> proposed_;
  std::vector<std::uint8_t> proposed_blocked_;
};

}  // namespace formation::sim::detail

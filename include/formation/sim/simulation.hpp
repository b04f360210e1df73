#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "formation/control/controller.hpp"
#include "formation/formation/team.hpp"
#include "formation/geometry/pose2.hpp"
#include "formation/plant/plant.hpp"
#include "formation/robot/kinematics.hpp"
#include "formation/robot/robot_model.hpp"
#include "formation/sim/metrics.hpp"
#include "formation/sim/role.hpp"
#include "formation/world/world.hpp"

namespace formation::world {
class DiscIndex;
}  // namespace formation::world

namespace formation::sim {

/// A robot's goal: arrived when its centre is within tolerance.
struct Goal {
  geometry::Vec2 position;   ///< [m]
  double tolerance_m = 0.1;  ///< [m]; > 0
};

/// When a run ends (besides max_time, which always ends it).
/// team_arrived: a formation's leader arrived and every follower is within
/// the leader's goal tolerance of its slot.
enum class StopCondition { all_arrived, first_arrived, leader_arrived, max_time, team_arrived };

/// The scenario name of a stop condition.
std::string_view to_string(StopCondition s);

/// Why a run ended: its stop condition held, max_time came, or it was
/// ended from outside (interrupted by the user, or a real robot's link
/// lost).
enum class StopReason { all_arrived, first_arrived, leader_arrived, team_arrived, max_time, interrupted, link_lost };

/// Its name in metrics.json and a sweep's rows ("all_arrived", ...).
std::string_view to_string(StopReason r);

/// One robot as the simulation is given it.
struct RobotSetup {
  std::string name;
  Role role = Role::navigator;
  robot::RobotModel model = robot::x80();
  /// When set, the robot's model instead of `model`: robots that share one
  /// need not each carry a copy of its sensor list while the simulation is
  /// built (a swarm of 100,000 would hold 100 MB of them).
  std::shared_ptr<const robot::RobotModel> shared_model;
  geometry::Pose2 pose;
  std::optional<Goal> goal;
  std::unique_ptr<control::Controller> controller;  ///< null: the robot stands still
};

/// Run-wide settings.
struct SimConfig {
  double dt_s = 0.1;        ///< step [s]; > 0
  double max_time_s = 300;  ///< [s]; > 0
  StopCondition stop = StopCondition::all_arrived;
  std::uint64_t seed = 1;  ///< seeds every random stream
  std::size_t leader = 0;  ///< robot id of the leader (for leader_arrived, and of the formation)
  /// A leader-follower formation: every robot but the leader follows.
  std::optional<formation::FormationParams> formation;
  /// Robots whose centres are within this distance are told each other's
  /// footprints (Observation::teammates), as over a radio [m]; 0: none
  /// (formation members always know each other's).
  double communication_radius_m = 0.0;
  /// Threads that sense and decide (>= 1). Motion and contacts are carried
  /// out in id order, so results are the same whatever the count.
  int threads = 1;
};

namespace detail {
class WorkerPool;
class SimulatedPlant;
class TeamCoordinator;
}  // namespace detail

/// The fixed-step loop of DESIGN.md over a plant::Plant: each step every
/// controlled robot senses the world as it is at the step's start, every
/// controller decides, the plant carries the motions out, and the loop
/// measures and checks the stop condition. The plant is the simulated
/// robots unless real ones are given: motions carried out in id order
/// (exact arcs within the drive limits), and any that would overlap an
/// obstacle, a wall or another robot is not: the robot only turns on the
/// spot (a disc turning overlaps nothing new). A collision event is
/// counted when a contact begins.
/// With a formation, the leader's readings reshape it each step between
/// sensing and deciding, and each follower is told its reference robot's
/// pose and last twist (as communicated) and its slot. A follower that
/// reaches a goal keeps following. Robot state is kept in arrays by id;
/// robots of one model share it; the robots are indexed in a grid rebuilt
/// every step, so sensing, contacts and metrics look only at neighbours;
/// sensing and deciding run on config.threads threads. Once its buffers
/// have grown, step() allocates nothing.
class Simulation {
 public:
  Simulation(world::World world, std::vector<RobotSetup> robots, const SimConfig& config);
  /// The same loop with real robots: the plant senses and moves them (its
  /// poses start where the robots' setups say), the simulation decides and
  /// measures; contacts are judged from the poses the plant reports.
  Simulation(world::World world, std::vector<RobotSetup> robots, const SimConfig& config,
             std::unique_ptr<plant::Plant> plant);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Advances one step of dt. Precondition: !done().
  void step();
  /// Ends the run now, stopping real robots: StopReason::interrupted (by
  /// the user), or link_lost (a robot fell silent).
  void interrupt(bool link_lost = false);
  /// The robots the loop drives: the simulated ones, or the real ones it
  /// was given.
  const plant::Plant& plant() const { return *plant_; }
  /// True when the robots are simulated (no plant was given).
  bool simulated() const { return simulated_ != nullptr; }
  /// True once the stop condition holds or max_time is reached.
  bool done() const { return stop_reason_.has_value(); }
  /// Why the run ended; nullopt while it runs.
  std::optional<StopReason> stop_reason() const { return stop_reason_; }

  /// Steps taken so far; time is tick * dt, never accumulated.
  std::int64_t tick() const { return tick_; }
  double time() const { return static_cast<double>(tick_) * config_.dt_s; }
  const SimConfig& config() const { return config_; }
  const world::World& world() const { return world_; }

  std::size_t robot_count() const { return poses_.size(); }
  const std::string& name(std::size_t id) const { return static_[id].name; }
  Role role(std::size_t id) const { return static_[id].role; }
  const robot::RobotModel& model(std::size_t id) const { return models_[model_of_[id]]; }
  const std::optional<Goal>& goal(std::size_t id) const { return static_[id].goal; }
  /// How many robots have a goal (those all_arrived counts).
  std::size_t goal_count() const {
    return static_cast<std::size_t>(
        std::count_if(static_.begin(), static_.end(), [](const Static& s) { return s.goal.has_value(); }));
  }
  std::string_view controller_type() const;
  /// The bounds robot id's controller keeps its commands within; nullopt
  /// for a robot without a controller or one with none of its own.
  std::optional<control::CommandLimits> command_limits(std::size_t id) const {
    return static_[id].controller ? static_[id].controller->limits() : std::nullopt;
  }

  /// Poses now, by robot id.
  std::span<const geometry::Pose2> poses() const { return poses_; }
  /// Poses at the start of the last step.
  std::span<const geometry::Pose2> previous_poses() const { return previous_poses_; }
  /// The twists carried out over the last step (zero before the first).
  std::span<const robot::Twist> executed() const { return executed_; }
  /// The last readings of robot id's sensors (max range before the first step).
  std::span<const robot::RangeReading> readings(std::size_t id) const;

  /// The formation, if one runs.
  const formation::Team* team() const;

  /// What has been measured so far.
  const RunMetrics& metrics() const { return metrics_; }
  /// Rays cast so far (for benchmarks); 0 with real robots.
  std::uint64_t rays_cast() const;

  /// A hash of the exact state (poses' bits, tick), for determinism checks.
  std::uint64_t state_hash() const;

 private:
  struct Static {
    std::string name;
    Role role = Role::navigator;
    std::optional<Goal> goal;
    std::unique_ptr<control::Controller> controller;
  };
  // One worker thread's buffers, reused every step.
  struct Scratch {
    control::Observation obs;
    double clearance = 0.0;   // least found this step [m]
    double separation = 0.0;  // least found this step [m]
  };
  std::span<robot::RangeReading> readings_span(std::size_t id) {
    return std::span<robot::RangeReading>(readings_).subspan(reading_offset_[id], model(id).sensors.size());
  }
  void sense_all();
  /// Robot id's readings from the plant, if it is active, by worker slot.
  void sense_robot(std::size_t id, int slot);
  void decide_robot(std::size_t id, Scratch& s);
  bool active(std::size_t id) const;
  void act();
  void check_reported();
  void judge_contacts();
  void count_contacts(std::size_t id, plant::Contact c);
  void measure();
  void update_stop();
  double nearest_separation(std::size_t id, double cap) const;
  std::size_t model_index(const robot::RobotModel& m);

  world::World world_;
  SimConfig config_;
  std::int64_t tick_ = 0;
  std::int64_t max_ticks_ = 0;
  std::vector<Static> static_;
  std::vector<robot::RobotModel> models_;  // distinct models
  std::vector<std::uint32_t> model_of_;    // by robot
  double max_radius_ = 0.0;                // of any robot [m]
  std::vector<geometry::Pose2> poses_;
  std::vector<geometry::Pose2> previous_poses_;
  std::vector<robot::Twist> commands_;
  std::vector<robot::Twist> executed_;
  std::vector<plant::Contact> contacts_;  // over the last step
  std::vector<geometry::Vec2> centers_;   // at the step's start, indexed
  std::unique_ptr<world::DiscIndex> index_;
  std::vector<std::uint32_t> reading_offset_;
  std::vector<robot::RangeReading> readings_;
  std::vector<Scratch> scratch_;  // by worker slot
  std::unique_ptr<detail::WorkerPool> pool_;
  std::unique_ptr<detail::TeamCoordinator> team_;  // when a formation runs
  std::vector<plant::Contact> in_contact_;         // as of the step before, to count when a contact begins
  RunMetrics metrics_;
  std::optional<StopReason> stop_reason_;
  std::unique_ptr<plant::Plant> plant_;
  detail::SimulatedPlant* simulated_ = nullptr;  // plant_, when it is the simulated robots
};

}  // namespace formation::sim

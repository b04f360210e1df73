#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "formation/control/velocity_potential.hpp"
#include "formation/geometry/angle.hpp"
#include "formation/plant/plant.hpp"
#include "formation/robot/kinematics.hpp"
#include "formation/sim/simulation.hpp"
#include "sensing/range_sensing.hpp"
#include "support/constant_controller.hpp"

namespace formation::sim {
namespace {

using geometry::Pose2;
using geometry::Vec2;

constexpr double kTol = 1e-9;

using ::formation::testing::Constant;

RobotSetup robot_at(Pose2 pose, std::unique_ptr<control::Controller> c, std::optional<Goal> goal = std::nullopt) {
  RobotSetup r;
  r.name = "r";
  r.pose = pose;
  r.goal = goal;
  r.controller = std::move(c);
  return r;
}

world::World box_world(double half) {
  return world::World({}, {}, geometry::Rect{{-half, -half}, {half, half}}, std::nullopt);
}

TEST(Simulation, DrivingIntoAWallStallsWithoutOverlapAndCountsOneCollision) {
  std::vector<RobotSetup> robots;
  robots.push_back(robot_at({{0, 0}, 0.0}, std::make_unique<Constant>(1.0, 0.3)));
  SimConfig cfg;
  cfg.max_time_s = 10.0;
  cfg.stop = StopCondition::max_time;
  Simulation sim(box_world(1.0), std::move(robots), cfg);
  int stalled_steps = 0;
  while (!sim.done()) {
    sim.step();
    const Pose2 p = sim.poses()[0];
    EXPECT_GE(sim.world().clearance({p.position, 0.19}, 1.0), 0.0) << "t " << sim.time();
    if (sim.executed()[0].v == 0.0) {
      ++stalled_steps;
      // Stalled: the turn is still carried out, the translation is not.
      EXPECT_EQ(sim.previous_poses()[0].position, p.position);
      EXPECT_NEAR(geometry::angle_diff(p.theta, sim.previous_poses()[0].theta), 0.3 * cfg.dt_s, kTol);
    }
  }
  EXPECT_GT(stalled_steps, 0);
  EXPECT_GE(sim.metrics().obstacle_collisions, 1);
  EXPECT_EQ(sim.metrics().robots[0].obstacle_collisions, sim.metrics().obstacle_collisions);
  ASSERT_TRUE(sim.metrics().min_obstacle_clearance_m.has_value());
  EXPECT_GE(*sim.metrics().min_obstacle_clearance_m, 0.0);
}

TEST(Simulation, AContactIsOneEventNotOnePerStep) {
  std::vector<RobotSetup> robots;
  robots.push_back(robot_at({{0, 0}, 0.0}, std::make_unique<Constant>(0.5, 0.0)));  // straight at the wall, forever
  SimConfig cfg;
  cfg.max_time_s = 20.0;
  cfg.stop = StopCondition::max_time;
  Simulation sim(box_world(1.0), std::move(robots), cfg);
  while (!sim.done()) sim.step();
  EXPECT_EQ(sim.metrics().obstacle_collisions, 1);
  EXPECT_LT(sim.poses()[0].position.x, 1.0 - 0.19 + kTol);
  EXPECT_GT(sim.poses()[0].position.x, 1.0 - 0.19 - 0.5 * cfg.dt_s - kTol);
}

TEST(Simulation, RobotsDrivingHeadOnNeverOverlap) {
  std::vector<RobotSetup> robots;
  robots.push_back(robot_at({{-1, 0}, 0.0}, std::make_unique<Constant>(0.7, 0.0)));
  robots.push_back(robot_at({{1, 0}, geometry::kPi}, std::make_unique<Constant>(0.7, 0.0)));
  SimConfig cfg;
  cfg.max_time_s = 5.0;
  cfg.stop = StopCondition::max_time;
  Simulation sim(world::World{}, std::move(robots), cfg);
  while (!sim.done()) {
    sim.step();
    EXPECT_GE(distance(sim.poses()[0].position, sim.poses()[1].position), 0.38 - kTol);
  }
  EXPECT_EQ(sim.metrics().robot_collisions, 2);  // one event for each robot
  ASSERT_TRUE(sim.metrics().min_robot_separation_m.has_value());
  EXPECT_GE(*sim.metrics().min_robot_separation_m, -kTol);
  EXPECT_LT(*sim.metrics().min_robot_separation_m, 0.7 * cfg.dt_s * 2 + kTol);
  EXPECT_FALSE(sim.metrics().min_obstacle_clearance_m.has_value());  // nothing static to measure
}

TEST(Simulation, MotionIsTheExactArcOfTheExecutedTwist) {
  std::vector<RobotSetup> robots;
  robots.push_back(robot_at({{0, 0}, 0.4}, std::make_unique<Constant>(0.3, 0.8)));
  SimConfig cfg;
  cfg.max_time_s = 3.0;
  cfg.stop = StopCondition::max_time;
  Simulation sim(world::World{}, std::move(robots), cfg);
  while (!sim.done()) sim.step();
  // A constant twist traces a circle of radius v/omega about a fixed centre.
  const double r = 0.3 / 0.8;
  const Vec2 centre = Vec2{0, 0} + r * geometry::unit(0.4 + geometry::kPi / 2);
  EXPECT_NEAR(distance(sim.poses()[0].position, centre), r, 1e-9);
  EXPECT_NEAR(geometry::angle_diff(sim.poses()[0].theta, 0.4 + 0.8 * 3.0), 0.0, 1e-9);
  EXPECT_NEAR(sim.metrics().robots[0].path_length_m, 30 * 2 * r * std::sin(0.8 * 0.1 / 2), 1e-9);
}

TEST(Simulation, MaxTimeEndsAfterExactlyItsTicks) {
  std::vector<RobotSetup> robots;
  robots.push_back(robot_at({{0, 0}, 0.0}, std::make_unique<Constant>(0.0, 0.0), Goal{{5, 5}, 0.1}));
  SimConfig cfg;
  cfg.dt_s = 0.1;
  cfg.max_time_s = 7.3;
  Simulation sim(world::World{}, std::move(robots), cfg);
  while (!sim.done()) sim.step();
  EXPECT_EQ(sim.tick(), 73);
  EXPECT_EQ(*sim.stop_reason(), StopReason::max_time);
  EXPECT_FALSE(sim.metrics().robots[0].arrived);
}

TEST(Simulation, FirstArrivedStopsAtTheFirstArrivalAndAllArrivedWaitsForAll) {
  for (StopCondition stop : {StopCondition::first_arrived, StopCondition::all_arrived}) {
    std::vector<RobotSetup> robots;
    robots.push_back(robot_at({{0, 0}, 0.0}, std::make_unique<Constant>(0.5, 0.0), Goal{{1, 0}, 0.05}));
    robots.push_back(robot_at({{0, 1}, 0.0}, std::make_unique<Constant>(0.5, 0.0), Goal{{2, 1}, 0.05}));
    SimConfig cfg;
    cfg.stop = stop;
    Simulation sim(world::World{}, std::move(robots), cfg);
    while (!sim.done()) sim.step();
    if (stop == StopCondition::first_arrived) {
      EXPECT_EQ(*sim.stop_reason(), StopReason::first_arrived);
      EXPECT_EQ(sim.metrics().arrived_count, 1u);
      EXPECT_NEAR(*sim.metrics().robots[0].arrival_time_s, 1.9, 1e-9);  // within 0.05 of x = 1 at 0.95 m
    } else {
      EXPECT_EQ(*sim.stop_reason(), StopReason::all_arrived);
      EXPECT_EQ(sim.metrics().arrived_count, 2u);
      // An arrived robot stops where it arrived.
      EXPECT_NEAR(sim.poses()[0].position.x, 0.95, 1e-9);
    }
  }
}

TEST(Simulation, VelocityPotentialArrivesFromRandomStartsInTheOpen) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 30; ++k) {
    const Vec2 start{3 * u(rng), 3 * u(rng)};
    const Vec2 goal{3 * u(rng), 3 * u(rng)};
    if (distance(start, goal) < 0.5) continue;
    std::vector<RobotSetup> robots;
    robots.push_back(
        robot_at({start, geometry::kPi * u(rng)}, std::make_unique<control::VelocityPotential>(), Goal{goal, 0.1}));
    SimConfig cfg;
    cfg.max_time_s = 120.0;
    Simulation sim(world::World{}, std::move(robots), cfg);
    while (!sim.done()) sim.step();
    EXPECT_EQ(*sim.stop_reason(), StopReason::all_arrived) << "case " << k;
    EXPECT_LE(distance(sim.poses()[0].position, goal), 0.1 + kTol);
  }
}

TEST(Simulation, RunsAreBitIdenticalAndNoiseFollowsTheSeed) {
  auto run = [](std::uint64_t seed) {
    std::vector<geometry::Polygon> polys;
    polys.push_back(*geometry::try_make_polygon({{2, -0.5}, {3, -0.5}, {3, 0.6}, {2, 0.6}}));
    std::vector<RobotSetup> robots;
    RobotSetup r = robot_at({{0, 0}, 0.0}, std::make_unique<control::VelocityPotential>(), Goal{{5, 0}, 0.1});
    for (auto& s : r.model.sensors) s.noise_sd_m = 0.02;
    robots.push_back(std::move(r));
    SimConfig cfg;
    cfg.seed = seed;
    cfg.max_time_s = 60;
    Simulation sim(world::World(std::move(polys), {}, geometry::Rect{{-2, -3}, {7, 3}}, std::nullopt),
                   std::move(robots), cfg);
    while (!sim.done()) sim.step();
    return sim.state_hash();
  };
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8));
}

}  // namespace
}  // namespace formation::sim

namespace formation::sim {
namespace {

TEST(Simulation, RobotsDoNotPassThroughEachOtherAtALargeStep) {
  // At dt = 1 s and 1 m/s two robots 0.8 m apart would swap places in one
  // step if only the end of each motion were checked.
  std::vector<RobotSetup> robots;
  robots.push_back(robot_at({{0, 0}, 0.0}, std::make_unique<Constant>(1.0, 0.0)));
  robots.push_back(robot_at({{0.8, 0}, geometry::kPi}, std::make_unique<Constant>(1.0, 0.0)));
  SimConfig cfg;
  cfg.dt_s = 1.0;
  cfg.max_time_s = 3.0;
  cfg.stop = StopCondition::max_time;
  Simulation sim(world::World{}, std::move(robots), cfg);
  while (!sim.done()) {
    sim.step();
    EXPECT_LT(sim.poses()[0].position.x, sim.poses()[1].position.x);
  }
  EXPECT_EQ(sim.metrics().robot_collisions, 2);
}

}  // namespace
}  // namespace formation::sim

#include "formation/sim/recording.hpp"

namespace formation::sim {
namespace {

TEST(Recorder, ThinsEvenlyAsTheRunGrowsAndEndsWithTheFinalStateStill) {
  std::vector<RobotSetup> robots;
  robots.push_back(robot_at({{0, 0}, 0.0}, std::make_unique<Constant>(0.5, 0.2)));
  robots.push_back(robot_at({{0, 2}, 0.0}, std::make_unique<Constant>(0.3, -0.1)));
  SimConfig cfg;
  cfg.max_time_s = 1.0;
  cfg.stop = StopCondition::max_time;
  Simulation sim(world::World{}, std::move(robots), cfg);
  // Room for 4 frames of 2 robots: it halves at 5 frames, twice over 10 steps.
  Recorder rec(sim, 8);
  std::vector<Pose2> starts;
  while (!sim.done()) {
    starts.push_back(sim.poses()[1]);
    sim.step();
    rec.after_step(sim);
    EXPECT_LE(rec.recording().poses.size(), 8u);
  }
  rec.finish(sim);
  const Recording& r = rec.recording();
  ASSERT_EQ(r.robot_count(), 2u);
  ASSERT_EQ(r.frame_count(), 4u);  // steps 0, 4, 8, then the end
  EXPECT_NEAR(r.times[1], 0.4, kTol);
  EXPECT_NEAR(r.times[2], 0.8, kTol);
  EXPECT_EQ(r.frame_poses(1)[1].position, starts[4].position);
  EXPECT_NEAR(r.frame_twists(1)[0].v, 0.5, kTol);
  EXPECT_NEAR(r.times.back(), 1.0, kTol);
  EXPECT_EQ(r.frame_twists(3)[1].v, 0.0);
  EXPECT_EQ(r.frame_poses(3)[0].position, sim.poses()[0].position);
  EXPECT_EQ(r.frame_at(0.65), 1u);
  EXPECT_EQ(r.frame_at(-1.0), 0u);
  EXPECT_EQ(r.frame_at(99.0), 3u);
}

// Drives on and keeps every reading it is given.
class Remembers final : public control::Controller {
 public:
  explicit Remembers(std::vector<std::vector<control::RangeObservation>>& seen) : seen_(seen) {}
  control::Command decide(const control::Observation& obs) override {
    seen_.push_back(obs.ranges);
    return {0.3, 0.4};
  }
  std::string_view type() const override { return "remembers"; }

 private:
  std::vector<std::vector<control::RangeObservation>>& seen_;
};

TEST(Recorder, KeepsTheNoisyReadingsTheControllerGotFrameByFrame) {
  // Noisy sensors in a small box: what the recording keeps is what the
  // controller got, noise and all, through the halvings.
  robot::RobotModel noisy = robot::x80();
  for (robot::RangeSensorSpec& s : noisy.sensors) s.noise_sd_m = 0.05;
  std::vector<std::vector<control::RangeObservation>> seen;
  std::vector<RobotSetup> robots;
  robots.push_back(robot_at({{0, 0}, 0.0}, std::make_unique<Remembers>(seen)));
  robots.back().model = noisy;
  robots.push_back(robot_at({{0.9, 0.3}, 2.0}, std::make_unique<Constant>(0.0, 0.0)));
  SimConfig cfg;
  cfg.max_time_s = 2.0;
  cfg.stop = StopCondition::max_time;
  Simulation sim(world::World({}, {}, geometry::Rect{{-1.5, -1.5}, {1.5, 1.5}}, std::nullopt), std::move(robots), cfg);
  Recorder rec(sim, 2 * 8);  // halves twice over 20 steps: every 4th step kept
  while (!sim.done()) {
    sim.step();
    rec.after_step(sim);
  }
  rec.finish(sim);
  const Recording& r = rec.recording();
  const std::size_t n_sensors = noisy.sensors.size();
  ASSERT_TRUE(r.has_readings());
  ASSERT_EQ(r.reading_offsets, (std::vector<std::size_t>{0, n_sensors, 2 * n_sensors}));
  ASSERT_EQ(r.readings.size(), r.frame_count() * 2 * n_sensors);
  ASSERT_EQ(seen.size(), 20u);
  int hits = 0;
  int unlike_a_clean_cast = 0;
  const robot::RobotModel clean = robot::x80();
  std::vector<robot::RangeReading> cast(n_sensors);
  for (std::size_t f = 0; f + 1 < r.frame_count(); ++f) {
    const auto step = static_cast<std::size_t>(std::lround(r.times[f] / cfg.dt_s));
    const auto poses = r.frame_poses(f);
    const std::vector<geometry::Circle> discs{{poses[0].position, clean.radius_m}, {poses[1].position, clean.radius_m}};
    random::Stream unused;
    sensing::read_sensors(sim.world(), {discs, 0}, poses[0], clean, unused, cast);
    for (std::size_t k = 0; k < n_sensors; ++k) {
      const control::RangeObservation& got = seen[step][k];
      const robot::RangeReading kept = dequantise(r.frame_readings(f)[k], noisy.sensors[k].max_range_m);
      ASSERT_EQ(kept.hit, got.hit) << "frame " << f << " sensor " << k;
      if (!got.hit) continue;
      ++hits;
      EXPECT_NEAR(kept.range_m, got.range_m, got.max_range_m / 510.0 + 1e-12);
      // Cast again without noise, the sensor reads otherwise.
      unlike_a_clean_cast += std::abs(kept.range_m - cast[k].range_m) > 0.01;
    }
  }
  EXPECT_GT(hits, 10);
  EXPECT_GT(unlike_a_clean_cast, hits / 2);
  // The last frame, where no one sensed, repeats the last readings got.
  const auto last = r.frame_readings(r.frame_count() - 1);
  for (std::size_t k = 0; k < n_sensors; ++k) {
    EXPECT_EQ(last[k], quantise({seen.back()[k].range_m, seen.back()[k].hit}, noisy.sensors[k].max_range_m));
  }
}

TEST(Recording, AReadingKeptInAByteIsWithinHalfAStepOfItsRangeBelowItsTop) {
  const double max = 2.55;
  for (double range = 0.0; range <= max; range += 0.0037) {
    const std::uint8_t q = quantise({range, true}, max);
    ASSERT_NE(q, kNoHit);
    // 255 is "no hit", so the last half step of the range reads as 254.
    const double step = range <= 254.5 / 255.0 * max ? max / 510.0 : max / 255.0;
    EXPECT_NEAR(dequantise(q, max).range_m, range, step + 1e-12);
    EXPECT_TRUE(dequantise(q, max).hit);
  }
  EXPECT_EQ(quantise({1.0, false}, max), kNoHit);
  EXPECT_EQ(quantise({std::numeric_limits<double>::quiet_NaN(), true}, max), kNoHit);
  EXPECT_EQ(quantise({1.0, true}, 0.0), kNoHit);
  EXPECT_EQ(quantise({9.0, true}, max), 254);
  EXPECT_EQ(quantise({-1.0, true}, max), 0);
  EXPECT_FALSE(dequantise(kNoHit, max).hit);
  EXPECT_EQ(dequantise(kNoHit, max).range_m, max);
}

}  // namespace
}  // namespace formation::sim

namespace formation::sim {
namespace {

// A swarm big enough to be split among threads: robots on a jittered
// lattice in a walled square with obstacles, each bound for the point
// mirrored through the centre, so they cross.
Simulation swarm(int threads, std::size_t n, double communication_radius = 0.0) {
  const double pitch = 1.6;
  const auto per_row = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
  const double side = pitch * static_cast<double>(per_row);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<RobotSetup> robots;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p{(static_cast<double>(i % per_row) + 0.5) * pitch + jitter(rng),
                 (static_cast<double>(i / per_row) + 0.5) * pitch + jitter(rng)};
    const Vec2 goal = Vec2{side, side} - p;
    control::VelocityPotentialParams vp;
    vp.sum_readings = true;
    robots.push_back(
        robot_at({p, geometry::kPi * jitter(rng)}, std::make_unique<control::VelocityPotential>(vp), Goal{goal, 0.2}));
  }
  std::vector<geometry::Circle> circles;
  for (int k = 0; k < 6; ++k) circles.push_back({{side * (0.15 + 0.14 * k), side * 0.5 + 0.02}, 0.35});
  SimConfig cfg;
  cfg.threads = threads;
  cfg.max_time_s = 1000.0;
  cfg.communication_radius_m = communication_radius;
  return Simulation(
      world::World({}, std::move(circles), geometry::Rect{{-0.5, -0.5}, {side + 0.5, side + 0.5}}, std::nullopt),
      std::move(robots), cfg);
}

TEST(SimulationThreads, TwoThreadsGiveBitIdenticalRunsToOne) {
  Simulation one = swarm(1, 700);
  Simulation two = swarm(2, 700);
  for (int step = 0; step < 40; ++step) {
    one.step();
    two.step();
    ASSERT_EQ(one.state_hash(), two.state_hash()) << "step " << step;
  }
  EXPECT_EQ(one.rays_cast(), two.rays_cast());
  EXPECT_EQ(one.metrics().min_robot_separation_m, two.metrics().min_robot_separation_m);
  EXPECT_EQ(one.metrics().min_obstacle_clearance_m, two.metrics().min_obstacle_clearance_m);
  EXPECT_EQ(one.metrics().robot_collisions, two.metrics().robot_collisions);
  for (std::size_t id = 0; id < one.robot_count(); ++id) {
    ASSERT_EQ(one.executed()[id].v, two.executed()[id].v);
    ASSERT_EQ(one.readings(id)[1].range_m, two.readings(id)[1].range_m);
  }
}

TEST(SimulationMetrics, LeastSeparationAndClearanceMatchBruteForceEveryStep) {
  Simulation sim = swarm(2, 300);
  auto brute = [&sim] {
    double sep = std::numeric_limits<double>::infinity();
    double clear = std::numeric_limits<double>::infinity();
    const auto p = sim.poses();
    for (std::size_t i = 0; i < p.size(); ++i) {
      clear = std::min(clear, sim.world().clearance({p[i].position, 0.19}, 100.0));
      for (std::size_t j = i + 1; j < p.size(); ++j) sep = std::min(sep, distance(p[i].position, p[j].position) - 0.38);
    }
    return std::pair{sep, clear};
  };
  double sep = std::numeric_limits<double>::infinity();
  double clear = std::numeric_limits<double>::infinity();
  for (int step = 0; step <= 30; ++step) {
    if (step > 0) sim.step();
    const auto [s, c] = brute();
    sep = std::min(sep, s);
    clear = std::min(clear, c);
    ASSERT_NEAR(*sim.metrics().min_robot_separation_m, sep, 1e-9) << "step " << step;
    ASSERT_NEAR(*sim.metrics().min_obstacle_clearance_m, clear, 1e-9) << "step " << step;
  }
}

TEST(SimulationMetrics, SparseRobotsStillGetTheirExactSeparation) {
  std::vector<RobotSetup> robots;
  for (int i = 0; i < 300; ++i)
    robots.push_back(robot_at({{40.0 * i, 25.0 * (i % 7)}, 0.0}, std::make_unique<Constant>(0.0, 0.0)));
  Simulation sim(world::World{}, std::move(robots), SimConfig{});
  // The nearest pair: ids 0 and 7 are 280 m apart along x and 0 in y; ids i
  // and i+1 are 40 m along x and 25 m in y (or 150 m back): 47.17 m.
  EXPECT_NEAR(*sim.metrics().min_robot_separation_m, std::hypot(40.0, 25.0) - 0.38, 1e-9);
}

TEST(SimulationCommunication, RobotsWithinTheRadiusAreToldEachOthersFootprints) {
  struct Spy final : control::Controller {
    std::vector<geometry::Circle>* seen;
    explicit Spy(std::vector<geometry::Circle>* s) : seen(s) {}
    control::Command decide(const control::Observation& obs) override {
      *seen = obs.teammates;
      return {};
    }
    std::string_view type() const override { return "spy"; }
  };
  std::vector<geometry::Circle> seen;
  std::vector<RobotSetup> robots;
  robots.push_back(robot_at({{0, 0}, 0.0}, std::make_unique<Spy>(&seen)));
  robots.push_back(robot_at({{1.5, 0}, 0.0}, std::make_unique<Constant>(0.0, 0.0)));
  robots.push_back(robot_at({{0, 2.5}, 0.0}, std::make_unique<Constant>(0.0, 0.0)));
  SimConfig cfg;
  cfg.communication_radius_m = 2.0;
  Simulation sim(world::World{}, std::move(robots), cfg);
  sim.step();
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].center, (Vec2{1.5, 0}));
  EXPECT_DOUBLE_EQ(seen[0].radius, 0.19);
}

// A plant of the user's own: robots that go exactly where they are told,
// through walls and one another, and read a fixed range on every sensor.
struct ScriptedPlant final : plant::Plant {
  double range_m = 1.5;
  std::vector<std::size_t> sensed;  // robot ids, in the order asked
  int stops = 0;
  void sense(std::size_t id, std::span<robot::RangeReading> out, int /*worker*/) override {
    sensed.push_back(id);
    for (robot::RangeReading& r : out) r = {range_m, true};
  }
  void act(std::span<const robot::Twist> commands, double dt, const plant::Motion& motion) override {
    for (std::size_t id = 0; id < commands.size(); ++id) {
      motion.poses[id] = robot::integrate_arc(motion.poses[id], commands[id], dt);
      motion.executed[id] = {0.5 * commands[id].v, commands[id].omega};  // a plant may report other than told
    }
  }
  void stop() noexcept override { ++stops; }
};

TEST(SimulationPlant, AGivenPlantSensesAndMovesTheRobotsAndTheLoopJudgesItsContacts) {
  struct Spy final : control::Controller {
    double* seen;
    explicit Spy(double* s) : seen(s) {}
    control::Command decide(const control::Observation& obs) override {
      *seen = obs.ranges.front().range_m;
      return {0.5, 0.0};
    }
    std::string_view type() const override { return "spy"; }
  };
  double seen = 0.0;
  std::vector<RobotSetup> robots;
  // Robot 0 drives at robot 1, which stands; robot 2 has no controller.
  robots.push_back(robot_at({{0, 0}, 0.0}, std::make_unique<Spy>(&seen)));
  robots.push_back(robot_at({{0.6, 0}, 0.0}, std::make_unique<Constant>(0.0, 0.0)));
  robots.push_back(robot_at({{0, 0.7}, 0.0}, nullptr));
  SimConfig cfg;
  cfg.max_time_s = 2.0;
  cfg.stop = StopCondition::max_time;
  auto owned = std::make_unique<ScriptedPlant>();
  ScriptedPlant& plant = *owned;
  Simulation sim(box_world(1.0), std::move(robots), cfg, std::move(owned));
  EXPECT_FALSE(sim.simulated());
  EXPECT_EQ(&sim.plant(), &plant);
  sim.step();
  // Only the robots it controls are sensed, and the controller got what the plant read.
  EXPECT_EQ(std::count(plant.sensed.begin(), plant.sensed.end(), 2u), 0);
  EXPECT_EQ(plant.sensed.size(), 2u);
  EXPECT_DOUBLE_EQ(seen, 1.5);
  EXPECT_DOUBLE_EQ(sim.readings(0)[0].range_m, 1.5);
  // The poses and the twists are the plant's.
  EXPECT_NEAR(sim.poses()[0].position.x, 0.5 * cfg.dt_s, kTol);
  EXPECT_DOUBLE_EQ(sim.executed()[0].v, 0.25);
  EXPECT_EQ(sim.rays_cast(), 0u);
  while (!sim.done()) sim.step();
  // Robot 0 was let through robot 1 and then the wall: one contact of
  // each, judged from the poses, each counted when it began.
  EXPECT_EQ(sim.metrics().robots[0].robot_collisions, 1);
  EXPECT_EQ(sim.metrics().robots[1].robot_collisions, 1);
  EXPECT_EQ(sim.metrics().robots[0].obstacle_collisions, 1);
  EXPECT_EQ(sim.metrics().robots[2].obstacle_collisions + sim.metrics().robots[2].robot_collisions, 0);
  EXPECT_GT(sim.poses()[0].position.x, 1.0 - 0.19);
  // The loop stops the plant when the run ends.
  EXPECT_EQ(plant.stops, 1);
}

TEST(SimulationPlant, APlantThatReportsWhatCannotBeEndsTheRunWithEveryRobotStopped) {
  struct Broken final : plant::Plant {
    int stops = 0;
    void sense(std::size_t, std::span<robot::RangeReading> out, int) override {
      for (robot::RangeReading& r : out) r = {1.0, false};
    }
    int acts = 0;
    void act(std::span<const robot::Twist>, double, const plant::Motion& motion) override {
      motion.poses[0].theta = 7.0;  // not wrapped: the loop wraps it
      if (++acts == 2) motion.poses[1].position.y = std::numeric_limits<double>::quiet_NaN();
    }
    void stop() noexcept override { ++stops; }
  };
  std::vector<RobotSetup> robots;
  robots.push_back(robot_at({{0, 0}, 0.0}, std::make_unique<Constant>(0.1, 0.0)));
  robots.push_back(robot_at({{1, 0}, 0.0}, std::make_unique<Constant>(0.1, 0.0)));
  robots[1].name = "second";
  auto owned = std::make_unique<Broken>();
  Broken& plant = *owned;
  Simulation sim(box_world(3.0), std::move(robots), SimConfig{}, std::move(owned));
  sim.step();
  EXPECT_DOUBLE_EQ(sim.poses()[0].theta, geometry::wrap_angle(7.0));
  EXPECT_EQ(plant.stops, 0);
  try {
    sim.step();
    FAIL() << "a NaN pose was accepted";
  } catch (const plant::LinkLost& e) {
    EXPECT_NE(std::string(e.what()).find("second"), std::string::npos) << e.what();
  }
  EXPECT_EQ(plant.stops, 1);
}

TEST(SimulationPlant, TheSimulatedRobotsAreThePlantWhenNoneIsGiven) {
  std::vector<RobotSetup> robots;
  robots.push_back(robot_at({{0, 0}, 0.0}, std::make_unique<Constant>(0.3, 0.0)));
  Simulation sim(box_world(2.0), std::move(robots), SimConfig{});
  EXPECT_TRUE(sim.simulated());
  EXPECT_TRUE(sim.plant().reports_contacts());
  sim.step();
  EXPECT_GT(sim.rays_cast(), 0u);
  EXPECT_EQ(sim.readings(0).size(), sim.model(0).sensors.size());
}

}  // namespace
}  // namespace formation::sim

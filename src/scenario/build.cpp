// From a validated scenario to the simulation it describes: the robots with
// their models, roles and controllers, and the run-wide settings.

#include <memory>
#include <vector>

#include "formation/control/apf.hpp"
#include "formation/control/leader_follower.hpp"
#include "formation/control/self_organizing.hpp"
#include "formation/control/velocity_potential.hpp"
#include "formation/scenario/scenario.hpp"

namespace formation::scenario {

std::unique_ptr<sim::Simulation> make_simulation(const Scenario& s) { return make_simulation(s, nullptr); }

std::vector<sim::RobotSetup> make_robots(const Scenario& s) {
  std::vector<sim::RobotSetup> robots;
  robots.reserve(s.robots.size());
  // One model per noise level, shared by the robots that have it.
  std::vector<std::shared_ptr<const robot::RobotModel>> models;
  auto model_for = [&models](double noise_sd) {
    for (const auto& m : models) {
      if (!m->sensors.empty() && m->sensors.front().noise_sd_m == noise_sd) return m;
    }
    robot::RobotModel m = robot::x80();
    for (robot::RangeSensorSpec& sensor : m.sensors) sensor.noise_sd_m = noise_sd;
    models.push_back(std::make_shared<const robot::RobotModel>(std::move(m)));
    return models.back();
  };
  for (const RobotSpec& r : s.robots) {
    sim::RobotSetup setup;
    setup.name = r.name;
    setup.model = {};
    setup.shared_model = model_for(r.range_noise_sd_m);
    setup.pose = r.pose;
    setup.goal = r.goal;
    const std::size_t id = robots.size();
    if (s.controller.type == ControllerType::leader_follower && s.formation) {
      const bool leader = id == s.sim.leader;
      setup.role = leader ? sim::Role::leader : sim::Role::follower;
      if (!leader) {
        setup.controller =
            std::make_unique<control::FormationFollower>(s.controller.follower, s.controller.velocity_potential);
      } else if (s.formation->leader_motion) {
        setup.controller = std::make_unique<control::PrescribedMotion>(s.formation->leader_motion->v,
                                                                       s.formation->leader_motion->omega);
      } else {
        setup.controller = std::make_unique<control::VelocityPotential>(s.controller.velocity_potential);
      }
    } else if (s.controller.type == ControllerType::apf) {
      setup.controller = std::make_unique<control::Apf>(s.controller.apf);
    } else if (s.controller.type == ControllerType::self_organizing) {
      setup.role = sim::Role::member;
      setup.controller =
          std::make_unique<control::SelfOrganizing>(s.controller.velocity_potential, s.controller.self_organizing);
    } else {
      setup.controller = std::make_unique<control::VelocityPotential>(s.controller.velocity_potential);
    }
    robots.push_back(std::move(setup));
  }
  return robots;
}

sim::SimConfig make_config(const Scenario& s) {
  sim::SimConfig config = s.sim;
  if (s.controller.type == ControllerType::leader_follower && s.formation) config.formation = s.formation->params;
  if (s.controller.type == ControllerType::self_organizing &&
      s.controller.self_organizing.neighbours == control::NeighbourSource::communicated) {
    config.communication_radius_m = s.controller.self_organizing.communication_radius;
  }
  return config;
}

std::unique_ptr<sim::Simulation> make_simulation(const Scenario& s, std::unique_ptr<plant::Plant> plant) {
  if (plant) return std::make_unique<sim::Simulation>(s.make_world(), make_robots(s), make_config(s), std::move(plant));
  return std::make_unique<sim::Simulation>(s.make_world(), make_robots(s), make_config(s));
}

}  // namespace formation::scenario

#include "formation/io/metrics_json.hpp"

#include <fmt/format.h>

#include <cassert>
#include <nlohmann/json.hpp>

#include "formation/io/atomic_file.hpp"
#include "io/run_id.hpp"

namespace formation::io {

namespace {
nlohmann::json optional_number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json angle_deg(const formation::ShapeState& s) {
  return s.kind == formation::ShapeKind::v ? nlohmann::json(s.angle_rad * 180.0 / geometry::kPi)
                                           : nlohmann::json(nullptr);
}

nlohmann::json formation_json(const formation::Team& team, const sim::FormationMetrics& m) {
  nlohmann::json f;
  const formation::FormationParams& p = team.params();
  f["shape"] = std::string(to_string(p.shape));
  f["reference"] = p.reference == formation::Reference::leader ? "leader" : "predecessor";
  f["leader"] = team.leader();
  f["settle_time"] = p.settle_time_s;
  f["rms_error"] = m.rms_error_m();
  f["max_error"] = m.max_error_m;
  f["final_error"] = m.final_error_m;
  f["team_arrived"] = m.team_arrival_time_s.has_value();
  f["team_arrival_time"] = optional_number(m.team_arrival_time_s);
  f["error_samples"] = m.samples;
  nlohmann::json events = nlohmann::json::array();
  for (const formation::Reconfiguration& e : team.reconfigurations()) {
    events.push_back({{"time", e.time_s},
                      {"from", std::string(to_string(e.from.kind))},
                      {"to", std::string(to_string(e.to.kind))},
                      {"from_angle_deg", angle_deg(e.from)},
                      {"to_angle_deg", angle_deg(e.to)},
                      {"why", e.why}});
  }
  f["reconfigurations"] = std::move(events);
  return f;
}
}  // namespace

std::string metrics_json_text(const sim::Simulation& sim, const std::string& scenario_name, const RunInfo& info) {
  assert(info.robots.size() == sim.robot_count());
  const sim::RunMetrics& m = sim.metrics();
  nlohmann::json j;
  // What made the run, where and when.
  j["version"] = info.version;
  j["commit"] = info.commit;
  j["backend"] = info.backend;
  j["threads"] = info.threads;
  j["host"] = info.host;
  j["start_time"] = info.start_time;
  j["run_id"] = info.run_id;
  if (info.trajectory_bytes) {
    j["trajectory_bytes"] = *info.trajectory_bytes;
    j["trajectory_crc32"] = crc32_text(info.trajectory_crc32);
  }
  j["scenario"] = scenario_name;
  j["controller"] = std::string(sim.controller_type());
  j["seed"] = sim.config().seed;
  j["dt"] = sim.config().dt_s;
  j["steps"] = sim.tick();
  j["sim_time"] = sim.time();
  j["wall_time"] = info.wall_time_s;
  j["stop_reason"] = sim.stop_reason() ? std::string(to_string(*sim.stop_reason())) : std::string("running");
  const std::size_t with_goal = sim.goal_count();
  j["all_arrived"] = with_goal > 0 && m.arrived_count == with_goal;
  j["arrived_count"] = m.arrived_count;
  j["obstacle_collisions"] = m.obstacle_collisions;
  j["robot_collisions"] = m.robot_collisions;
  j["min_obstacle_clearance"] = optional_number(m.min_obstacle_clearance_m);
  j["min_robot_separation"] = optional_number(m.min_robot_separation_m);
  j["rays_cast"] = sim.rays_cast();
  j["state_hash"] = fmt::format("{:016x}", sim.state_hash());
  nlohmann::json robots = nlohmann::json::array();
  for (std::size_t id = 0; id < sim.robot_count(); ++id) {
    const sim::RobotMetrics& r = m.robots[id];
    const robot::RobotModel& model = sim.model(id);
    nlohmann::json rj;
    rj["id"] = id;
    rj["name"] = sim.name(id);
    rj["role"] = std::string(sim::to_string(sim.role(id)));
    rj["radius"] = model.radius_m;
    // What the controller ran with (the drive's own where it has none);
    // the drive's limits apart, which bound what is carried out.
    const std::optional<control::CommandLimits> limits = sim.command_limits(id);
    rj["v_max"] = limits ? limits->v_max_mps : model.v_max_mps;
    rj["omega_max"] = limits ? limits->omega_max_radps : model.omega_max_radps;
    rj["drive_v_max"] = model.v_max_mps;
    rj["drive_omega_max"] = model.omega_max_radps;
    if (!info.robots[id].address.empty()) rj["address"] = info.robots[id].address;
    rj["arrived"] = r.arrived;
    rj["arrival_time"] = optional_number(r.arrival_time_s);
    rj["path_length"] = r.path_length_m;
    // How much farther than the shortest way it drove; unknown without a
    // shortest way, or with one of zero length (it started at its goal).
    const std::optional<double>& shortest = info.robots[id].shortest_path_m;
    rj["shortest_path"] = optional_number(shortest);
    rj["path_ratio"] =
        shortest && *shortest > 0.0 ? nlohmann::json(r.path_length_m / *shortest) : nlohmann::json(nullptr);
    rj["obstacle_collisions"] = r.obstacle_collisions;
    rj["robot_collisions"] = r.robot_collisions;
    const geometry::Pose2& p = sim.poses()[id];
    rj["final_pose"] = {p.position.x, p.position.y, p.theta};
    robots.push_back(std::move(rj));
  }
  j["robots"] = std::move(robots);
  if (info.backend != "sim") {
    nlohmann::json addresses = nlohmann::json::array();
    for (const RobotRunInfo& r : info.robots) addresses.push_back(r.address);
    j["addresses"] = std::move(addresses);
  }
  if (const formation::Team* team = sim.team(); team && m.formation)
    j["formation"] = formation_json(*team, *m.formation);
  // Written last by a run, and whole or not at all: its presence says every
  // other file of the run is written.
  j["complete"] = true;
  // Names are checked UTF-8 at load; replace keeps a stray byte from costing the whole file.
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + '\n';
}

void write_metrics_json(const sim::Simulation& sim, const std::string& scenario_name, const RunInfo& info,
                        const std::string& path) {
  write_file_atomically(path, metrics_json_text(sim, scenario_name, info));
}

}  // namespace formation::io

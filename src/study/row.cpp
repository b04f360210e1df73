#include "formation/study/row.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "formation/io/text.hpp"
#include "study/stats.hpp"

namespace formation::study {

using io::csv_field;

using json = nlohmann::ordered_json;

Outcome measure(const scenario::Scenario& scn, const sim::Simulation& sim) {
  const sim::RunMetrics& m = sim.metrics();
  Outcome o;
  o.stop_reason = sim.stop_reason() ? std::string(to_string(*sim.stop_reason())) : std::string("running");
  o.robots = sim.robot_count();
  o.with_goal = sim.goal_count();
  o.arrived = m.arrived_count;
  o.all_arrived = o.with_goal > 0 && o.arrived == o.with_goal;
  if (const formation::Team* team = sim.team(); team && sim.goal(team->leader())) {
    o.leader_arrived = m.robots[team->leader()].arrived;
    o.team_arrived = m.formation && m.formation->team_arrival_time_s.has_value();
  }
  o.sim_time_s = sim.time();
  o.steps = sim.tick();
  if (o.team_arrived) {
    if (*o.team_arrived) o.time_to_arrive_s = *m.formation->team_arrival_time_s;
  } else if (o.all_arrived) {
    double last = 0.0;
    for (const sim::RobotMetrics& r : m.robots) {
      if (r.arrival_time_s) last = std::max(last, *r.arrival_time_s);
    }
    o.time_to_arrive_s = last;
  }
  std::vector<double> paths;
  for (const sim::RobotMetrics& r : m.robots) paths.push_back(r.path_length_m);
  if (!paths.empty()) {
    o.path_median_m = *quantile(paths, 0.5);
    o.path_max_m = *std::max_element(paths.begin(), paths.end());
  }
  if (scn.robots.size() == 1 && scn.robots[0].shortest_path_m && *scn.robots[0].shortest_path_m > 0.0) {
    o.path_ratio = m.robots[0].path_length_m / *scn.robots[0].shortest_path_m;
  }
  o.obstacle_collisions = m.obstacle_collisions;
  o.robot_collisions = m.robot_collisions;
  o.min_clearance_m = m.min_obstacle_clearance_m;
  o.min_separation_m = m.min_robot_separation_m;
  return o;
}

Row make_row(const SweepSpec& spec, const RunPlan& run, const LoadedRun& loaded, Outcome outcome) {
  Row r;
  r.index = run.index;
  r.key = run.key;
  r.group = run.group;
  r.world = spec.worlds[run.world].label;
  r.world_params = loaded.world_values;
  r.seed = run.seed;
  r.controller = spec.controllers[run.controller].name;
  r.grid = run.grid;
  r.draw = run.draw;
  r.drawn = run.drawn;
  for (const Setting& s : run.settings) {
    if (s.key != "seed") r.overrides.emplace_back(s.key, s.value);
  }
  r.outcome = std::move(outcome);
  return r;
}

namespace {

json pairs_json(const std::vector<std::pair<std::string, std::string>>& p) {
  json a = json::array();
  for (const auto& [k, v] : p) a.push_back(json::array({k, v}));
  return a;
}

std::vector<std::pair<std::string, std::string>> pairs_from(const json& a) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const json& kv : a) out.emplace_back(kv.at(0).get<std::string>(), kv.at(1).get<std::string>());
  return out;
}

template <class T>
json optional_json(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

template <class T>
std::optional<T> optional_from(const json& j) {
  if (j.is_null()) return std::nullopt;
  return j.get<T>();
}

}  // namespace

std::string to_json_line(const Row& row) {
  const Outcome& o = row.outcome;
  // The settings as key-value pairs in order, not an object: the order is
  // their meaning (a later one wins), and keys may repeat.
  json j = {{"index", row.index},
            {"key", row.key},
            {"group", row.group},
            {"world", row.world},
            {"world_params",
             [&] {
               json params = json::object();
               for (const auto& [k, v] : row.world_params) params[k] = v;
               return params;
             }()},
            {"seed", row.seed},
            {"controller", row.controller},
            {"grid", pairs_json(row.grid)},
            {"draw", optional_json(row.draw)},
            {"drawn", pairs_json(row.drawn)},
            {"overrides", pairs_json(row.overrides)},
            {"stop_reason", o.stop_reason},
            {"robots", o.robots},
            {"with_goal", o.with_goal},
            {"arrived", o.arrived},
            {"all_arrived", o.all_arrived},
            {"leader_arrived", optional_json(o.leader_arrived)},
            {"team_arrived", optional_json(o.team_arrived)},
            {"sim_time", o.sim_time_s},
            {"steps", o.steps},
            {"wall_time", o.wall_time_s},
            {"time_to_arrive", optional_json(o.time_to_arrive_s)},
            {"path_median", o.path_median_m},
            {"path_max", o.path_max_m},
            {"path_ratio", optional_json(o.path_ratio)},
            {"obstacle_collisions", o.obstacle_collisions},
            {"robot_collisions", o.robot_collisions},
            {"min_clearance", optional_json(o.min_clearance_m)},
            {"min_separation", optional_json(o.min_separation_m)}};
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::optional<Row> parse_json_line(std::string_view line) {
  try {
    const json j = json::parse(line);
    Row r;
    r.index = j.at("index").get<std::size_t>();
    r.key = j.at("key").get<std::string>();
    r.group = j.at("group").get<std::string>();
    r.world = j.at("world").get<std::string>();
    for (const auto& [k, v] : j.at("world_params").items()) r.world_params.emplace_back(k, v.get<double>());
    r.seed = j.at("seed").get<std::uint64_t>();
    r.controller = j.at("controller").get<std::string>();
    r.grid = pairs_from(j.at("grid"));
    r.draw = optional_from<std::size_t>(j.at("draw"));
    r.drawn = pairs_from(j.at("drawn"));
    r.overrides = pairs_from(j.at("overrides"));
    Outcome& o = r.outcome;
    o.stop_reason = j.at("stop_reason").get<std::string>();
    o.robots = j.at("robots").get<std::size_t>();
    o.with_goal = j.at("with_goal").get<std::size_t>();
    o.arrived = j.at("arrived").get<std::size_t>();
    o.all_arrived = j.at("all_arrived").get<bool>();
    o.leader_arrived = optional_from<bool>(j.at("leader_arrived"));
    // Rows from before team_arrived was measured have none.
    if (j.contains("team_arrived")) o.team_arrived = optional_from<bool>(j.at("team_arrived"));
    o.sim_time_s = j.at("sim_time").get<double>();
    o.steps = j.at("steps").get<std::int64_t>();
    o.wall_time_s = j.at("wall_time").get<double>();
    o.time_to_arrive_s = optional_from<double>(j.at("time_to_arrive"));
    o.path_median_m = j.at("path_median").get<double>();
    o.path_max_m = j.at("path_max").get<double>();
    o.path_ratio = optional_from<double>(j.at("path_ratio"));
    o.obstacle_collisions = j.at("obstacle_collisions").get<std::int64_t>();
    o.robot_collisions = j.at("robot_collisions").get<std::int64_t>();
    o.min_clearance_m = optional_from<double>(j.at("min_clearance"));
    o.min_separation_m = optional_from<double>(j.at("min_separation"));
    return r;
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

namespace {

template <class T>
std::string opt_text(const std::optional<T>& v) {
  if (!v) return "";
  if constexpr (std::is_same_v<T, bool>) {
    return *v ? "true" : "false";
  } else {
    return fmt::format("{}", *v);
  }
}

constexpr const char* kOutcomeColumns =
    "stop_reason,robots,with_goal,arrived,all_arrived,leader_arrived,team_arrived,sim_time,steps,wall_time,"
    "time_to_arrive,path_median,path_max,path_ratio,obstacle_collisions,robot_collisions,min_clearance,min_separation";

}  // namespace

std::string value_of(const std::vector<std::pair<std::string, std::string>>& settings, const std::string& key) {
  for (const auto& [k, v] : settings) {
    if (k == key) return v;
  }
  return "";
}

std::string csv_header(const std::vector<std::string>& grid_keys, const std::vector<std::string>& draw_keys) {
  std::string h = "index,key,group,world,world_params,seed,controller";
  for (const auto& k : grid_keys) h += "," + csv_field("grid." + k);
  h += ",draw";
  for (const auto& k : draw_keys) h += "," + csv_field("draw." + k);
  return h + ",overrides," + kOutcomeColumns + "\n";
}

std::string csv_line(const Row& row, const std::vector<std::string>& grid_keys,
                     const std::vector<std::string>& draw_keys) {
  std::string params;
  for (const auto& [k, v] : row.world_params) params += fmt::format("{}{}={}", params.empty() ? "" : ";", k, v);
  std::string l = fmt::format("{},{},{},{},{},{},{}", row.index, row.key, row.group, csv_field(row.world),
                              csv_field(params), row.seed, csv_field(row.controller));
  for (const auto& k : grid_keys) l += "," + csv_field(value_of(row.grid, k));
  l += "," + opt_text(row.draw);
  for (const auto& k : draw_keys) l += "," + csv_field(value_of(row.drawn, k));
  std::string overrides;
  for (const auto& [k, v] : row.overrides) overrides += (overrides.empty() ? "" : ";") + k + "=" + v;
  l += "," + csv_field(overrides);
  const Outcome& o = row.outcome;
  l += fmt::format(",{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", o.stop_reason, o.robots, o.with_goal,
                   o.arrived, o.all_arrived ? "true" : "false", opt_text(o.leader_arrived), opt_text(o.team_arrived),
                   o.sim_time_s, o.steps, o.wall_time_s, opt_text(o.time_to_arrive_s), o.path_median_m, o.path_max_m,
                   opt_text(o.path_ratio), o.obstacle_collisions, o.robot_collisions, opt_text(o.min_clearance_m),
                   opt_text(o.min_separation_m));
  return l;
}

}  // namespace formation::study

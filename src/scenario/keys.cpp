#include "formation/scenario/keys.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <string_view>
#include <utility>

#include "formation/control/param_table.hpp"
#include "formation/formation/param_table.hpp"
#include "formation/scenario/scenario.hpp"
#include "formation/world/occupancy_map.hpp"
#include "sim/config_table.hpp"

namespace formation::scenario {

namespace {

// The rows of a parameter table under `section`, defaults from P{}.
template <class P>
void add_fields(std::vector<KeyInfo>& out, const std::string& section, std::span<const control::ParamField<P>> fields,
                std::string_view note = {}) {
  const P defaults{};
  for (const auto& f : fields) {
    if (f.key.empty()) continue;  // set from elsewhere, documented there
    const bool flag = std::holds_alternative<bool P::*>(f.member);
    std::string doc(f.doc);
    if (!note.empty()) doc += fmt::format(" ({})", note);
    out.push_back({section + "." + std::string(f.key), f.type_text(), flag ? std::string() : std::string(f.unit),
                   f.value_text(defaults), f.range_text(), std::move(doc)});
  }
}

// A limit as the tables write numbers: 1e6, 4e6, 1e-6.
std::string short_number(double v) {
  std::string t = fmt::format("{:g}", v);
  for (const auto& [from, to] : {std::pair{"e+0", "e"}, std::pair{"e+", "e"}, std::pair{"e-0", "e-"}}) {
    if (const auto at = t.find(from); at != std::string::npos) {
      t.replace(at, std::string_view(from).size(), to);
      break;
    }
  }
  return t;
}

std::vector<KeyInfo> make_keys() {
  const std::string point = "[x, y]";
  const std::string rect = "mapping {min: [x, y], max: [x, y]}";
  std::vector<KeyInfo> k = {
      {"name", "text", "", "the file's stem", "",
       "the scenario's name: a relative path such as thesis/ch8-concave (no '..'); also the default output folder "
       "out/NAME"},
      {"description", "text", "", "", "", "a line about the scenario, shown by list-scenarios"},
      {"seed", "integer", "", "1", ">= 0", "seeds every random choice: group placement, sensor noise"},
      {"sim", "mapping", "", "", "", "the run: step, duration, stop rule"},
  };
  add_fields(k, "sim", sim::sim_fields());
  k.insert(
      k.end(),
      {
          {"world", "mapping", "", "open, unbounded", "", "the static world: walls, obstacles, an occupancy map"},
          {"world.bounds", rect, "m", "none", "min < max", "walls along the rectangle's sides; robots stay inside"},
          {"world.bounds.min", point, "m", "", "", "the lower-left corner"},
          {"world.bounds.max", point, "m", "", "", "the upper-right corner"},
          {"world.obstacles", "list of obstacles", "", "none", "",
           "each item has exactly one of polygon, circle or rect"},
          {"world.obstacles[].polygon", "list of [x, y]", "m", "",
           fmt::format("3 to {} vertices ({} in all polygons), not self-intersecting", kLimits.max_polygon_vertices,
                       short_number(static_cast<double>(kLimits.max_total_vertices))),
           "a simple polygon, its vertices in either order"},
          {"world.obstacles[].circle", "mapping {center, radius}", "", "", "", "a disc"},
          {"world.obstacles[].circle.center", point, "m", "", "", "the disc's centre"},
          {"world.obstacles[].circle.radius", "number", "m", "", "> 0 and <= 1e6", "the disc's radius"},
          {"world.obstacles[].rect", rect, "m", "", "min < max", "an axis-aligned rectangle"},
          {"world.obstacles[].rect.min", point, "m", "", "", "the lower-left corner"},
          {"world.obstacles[].rect.max", point, "m", "", "", "the upper-right corner"},
          {"world.map", "mapping {image, size, origin}", "", "none", "",
           "an occupancy bitmap, as in Stage: dark or opaque pixels are walls (see Maps)"},
          {"world.map.image", "text", "", "",
           fmt::format("a PNG file of at most {} pixels, {} on a side",
                       short_number(static_cast<double>(world::OccupancyMap::kMaxMapPixels)),
                       world::OccupancyMap::kMaxMapSide),
           "the image's path, relative to the scenario file"},
          {"world.map.size", point, "m", "",
           fmt::format("both > 0; cells of at least {} m", short_number(kLimits.min_map_cell_m)),
           "the metres covered by the whole image, width and height"},
          {"world.map.origin", point, "m", "[0, 0]", "", "the world position of the image's lower-left corner"},
          {"goal", "mapping {position, tolerance}", "", "none", "", "the goal of every robot that has none of its own"},
          {"goal.position", point, "m", "", "", "where to go"},
          {"goal.tolerance", "number", "m", "0.1", "> 0", "a robot has arrived when its centre is this close"},
          {"robots", "list of robots", "", "", "at least one",
           "the robots, ids 0, 1, ... in file order, a group's count expanded in place"},
          {"robots[].name", "text", "", "robot1, robot2, ... by id", "unique",
           "the robot's name; a group's members get it with 1, 2, ... appended"},
          {"robots[].model", "x80", "", "x80", "", "the robot model: the Dr Robot X80 (0.19 m radius, 6 sonars, 7 IR)"},
          {"robots[].pose", "[x, y, yaw]", "m, m, deg", "",
           fmt::format("x, y within +-{}; yaw within +-{}", short_number(kLimits.max_coordinate_m),
                       short_number(kLimits.max_yaw_deg)),
           "a single robot's start pose (required unless count is given)"},
          {"robots[].goal", "mapping {position, tolerance}", "", "the scenario's goal", "", "the robot's own goal"},
          {"robots[].goal.position", point, "m", "", "", "where this robot goes"},
          {"robots[].goal.tolerance", "number", "m", "0.1", "> 0", "its arrival distance"},
          {"robots[].count", "integer", "", "",
           fmt::format(">= 1; at most {} robots in all", short_number(static_cast<double>(kLimits.max_robots))),
           "a group of this many robots, placed at random in region, no two overlapping, none touching an obstacle"},
          {"robots[].region", rect, "m", "", "min < max", "where a group's robots are placed (required with count)"},
          {"robots[].region.min", point, "m", "", "", "the region's lower-left corner"},
          {"robots[].region.max", point, "m", "", "", "the region's upper-right corner"},
          {"robots[].yaw", "number | random", "deg", "random",
           fmt::format("within +-{}", short_number(kLimits.max_yaw_deg)),
           "a group's heading: every member the same, or random"},
          {"robots[].range_noise_sd", "number", "m", "0", ">= 0 and <= 10",
           "Gaussian noise on every range reading, seeded by the scenario's seed"},
          {"robots[].shortest_path", "number", "m", "unknown",
           fmt::format(">= 0 and <= {}", short_number(kMaxShortestPathM)),
           "the length of the shortest way from a single robot's start to its goal for its footprint, as `formation "
           "new` "
           "certifies it; metrics.json's path_ratio divides the path driven by it"},
          {"controller", "mapping", "", "", "", "the robots' controller and its parameters"},
          {"controller.type", "velocity_potential | apf | leader_follower | self_organizing", "", "velocity_potential",
           "", "which controller drives the robots (docs/controllers.md)"},
          {"controller.params", "mapping", "", "", "",
           "the navigator's parameters: velocity_potential's (also the leader's and the followers' avoidance with "
           "leader_follower, the members' with self_organizing) or apf's"},
      });
  add_fields(k, "controller.params", control::velocity_potential_fields(),
             "velocity_potential, leader_follower, self_organizing");
  // The APF's keys that the velocity potential has too (v_max, omega_max)
  // are listed once, under the first.
  const std::size_t vp_end = k.size();
  std::vector<KeyInfo> apf;
  add_fields(apf, "controller.params", control::apf_fields(), "apf");
  for (KeyInfo& a : apf) {
    auto same = std::find_if(k.begin(), k.begin() + static_cast<std::ptrdiff_t>(vp_end),
                             [&](const KeyInfo& e) { return e.path == a.path; });
    if (same != k.begin() + static_cast<std::ptrdiff_t>(vp_end)) {
      same->doc += fmt::format("; with apf: {} (default {})", a.doc, a.default_value);
    } else {
      k.push_back(std::move(a));
    }
  }
  k.push_back({"controller.follower", "mapping", "", "", "", "the followers' law and safety (leader_follower)"});
  add_fields(k, "controller.follower", control::leader_follower_fields());
  add_fields(k, "controller", control::self_organizing_fields(), "self_organizing");
  k.push_back({"formation", "mapping", "", "", "",
               "the team of a leader_follower controller: every robot but the leader follows"});
  k.push_back({"formation.leader", "text", "", "the first robot", "", "the leader: a robot's name, or its id"});
  add_fields(k, "formation", formation::formation_fields());
  k.insert(k.end(),
           {
               {"formation.leader_motion", "mapping {v, omega_deg}", "", "none (the leader navigates to its goal)", "",
                "a prescribed leader: constant speed and turn rate (the thesis' straight and circling leaders)"},
               {"formation.leader_motion.v", "number", "m/s", "0", ">= -10 and <= 10", "the leader's speed"},
               {"formation.leader_motion.omega_deg", "number", "deg/s", "0", ">= -3600 and <= 3600", "its turn rate"},
           });
  return k;
}

}  // namespace

const std::vector<KeyInfo>& scenario_keys() {
  // Built once from the tables, which are constant.
  static const std::vector<KeyInfo> keys = make_keys();
  return keys;
}

std::vector<std::string> keys_of(std::string_view section) {
  std::vector<std::string> out;
  const std::string prefix = section.empty() ? std::string() : std::string(section) + ".";
  for (const KeyInfo& k : scenario_keys()) {
    if (!k.path.starts_with(prefix)) continue;
    const std::string rest = k.path.substr(prefix.size());
    if (rest.empty() || rest.find('.') != std::string::npos) continue;
    // A list's items are "section[]"; the list key itself is a key of the section.
    std::string name = rest.ends_with("[]") ? rest.substr(0, rest.size() - 2) : rest;
    if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(std::move(name));
  }
  assert(!out.empty());
  return out;
}

}  // namespace formation::scenario

#include "formation/scenario/writer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "formation/control/param_table.hpp"
#include "formation/geometry/angle.hpp"

namespace formation::scenario {

namespace {

using geometry::Vec2;

// fmt writes a double as the shortest decimal that reads back as the same
// double, which is what makes the file exact.
std::string point(Vec2 p) { return fmt::format("[{}, {}]", p.x, p.y); }

std::string goal_text(const sim::Goal& g) {
  return fmt::format("{{position: {}, tolerance: {}}}", point(g.position), g.tolerance_m);
}

bool same_goal(const std::optional<sim::Goal>& a, const std::optional<sim::Goal>& b) {
  if (!a || !b) return !a && !b;
  return a->position == b->position && a->tolerance_m == b->tolerance_m;
}

// A YAML double-quoted scalar.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\x{:02x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// The parameters that differ from a default-constructed P, as "key: value" items.
template <class P>
std::string changed_params(const P& p, std::span<const control::ParamField<P>> fields) {
  // Static: on a local, GCC 12 reports a false maybe-uninitialized read
  // through the bool member pointers of ApfParams, which has no bools.
  static const P defaults{};
  std::string out;
  for (const auto& f : fields) {
    if (!f.is_scalar_key()) continue;
    const std::string value = f.value_text(p);
    if (value != f.value_text(defaults)) out += fmt::format("{}{}: {}", out.empty() ? "" : ", ", f.key, value);
  }
  return out;
}

}  // namespace

std::string to_yaml(const Scenario& s, const YamlOptions& options) {
  if (s.formation || s.controller.type == "leader_follower") {
    throw std::invalid_argument("to_yaml does not write formations (controller leader_follower)");
  }
  if (s.map && options.map_image.empty()) throw std::invalid_argument("to_yaml: a map needs options.map_image");
  std::string out;
  for (const std::string& c : options.comments) out += c.empty() ? "#\n" : "# " + c + "\n";
  if (!s.name.empty()) out += fmt::format("name: {}\n", quoted(s.name));
  if (!s.description.empty()) out += fmt::format("description: {}\n", quoted(s.description));
  out += fmt::format("seed: {}\n", s.seed);
  out += fmt::format("sim: {{dt: {}, max_time: {}, stop: {}}}\n", s.sim.dt_s, s.sim.max_time_s,
                     sim::to_string(s.sim.stop));
  if (s.bounds || !s.polygons.empty() || !s.circles.empty() || s.map) {
    out += "world:\n";
    if (s.bounds) out += fmt::format("  bounds: {{min: {}, max: {}}}\n", point(s.bounds->min), point(s.bounds->max));
    if (!s.polygons.empty() || !s.circles.empty()) {
      out += "  obstacles:\n";
      for (const geometry::Polygon& p : s.polygons) {
        out += "    - polygon: [";
        for (std::size_t i = 0; i < p.size(); ++i) out += (i ? ", " : "") + point(p.vertices()[i]);
        out += "]\n";
      }
      for (const geometry::Circle& c : s.circles) {
        out += fmt::format("    - circle: {{center: {}, radius: {}}}\n", point(c.center), c.radius);
      }
    }
    if (s.map) {
      out += fmt::format("  map: {{image: {}, size: {}, origin: {}}}\n", quoted(options.map_image),
                         point(s.map->size()), point(s.map->origin()));
    }
  }
  if (s.goal) out += fmt::format("goal: {}\n", goal_text(*s.goal));
  out += "robots:\n";
  for (std::size_t id = 0; id < s.robots.size(); ++id) {
    const RobotSpec& r = s.robots[id];
    std::string item;
    if (r.name != fmt::format("robot{}", id + 1)) item += fmt::format("name: {}, ", quoted(r.name));
    if (r.model != "x80") item += fmt::format("model: {}, ", quoted(r.model));
    // Millionths of a degree: a yaw typed in degrees comes back exactly.
    const double yaw_deg = std::round(geometry::rad_to_deg(r.pose.theta) * 1e6) / 1e6;
    item += fmt::format("pose: [{}, {}, {}]", r.pose.position.x, r.pose.position.y, yaw_deg);
    if (r.goal && !same_goal(r.goal, s.goal)) item += ", goal: " + goal_text(*r.goal);
    if (r.range_noise_sd_m != 0.0) item += fmt::format(", range_noise_sd: {}", r.range_noise_sd_m);
    out += "  - {" + item + "}\n";
  }
  out += fmt::format("controller:\n  type: {}\n", s.controller.type);
  if (s.controller.type == "self_organizing") {
    const control::SelfOrganizingParams& so = s.controller.self_organizing;
    out += fmt::format("  neighbours: {}\n", so.neighbours == control::NeighbourSource::sensed ? "sensed" : "communicated");
    if (so.neighbours == control::NeighbourSource::communicated)
      out += fmt::format("  communication_radius: {}\n", so.communication_radius);
  }
  const std::string params = s.controller.type == "apf" ? changed_params(s.controller.apf, control::apf_fields())
                                                        : changed_params(s.controller.velocity_potential,
                                                                         control::velocity_potential_fields());
  if (!params.empty()) out += "  params: {" + params + "}\n";
  return out;
}

}  // namespace formation::scenario

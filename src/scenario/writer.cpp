#include "formation/scenario/writer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "formation/control/param_table.hpp"
#include "formation/formation/param_table.hpp"
#include "formation/formation/team.hpp"
#include "formation/geometry/angle.hpp"
#include "sim/config_table.hpp"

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
std::string changed_params(const P& p, const P& defaults, std::span<const control::ParamField<P>> fields) {
  std::string out;
  for (const auto& f : fields) {
    if (!f.is_scalar_key()) continue;
    const std::string value = f.value_text(p);
    if (value != f.value_text(defaults)) out += fmt::format("{}{}: {}", out.empty() ? "" : ", ", f.key, value);
  }
  return out;
}

// An angle in degrees as the file has it: millionths of a degree, so a
// whole number typed in degrees reads back as the same radians.
double degrees(double rad) { return std::round(geometry::rad_to_deg(rad) * 1e6) / 1e6; }

// The formation section: every key the loader reads, so nothing is left to
// a default that might change.
std::string formation_yaml(const Scenario& s) {
  const FormationSpec& f = *s.formation;
  const formation::FormationParams& p = f.params;
  std::string out = "formation:\n";
  out += fmt::format("  leader: {}\n", quoted(s.robots.at(s.sim.leader).name));
  // Every key of the table, so a key added to it is written too.
  for (const auto& field : formation::formation_fields()) {
    if (field.is_scalar_key()) out += fmt::format("  {}: {}\n", field.key, field.value_text(p));
  }
  if (p.shape == formation::ShapeKind::custom) {
    out += "  slots: [";
    for (std::size_t i = 0; i < p.custom.size(); ++i) {
      out += fmt::format("{}[{}, {}]", i ? ", " : "", p.custom[i].rho_d_m, degrees(p.custom[i].alpha_d_rad));
    }
    out += "]\n";
  }
  if (f.leader_motion) {
    out +=
        fmt::format("  leader_motion: {{v: {}, omega_deg: {}}}\n", f.leader_motion->v, degrees(f.leader_motion->omega));
  }
  return out;
}

// A section's keys of `fields` as a flow mapping's items, every one.
template <class P>
std::string all_params(const P& p, std::span<const control::ParamField<P>> fields) {
  std::string out;
  for (const auto& f : fields) {
    if (f.is_scalar_key()) out += fmt::format("{}{}: {}", out.empty() ? "" : ", ", f.key, f.value_text(p));
  }
  return out;
}

}  // namespace

std::string to_yaml(const Scenario& s, const YamlOptions& options) {
  const bool formation = s.controller.type == ControllerType::leader_follower && s.formation;
  if (s.map && options.map_image.empty()) throw std::invalid_argument("to_yaml: a map needs options.map_image");
  std::string out;
  for (const std::string& c : options.comments) out += c.empty() ? "#\n" : "# " + c + "\n";
  if (!s.name.empty()) out += fmt::format("name: {}\n", quoted(s.name));
  if (!s.description.empty()) out += fmt::format("description: {}\n", quoted(s.description));
  out += fmt::format("seed: {}\n", s.seed);
  out += "sim: {" + all_params(s.sim, sim::sim_fields()) + "}\n";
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
    if (r.shortest_path_m) item += fmt::format(", shortest_path: {}", *r.shortest_path_m);
    out += "  - {" + item + "}\n";
  }
  out += fmt::format("controller:\n  type: {}\n", to_string(s.controller.type));
  if (s.controller.type == ControllerType::self_organizing) {
    for (const auto& f : control::self_organizing_fields()) {
      if (f.is_scalar_key()) out += fmt::format("  {}: {}\n", f.key, f.value_text(s.controller.self_organizing));
    }
  }
  // Static: on a local, GCC 12 reports a false maybe-uninitialized read
  // through the bool member pointers of ApfParams, which has no bools.
  static const ControllerSpec any_type{};
  const ControllerSpec type_defaults = controller_defaults(s.controller.type);
  const std::string params = s.controller.type == ControllerType::apf
                                 ? changed_params(s.controller.apf, any_type.apf, control::apf_fields())
                                 : changed_params(s.controller.velocity_potential, type_defaults.velocity_potential,
                                                  control::velocity_potential_fields());
  if (!params.empty()) out += "  params: {" + params + "}\n";
  if (formation) {
    const std::string follower =
        changed_params(s.controller.follower, any_type.follower, control::leader_follower_fields());
    if (!follower.empty()) out += "  follower: {" + follower + "}\n";
    out += formation_yaml(s);
  }
  return out;
}

}  // namespace formation::scenario

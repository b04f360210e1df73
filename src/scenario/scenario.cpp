#include "formation/scenario/scenario.hpp"

#include <fmt/format.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "formation/control/param_table.hpp"
#include "formation/formation/param_table.hpp"
#include "formation/geometry/angle.hpp"
#include "formation/robot/robot_model.hpp"
#include "formation/scenario/keys.hpp"
#include "random/stream.hpp"
#include "scenario/yaml_keys.hpp"
#include "sim/config_table.hpp"
#include "world/disc_grid.hpp"

namespace formation::scenario {

namespace fs = std::filesystem;
using geometry::Circle;
using geometry::Pose2;
using geometry::Rect;
using geometry::Vec2;
using world::DiscGrid;

std::string format(const Diagnostic& d, std::string_view severity) {
  // Always FILE:LINE:COLUMN, so every message has the one shape tools parse.
  const int line = d.line > 0 ? d.line : 1;
  const int column = d.line > 0 ? std::max(d.column, 1) : 1;
  return fmt::format("{}:{}:{}: {}: {}", d.file, line, column, severity, d.message);
}

namespace {
std::string join_messages(const std::vector<Diagnostic>& ds) {
  std::string out;
  for (const Diagnostic& d : ds) {
    if (!out.empty()) out += '\n';
    out += format(d);
  }
  return out;
}
}  // namespace

ScenarioError::ScenarioError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(join_messages(diagnostics)), diagnostics_(std::move(diagnostics)) {}

std::optional<Override> parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) return std::nullopt;
  return Override{text.substr(0, eq), text.substr(eq + 1), {}};
}

world::World Scenario::make_world() const { return world::World(polygons, circles, bounds, map); }

namespace {

std::vector<std::string> split_path(const std::string& key) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(key);
  while (std::getline(in, part, '.')) parts.push_back(part);
  return parts;
}

// No scenario runs for more steps than this (max_time / dt).
constexpr double kMaxTicks = 1e9;
// How many robots the placement errors suggest a free point for: each is a
// search, and a file may put millions of robots in a wall.
constexpr int kMaxFreePointHints = 20;
// The search for a free point: rings this far apart around the point [m],
// out to this many rings (5 m).
constexpr double kFreePointStep = 0.05;
constexpr int kFreePointRings = 100;

// A yaw's range in words.
std::string yaw_range(double max_yaw_deg) { return fmt::format("within +-{:g} degrees", max_yaw_deg); }

// The point nearest p (to within kFreePointStep) where `fits` holds, on
// rings around p, rounded to millimetres and checked again after rounding,
// so the point said is one that fits; nullopt when none is within reach.
template <class Fits>
std::optional<Vec2> nearest_fitting(Vec2 p, const Fits& fits) {
  auto mm = [](double v) { return std::round(v * 1000.0) / 1000.0; };
  for (int k = 1; k <= kFreePointRings; ++k) {
    const double r = k * kFreePointStep;
    const int around = static_cast<int>(std::ceil(geometry::kTwoPi * k));
    for (int j = 0; j < around; ++j) {
      const double a = geometry::kTwoPi * j / around;
      const Vec2 c{mm(p.x + r * std::cos(a)), mm(p.y + r * std::sin(a))};
      if (fits(c)) return c;
    }
  }
  return std::nullopt;
}

bool is_utf8(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    // The lead byte says how many continuation bytes (10xxxxxx) follow.
    const int extra = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xe ? 2 : (c >> 3) == 0x1e ? 3 : -1;
    if (extra < 0 || i + static_cast<std::size_t>(extra) >= s.size() + (extra == 0 ? 1 : 0)) return false;
    for (int k = 1; k <= extra; ++k) {
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return false;
    }
    i += static_cast<std::size_t>(extra) + 1;
  }
  return true;
}

std::string join_list(const std::vector<std::string>& items, std::string_view sep = ", ") {
  std::string out;
  for (const std::string& i : items) out += (out.empty() ? "" : std::string(sep)) + i;
  return out;
}

bool is_index(const std::string& s) {
  return !s.empty() && s.size() < 9 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Reads one scenario, collecting every problem with where it is. Each value
// is read with its dotted path, so a problem in an overridden value is
// reported against the --set that put it there.
class Reader {
 public:
  Reader(std::string file, std::vector<Override> overrides, const Limits& limits)
      : file_(std::move(file)), overrides_(std::move(overrides)), limits_(limits) {}

  const Limits& limits() const { return limits_; }

  std::vector<Diagnostic>& diagnostics() { return diags_; }

  void error(const YAML::Node& node, const std::string& path, const std::string& msg) {
    diags_.push_back(locate(node, path, msg));
  }
  void error_at_file(const std::string& msg) { diags_.push_back({file_, 0, 0, msg}); }
  void warn(const YAML::Node& node, const std::string& path, const std::string& msg) {
    warnings_.push_back(locate(node, path, msg));
  }
  std::vector<Diagnostic>& warnings() { return warnings_; }

  // A value that came from --set is reported against the --set (the last
  // one, which is the one in effect); anything else at its place in the file.
  Diagnostic locate(const YAML::Node& node, const std::string& path, const std::string& msg) const {
    const std::string text = path.empty() ? msg : path + ": " + msg;
    auto where = [](const Override& o) { return o.where(); };
    for (auto o = overrides_.rbegin(); o != overrides_.rend(); ++o) {
      if (path == o->key || path.starts_with(o->key + ".")) return {where(*o), 0, 0, text};
    }
    const YAML::Mark m = node.Mark();
    if (node.IsDefined() && m.line >= 0) return {file_, m.line + 1, m.column + 1, text};
    // A node without a mark was made by a --set below it (seed.x=1 on a
    // file without a seed).
    for (auto o = overrides_.rbegin(); o != overrides_.rend(); ++o) {
      if (o->key.starts_with(path + ".")) return {where(*o), 0, 0, text};
    }
    return {file_, 0, 0, text};
  }

  // A map whose keys must all be in `allowed`.
  bool expect_map(const YAML::Node& n, const std::string& path, const std::vector<std::string>& allowed) {
    return check_mapping_keys(
        n, path, allowed, "a scenario is a mapping of keys (sim, world, goal, robots, ...)",
        [this](const YAML::Node& at, const std::string& p, const std::string& m) { error(at, p, m); });
  }

  static std::string join(const std::string& path, const std::string& key) { return join_key(path, key); }

  // A scalar in quotes ("3", '0.1') is text in YAML: a number or a flag
  // written so is refused, not read as one.
  bool quoted(const YAML::Node& n, const std::string& path, const char* what) {
    if (!n.IsScalar() || n.Tag() != "!") return false;
    error(n, path, fmt::format("expected {}, not text in quotes (write it without the quotes)", what));
    return true;
  }

  std::optional<double> number(const YAML::Node& n, const std::string& path) {
    if (quoted(n, path, "a number")) return std::nullopt;
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
      error(n, path, "expected a finite number");
      return std::nullopt;
    }
    return v;
  }
  // A whole number within [lo, hi]; `what` says what is expected in words.
  template <class Int>
  std::optional<Int> integer(const YAML::Node& n, const std::string& path, Int lo, Int hi, const char* what) {
    if (quoted(n, path, "a whole number")) return std::nullopt;
    Int v{};
    if (!n.IsScalar() || !YAML::convert<Int>::decode(n, v) || v < lo || v > hi) {
      error(n, path, fmt::format("expected {}", what));
      return std::nullopt;
    }
    return v;
  }
  // A number with a range check; `what` says the range in words.
  std::optional<double> number(const YAML::Node& n, const std::string& path, double lo, double hi, bool lo_open,
                               const char* what) {
    auto v = number(n, path);
    if (!v) return v;
    if (*v < lo || *v > hi || (lo_open && *v == lo)) {
      error(n, path, fmt::format("{} must be {}", *v, what));
      return std::nullopt;
    }
    return v;
  }
  std::optional<bool> boolean(const YAML::Node& n, const std::string& path) {
    if (quoted(n, path, "true or false")) return std::nullopt;
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
      error(n, path, "expected true or false");
      return std::nullopt;
    }
    return v;
  }
  std::optional<std::string> string(const YAML::Node& n, const std::string& path) {
    if (!n.IsScalar()) {
      error(n, path, "expected a string");
      return std::nullopt;
    }
    if (!is_utf8(n.Scalar())) {
      error(n, path, "the text is not valid UTF-8");
      return std::nullopt;
    }
    return n.Scalar();
  }
  std::optional<std::string> choice(const YAML::Node& n, const std::string& path,
                                    std::initializer_list<std::string_view> options) {
    return choice(n, path, std::span<const std::string_view>(options.begin(), options.size()));
  }
  std::optional<std::string> choice(const YAML::Node& n, const std::string& path,
                                    std::span<const std::string_view> options) {
    auto s = string(n, path);
    if (!s) return s;
    if (std::find(options.begin(), options.end(), *s) == options.end()) {
      std::string list;
      for (std::string_view o : options) list += (list.empty() ? "" : " | ") + std::string(o);
      error(n, path, fmt::format("'{}' is not one of {}", *s, list));
      return std::nullopt;
    }
    return s;
  }
  std::optional<std::vector<double>> numbers(const YAML::Node& n, const std::string& path, std::size_t count,
                                             const char* what) {
    if (!n.IsSequence() || n.size() != count) {
      error(n, path, fmt::format("expected {}", what));
      return std::nullopt;
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < count; ++i) {
      auto v = number(n[i], path + "." + std::to_string(i));
      if (!v) return std::nullopt;
      out.push_back(*v);
    }
    return out;
  }
  std::optional<Vec2> point(const YAML::Node& n, const std::string& path) {
    auto v = numbers(n, path, 2, "a point [x, y] in metres");
    if (!v) return std::nullopt;
    if (std::abs((*v)[0]) > limits_.max_coordinate_m || std::abs((*v)[1]) > limits_.max_coordinate_m) {
      error(n, path, fmt::format("coordinates must be within +-{:g} m", limits_.max_coordinate_m));
      return std::nullopt;
    }
    return Vec2{(*v)[0], (*v)[1]};
  }
  std::optional<Rect> rect(const YAML::Node& n, const std::string& path) {
    if (!expect_map(n, path, rect_keys_)) return std::nullopt;
    if (!n["min"] || !n["max"]) {
      error(n, path, "needs both min and max");
      return std::nullopt;
    }
    auto lo = point(n["min"], join(path, "min"));
    auto hi = point(n["max"], join(path, "max"));
    if (!lo || !hi) return std::nullopt;
    if (!(lo->x < hi->x && lo->y < hi->y)) {
      error(n, path, "min must be below max in both x and y");
      return std::nullopt;
    }
    return Rect{*lo, *hi};
  }
  std::optional<sim::Goal> goal(const YAML::Node& n, const std::string& path) {
    if (!expect_map(n, path, goal_keys_)) return std::nullopt;
    if (!n["position"]) {
      error(n, path, "needs a position");
      return std::nullopt;
    }
    auto p = point(n["position"], join(path, "position"));
    double tol = 0.1;
    if (n["tolerance"]) {
      auto t = number(n["tolerance"], join(path, "tolerance"), 0.0, 1e9, true, "> 0 (metres)");
      if (!t) return std::nullopt;
      tol = *t;
    }
    if (!p) return std::nullopt;
    return sim::Goal{*p, tol};
  }

  // Reads one key of a parameter table into `out`: a number within the
  // row's range (stored times its scale: degrees to radians), a flag, or
  // one of the row's choices.
  template <class P>
  void field(const YAML::Node& n, const std::string& path, const control::ParamField<P>& f, P& out) {
    if (auto* dm = std::get_if<double P::*>(&f.member)) {
      std::string range = f.range_text();
      if (!f.unit.empty()) range += fmt::format(" ({})", f.unit);
      if (auto v = number(n, path, f.min, f.max, f.min_exclusive, range.c_str())) out.*(*dm) = *v * f.scale;
    } else if (auto* bm = std::get_if<bool P::*>(&f.member)) {
      if (auto v = boolean(n, path)) out.*(*bm) = *v;
    } else if (auto* c = std::get_if<control::ChoiceMember<P>>(&f.member)) {
      if (auto v = choice(n, path, c->names)) {
        c->set(out, static_cast<int>(std::find(c->names.begin(), c->names.end(), *v) - c->names.begin()));
      }
    }
  }
  // Reads every scalar key of `table` that mapping n holds (its keys
  // already checked by expect_map).
  template <class P>
  void fields(const YAML::Node& n, const std::string& section, std::span<const control::ParamField<P>> table, P& out) {
    for (const auto& f : table) {
      if (!f.is_scalar_key()) continue;
      const std::string key(f.key);
      if (n[key]) field(n[key], join(section, key), f, out);
    }
  }
  // The row of `table` whose key is `key`, if any.
  template <class P>
  static const control::ParamField<P>* find_field(std::span<const control::ParamField<P>> table,
                                                  const std::string& key) {
    auto f = std::find_if(table.begin(), table.end(), [&](const auto& row) { return row.key == key; });
    return f == table.end() || !f->is_scalar_key() ? nullptr : &*f;
  }
  // Whether the value at `path` was put there by a --set.
  bool from_override(const std::string& path) const {
    return std::any_of(overrides_.begin(), overrides_.end(),
                       [&](const Override& o) { return path == o.key || path.starts_with(o.key + "."); });
  }

 private:
  // Asked of every robot's goal and every rectangle: looked up once.
  const std::vector<std::string> rect_keys_ = keys_of("world.bounds");
  const std::vector<std::string> goal_keys_ = keys_of("goal");
  std::string file_;
  std::vector<Override> overrides_;
  Limits limits_;
  std::vector<Diagnostic> diags_;
  std::vector<Diagnostic> warnings_;
};

// What a YAML error says, in words: yaml-cpp calls nesting beyond its
// parser's depth limit a "bad file".
std::string yaml_message(const YAML::Exception& e) {
  if (dynamic_cast<const YAML::DeepRecursion*>(&e)) {
    return "the YAML nests too deeply (lists and mappings inside each other, hundreds of levels)";
  }
  return e.msg;
}

// Where a second YAML document starts, if the text has one. Every document
// after the first starts or follows a marker line (--- or ...), so only
// then is the text parsed again, by a parser that builds nothing and stops
// at the second.
std::optional<YAML::Mark> second_document(const std::string& text) {
  auto marker = [&text](std::string_view m) {
    return text.starts_with(m) || text.find("\n" + std::string(m)) != std::string::npos;
  };
  if (!marker("---") && !marker("...")) return std::nullopt;
  struct Starts : YAML::EventHandler {
    int documents = 0;
    YAML::Mark second;
    void OnDocumentStart(const YAML::Mark& mark) override {
      if (++documents == 2) second = mark;
    }
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnMapEnd() override {}
  } starts;
  std::istringstream in(text);
  YAML::Parser parser(in);
  while (starts.documents < 2 && parser.HandleNextDocument(starts)) {
  }
  if (starts.documents < 2) return std::nullopt;
  return starts.second;
}

// Applies one override to the document, creating maps on the way as needed.
bool apply_override(const YAML::Node& root, const Override& o, std::vector<Diagnostic>& diags) {
  const std::string where = o.where();
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    diags.push_back({where, 0, 0, fmt::format("the value is not valid YAML: {}", yaml_message(e))});
    return false;
  }
  const auto parts = split_path(o.key);
  if (parts.empty() || o.key.back() == '.' ||
      std::any_of(parts.begin(), parts.end(), [](const std::string& p) { return p.empty(); })) {
    diags.push_back({where, 0, 0, "the key must be a dotted path such as controller.params.k_a"});
    return false;
  }
  // Walk with fresh handles: assigning to a yaml-cpp Node handle rebinds it.
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node cur = chain.back();
    if (cur.IsSequence()) {
      if (!is_index(parts[i]) || std::stoul(parts[i]) >= cur.size()) {
        diags.push_back({where, 0, 0, fmt::format("'{}' is not an index of the list at this point", parts[i])});
        return false;
      }
      chain.push_back(cur[std::stoul(parts[i])]);
    } else {
      if (cur.IsDefined() && !cur.IsNull() && !cur.IsMap()) {
        diags.push_back({where, 0, 0, fmt::format("cannot set '{}' inside a value that is not a mapping", parts[i])});
        return false;
      }
      chain.push_back(cur[parts[i]]);
    }
  }
  YAML::Node parent = chain.back();
  const std::string& last = parts.back();
  if (parent.IsSequence()) {
    if (!is_index(last) || std::stoul(last) >= parent.size()) {
      diags.push_back({where, 0, 0, fmt::format("'{}' is not an index of the list", last)});
      return false;
    }
    parent[std::stoul(last)] = value;
  } else {
    if (parent.IsDefined() && !parent.IsNull() && !parent.IsMap()) {
      diags.push_back({where, 0, 0, fmt::format("cannot set '{}' inside a value that is not a mapping", last)});
      return false;
    }
    parent[last] = value;
  }
  return true;
}

// Where a robot was declared, for the errors found after groups are
// expanded: paths use the index in the file's robots list, not the robot id,
// so that they name the right item and match a --set of that item.
struct RobotDecl {
  YAML::Node item;   // the robots list item
  std::string path;  // robots.I
  YAML::Node where;  // its pose, or the group's count
  std::string where_path;
  YAML::Node name;  // its name, if given
};

struct GroupSpec {
  std::size_t first = 0;
  std::size_t count = 0;
  Rect region;
  std::optional<double> yaw;  // radians; nullopt: random
  YAML::Node node;
  std::string path;
};

class Loader {
 public:
  Loader(const fs::path& file, const std::vector<Override>& overrides, const Limits& limits)
      : file_(file), r_(file.string(), overrides, limits), limits_(limits) {}

  Scenario run(YAML::Node root) {
    Scenario s;
    s.file = file_;
    s.name = file_.stem().string();
    if (!r_.expect_map(root, "", keys_of(""))) {
      return s;
    }
    if (root["name"]) {
      if (auto v = r_.string(root["name"], "name")) {
        // The name is also the default output folder, under out/.
        const fs::path p(*v);
        const bool escapes =
            p.is_absolute() || std::any_of(p.begin(), p.end(), [](const fs::path& c) { return c == ".."; });
        if (v->empty() || escapes) {
          r_.error(root["name"], "name", "a name is a relative path such as thesis/ch8-concave, without '..'");
        } else {
          s.name = *v;
        }
      }
    }
    if (root["description"]) {
      if (auto v = r_.string(root["description"], "description")) s.description = *v;
    }
    if (root["seed"]) {
      if (auto seed = r_.integer<std::uint64_t>(root["seed"], "seed", 0, std::numeric_limits<std::uint64_t>::max(),
                                                "a non-negative integer")) {
        s.seed = *seed;
      }
    }
    s.sim.seed = s.seed;
    read_sim(root["sim"], s);
    read_world(root["world"], s);
    if (root["goal"]) s.goal = r_.goal(root["goal"], "goal");
    goal_node_ = root["goal"];
    read_controller(root["controller"], s);
    if (root["formation"]) read_formation(root["formation"], s);
    if (s.controller.type == ControllerType::leader_follower && !root["formation"]) formation_node_ = root;
    read_robots(root["robots"], s);
    if (r_.diagnostics().empty()) resolve_leader(s, root["robots"]);
    return s;
  }

  std::vector<Diagnostic>& diagnostics() { return r_.diagnostics(); }
  Reader& reader() { return r_; }

 private:
  void read_sim(const YAML::Node& n, Scenario& s) {
    if (!n) return;
    if (!r_.expect_map(n, "sim", keys_of("sim"))) return;
    r_.fields(n, "sim", sim::sim_fields(), s.sim);
    stop_given_ = static_cast<bool>(n["stop"]);
    if (s.sim.max_time_s / s.sim.dt_s > kMaxTicks) {
      const YAML::Node at = n["max_time"] ? n["max_time"] : n["dt"];
      r_.error(at, n["max_time"] ? "sim.max_time" : "sim.dt",
               fmt::format("max_time / dt is {:g} steps; at most {:g} are allowed", s.sim.max_time_s / s.sim.dt_s,
                           kMaxTicks));
    }
  }

  void read_world(const YAML::Node& n, Scenario& s) {
    if (!n) return;
    if (!r_.expect_map(n, "world", keys_of("world"))) return;
    if (n["bounds"]) s.bounds = r_.rect(n["bounds"], "world.bounds");
    if (const YAML::Node obs = n["obstacles"]) {
      if (!obs.IsSequence()) {
        r_.error(obs, "world.obstacles", "expected a list of obstacles");
      } else {
        for (std::size_t i = 0; i < obs.size() && vertices_ <= limits_.max_total_vertices; ++i) {
          read_obstacle(obs[i], "world.obstacles." + std::to_string(i), s);
        }
      }
    }
    if (n["map"]) read_map(n["map"], s);
  }

  void read_obstacle(const YAML::Node& n, const std::string& path, Scenario& s) {
    if (!r_.expect_map(n, path, keys_of("world.obstacles[]"))) return;
    const int kinds = (n["polygon"] ? 1 : 0) + (n["circle"] ? 1 : 0) + (n["rect"] ? 1 : 0);
    if (kinds != 1) {
      r_.error(n, path, "an obstacle has exactly one of polygon, circle or rect");
      return;
    }
    if (const YAML::Node p = n["polygon"]) {
      const std::string pp = path + ".polygon";
      if (!p.IsSequence()) {
        r_.error(p, pp, "expected a list of [x, y] vertices");
        return;
      }
      if (p.size() > limits_.max_polygon_vertices) {
        r_.error(
            p, pp,
            fmt::format("a polygon of {} vertices; at most {} are allowed", p.size(), limits_.max_polygon_vertices));
        return;
      }
      // Counted over all polygons, one repeated by aliases each time.
      vertices_ += p.size();
      if (vertices_ > limits_.max_total_vertices) {
        r_.error(p, pp,
                 fmt::format("the polygons up to here have {} vertices; at most {} are allowed in all", vertices_,
                             limits_.max_total_vertices));
        return;
      }
      // A polygon repeated by an alias is the node read before, at the same
      // place in the text: checked once (its error said once).
      const int at = p.Mark().pos;
      if (at >= 0) {
        const auto [seen, first] = polygon_at_.try_emplace(at, std::nullopt);
        if (!first) {
          if (seen->second) s.polygons.push_back(s.polygons[*seen->second]);
          return;
        }
      }
      std::vector<Vec2> vs;
      vs.reserve(p.size());
      for (std::size_t i = 0; i < p.size(); ++i) {
        auto v = r_.point(p[i], pp + "." + std::to_string(i));
        if (!v) return;
        vs.push_back(*v);
      }
      try {
        s.polygons.push_back(geometry::make_polygon(std::move(vs)));
        if (at >= 0) polygon_at_[at] = s.polygons.size() - 1;
      } catch (const std::invalid_argument& e) {
        r_.error(p, pp, e.what());
      }
    } else if (const YAML::Node c = n["circle"]) {
      const std::string cp = path + ".circle";
      if (!r_.expect_map(c, cp, keys_of("world.obstacles[].circle"))) return;
      if (!c["center"] || !c["radius"]) {
        r_.error(c, cp, "needs center and radius");
        return;
      }
      auto center = r_.point(c["center"], cp + ".center");
      auto radius =
          r_.number(c["radius"], cp + ".radius", 0.0, limits_.max_coordinate_m, true, "> 0 and <= 1e6 (metres)");
      if (center && radius) s.circles.push_back({*center, *radius});
    } else if (auto rc = r_.rect(n["rect"], path + ".rect")) {
      try {
        s.polygons.push_back(geometry::rect_polygon(*rc));
      } catch (const std::invalid_argument& e) {
        r_.error(n["rect"], path + ".rect", e.what());
      }
    }
  }

  void read_map(const YAML::Node& n, Scenario& s) {
    if (!r_.expect_map(n, "world.map", keys_of("world.map"))) return;
    if (!n["image"] || !n["size"]) {
      r_.error(n, "world.map", "needs image and size");
      return;
    }
    auto image = r_.string(n["image"], "world.map.image");
    auto size = r_.point(n["size"], "world.map.size");
    std::optional<Vec2> origin = Vec2{0.0, 0.0};
    if (n["origin"]) origin = r_.point(n["origin"], "world.map.origin");
    if (size && (size->x <= 0.0 || size->y <= 0.0)) {
      r_.error(n["size"], "world.map.size", "both sides must be > 0 (metres)");
      size.reset();
    }
    if (!image || !size || !origin) return;
    const fs::path path = file_.parent_path() / *image;
    std::optional<world::OccupancyMap> m;
    try {
      m = world::OccupancyMap::load_png(path.string(), *origin, *size);
    } catch (const world::MapError& e) {
      r_.error(n["image"], "world.map.image", e.what());
      return;
    }
    const geometry::Vec2 cell = m->cell_size();
    // Cells too small for a double to measure make every distance on the
    // map meaningless (a size of 5e-324 m makes them zero).
    if (!(std::isnormal(cell.x) && std::isnormal(cell.y) && cell.x >= limits_.min_map_cell_m &&
          cell.y >= limits_.min_map_cell_m)) {
      r_.error(n["size"], "world.map.size",
               fmt::format("a {} x {} px image over {} m x {} m has cells of {:g} m x {:g} m; they must be at "
                           "least {:g} m",
                           m->cols(), m->rows(), size->x, size->y, cell.x, cell.y, limits_.min_map_cell_m));
      return;
    }
    // Stage's and ROS's maps have square cells; other ones mostly mean a
    // size that does not match the image's shape.
    if (std::abs(cell.x - cell.y) > 1e-3 * std::max(cell.x, cell.y)) {
      r_.warn(n["size"], "world.map.size",
              fmt::format("the map's cells are {:g} m wide and {:g} m high: a {} x {} px image over {:g} m x {:g} m "
                          "is stretched",
                          cell.x, cell.y, m->cols(), m->rows(), size->x, size->y));
    }
    s.map = std::move(*m);
  }

  void read_controller(const YAML::Node& n, Scenario& s) {
    if (!n) return;
    if (!r_.expect_map(n, "controller", keys_of("controller"))) return;
    if (n["type"]) {
      if (auto t = r_.choice(n["type"], "controller.type",
                             {"velocity_potential", "apf", "leader_follower", "self_organizing"})) {
        s.controller = controller_defaults(*parse_controller_type(*t));
      }
    }
    const ControllerType type = s.controller.type;
    // Keys of another type's tables are not errors but ignored, so
    // `--set controller.type=apf` works on a file tuned for another type.
    std::vector<std::string> ignored;
    YAML::Node first_ignored;
    auto ignore = [&](const YAML::Node& at, const std::string& path) {
      if (ignored.empty()) first_ignored = at;
      ignored.push_back(path);
    };
    if (type == ControllerType::self_organizing) {
      r_.fields(n, "controller", control::self_organizing_fields(), s.controller.self_organizing);
    } else {
      for (const auto& f : control::self_organizing_fields()) {
        const std::string key(f.key);
        if (n[key]) ignore(n[key], "controller." + key);
      }
    }
    if (const YAML::Node p = n["params"]) {
      if (type == ControllerType::apf) {
        read_params(p, control::apf_fields(), control::velocity_potential_fields(), "apf", s.controller.apf, ignore);
      } else {
        read_params(p, control::velocity_potential_fields(), control::apf_fields(), "velocity_potential",
                    s.controller.velocity_potential, ignore);
      }
    }
    if (const YAML::Node f = n["follower"]) {
      if (type != ControllerType::leader_follower) {
        ignore(f, "controller.follower");
      } else if (r_.expect_map(f, "controller.follower", keys_of("controller.follower"))) {
        r_.fields(f, "controller.follower", control::leader_follower_fields(), s.controller.follower);
        const control::LeaderFollowerParams& lf = s.controller.follower;
        if (lf.avoid_full >= lf.avoid_radius) {
          r_.error(f, "controller.follower",
                   fmt::format("avoid_full ({} m) must be below avoid_radius ({} m)", lf.avoid_full, lf.avoid_radius));
        }
      }
    }
    // Said once: a type changed by --set on a tuned file would otherwise
    // warn of every parameter it leaves behind.
    if (!ignored.empty()) {
      const std::string what = fmt::format("ignored, not read by {}: {}", to_string(type), join_list(ignored));
      if (r_.from_override("controller.type")) {
        r_.warn(n["type"], "controller.type", what);
      } else {
        r_.warn(first_ignored, ignored.front(), what);
      }
    }
    // A formation runs until its leader arrives, unless told otherwise.
    if (type == ControllerType::leader_follower && !stop_given_) s.sim.stop = sim::StopCondition::leader_arrived;
  }

  // controller.params: the keys of the type that runs are read, those of
  // the other navigator's table ignored, any other is an error that lists
  // the running type's keys.
  template <class P, class Other, class Ignore>
  void read_params(const YAML::Node& n, std::span<const control::ParamField<P>> fields,
                   std::span<const control::ParamField<Other>> other_fields, std::string_view type, P& out,
                   Ignore&& ignore) {
    if (!n.IsMap()) {
      r_.error(n, "controller.params", "expected a mapping");
      return;
    }
    std::set<std::string> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string();
      const std::string path = "controller.params." + key;
      if (!seen.insert(key).second) {
        r_.error(it->first, path, fmt::format("duplicate key '{}'", key));
      } else if (auto* f = Reader::find_field(fields, key)) {
        r_.field(it->second, path, *f, out);
      } else if (Reader::find_field(other_fields, key)) {
        ignore(it->first, path);
      } else {
        std::vector<std::string> names;
        for (const auto& field : fields) names.emplace_back(field.key);
        r_.error(it->first, path,
                 fmt::format("unknown parameter '{}' of {} (expected one of: {})", key, type, join_list(names)));
      }
    }
  }

  void read_formation(const YAML::Node& n, Scenario& s) {
    if (!r_.expect_map(n, "formation", keys_of("formation"))) return;
    FormationSpec f;
    formation::FormationParams& p = f.params;
    if (n["leader"]) {
      if (auto v = r_.string(n["leader"], "formation.leader")) f.leader = *v;
      leader_node_ = n["leader"];
    }
    r_.fields(n, "formation", formation::formation_fields(), p);
    if (const YAML::Node sl = n["slots"]) {
      if (!sl.IsSequence()) {
        r_.error(sl, "formation.slots", "expected a list of [rho_d, alpha_d_deg]");
      } else {
        for (std::size_t i = 0; i < sl.size(); ++i) {
          const std::string path = "formation.slots." + std::to_string(i);
          if (auto v = r_.numbers(sl[i], path, 2, "[rho_d m, alpha_d deg]")) {
            if (!((*v)[0] > 0.0) || (*v)[0] > limits_.max_coordinate_m || std::abs((*v)[1]) > 180.0) {
              r_.error(sl[i], path,
                       fmt::format("rho_d must be > 0 and <= {:g} (metres) and alpha_d within [-180, 180] degrees",
                                   limits_.max_coordinate_m));
              continue;
            }
            p.custom.push_back({(*v)[0], geometry::deg_to_rad((*v)[1])});
          }
        }
      }
      if (p.shape != formation::ShapeKind::custom)
        r_.warn(sl, "formation.slots", "slots are for shape custom; ignored");
    }
    if (const YAML::Node lm = n["leader_motion"]) {
      if (r_.expect_map(lm, "formation.leader_motion", keys_of("formation.leader_motion"))) {
        auto v = lm["v"] ? r_.number(lm["v"], "formation.leader_motion.v", -10.0, 10.0, false, "within [-10, 10] (m/s)")
                         : std::optional<double>(0.0);
        auto w = lm["omega_deg"] ? r_.number(lm["omega_deg"], "formation.leader_motion.omega_deg", -3600.0, 3600.0,
                                             false, "within [-3600, 3600] (deg/s)")
                                 : std::optional<double>(0.0);
        if (v && w) f.leader_motion = control::Command{*v, geometry::deg_to_rad(*w)};
      }
    }
    formation_node_ = n;
    s.formation = f;
  }

  // Whether the robots the list asks for, groups counted, are at most
  // limits_.max_robots; said at the item that goes beyond. Counted before
  // any group is expanded: groups repeated by aliases could otherwise ask
  // for many times the limit, each within it.
  bool within_robot_limit(const YAML::Node& n) {
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const YAML::Node count = n[i].IsMap() ? n[i]["count"] : YAML::Node();
      std::uint64_t c = 1;
      std::uint64_t given = 0;
      if (count && count.IsScalar() && YAML::convert<std::uint64_t>::decode(count, given)) {
        if (given > limits_.max_robots) return true;  // the item's own range check says so
        c = given;
      }
      total += c;
      if (total > limits_.max_robots) {
        r_.error(count ? count : n[i], "robots." + std::to_string(i) + (count ? ".count" : ""),
                 fmt::format("the list asks for {} robots up to here; at most {} are allowed in all", total,
                             limits_.max_robots));
        return false;
      }
    }
    return true;
  }

  void read_robots(const YAML::Node& n, Scenario& s) {
    if (!n) {
      r_.error_at_file("the scenario needs a robots list");
      return;
    }
    if (!n.IsSequence() || n.size() == 0) {
      r_.error(n, "robots", "expected a non-empty list of robots");
      return;
    }
    const std::vector<std::string> robot_keys = keys_of("robots[]");  // once: a file may list millions
    if (!within_robot_limit(n)) return;
    std::vector<RobotDecl> decls;  // where each robot was declared, by id
    std::vector<GroupSpec> groups;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const YAML::Node item = n[i];
      const std::string path = "robots." + std::to_string(i);
      if (!r_.expect_map(item, path, robot_keys)) {
        continue;
      }
      RobotSpec spec;
      if (item["range_noise_sd"]) {
        auto sd = r_.number(item["range_noise_sd"], path + ".range_noise_sd", 0.0, 10.0, false, ">= 0 (metres)");
        if (!sd) continue;
        spec.range_noise_sd_m = *sd;
      }
      if (item["model"]) {
        if (auto m = r_.choice(item["model"], path + ".model", {"x80"})) spec.model = *m;
      }
      if (item["shortest_path"]) {
        if (item["count"]) {
          // Its members start anywhere in the region: no one length fits them all.
          r_.error(item["shortest_path"], path + ".shortest_path", "shortest_path is for a single robot, not a group");
          continue;
        }
        auto len = r_.number(item["shortest_path"], path + ".shortest_path", 0.0, kMaxShortestPathM, false,
                             fmt::format(">= 0 and <= {:g} (metres)", kMaxShortestPathM).c_str());
        if (!len) continue;
        spec.shortest_path_m = *len;
      }
      if (item["goal"]) spec.goal = r_.goal(item["goal"], path + ".goal");
      std::optional<std::string> name;
      if (item["name"]) name = r_.string(item["name"], path + ".name");
      if (item["count"]) {
        const auto cap = static_cast<long long>(limits_.max_robots);
        const auto given = r_.integer<long long>(item["count"], path + ".count", 1, cap,
                                                 fmt::format("a whole number >= 1 and <= {}", cap).c_str());
        if (!given) continue;
        const long long count = *given;
        if (item["pose"]) r_.error(item["pose"], path + ".pose", "a group is placed at random: give region, not pose");
        if (!item["region"]) {
          r_.error(item, path, "a group (count) needs a region to place its robots in");
          continue;
        }
        auto region = r_.rect(item["region"], path + ".region");
        std::optional<double> yaw;
        if (item["yaw"] && !(item["yaw"].IsScalar() && item["yaw"].Scalar() == "random")) {
          auto y = r_.number(item["yaw"], path + ".yaw", -limits_.max_yaw_deg, limits_.max_yaw_deg, false,
                             yaw_range(limits_.max_yaw_deg).c_str());
          if (!y) continue;
          yaw = geometry::deg_to_rad(*y);
        }
        if (!region) continue;
        // Disjoint footprints centred in the region lie in it grown by a
        // radius: more than this many cannot fit, however they are placed
        // (checked before expanding, which for millions takes minutes).
        const double r = robot::x80().radius_m;
        const double most = (region->max.x - region->min.x + 2.0 * r) * (region->max.y - region->min.y + 2.0 * r) /
                            (geometry::kPi * r * r);
        if (static_cast<double>(count) > most) {
          r_.error(item["count"], path + ".count",
                   fmt::format("cannot place {} robots in the region: at most {} footprints of radius {} m fit in it",
                               count, static_cast<long long>(most), r));
          continue;
        }
        groups.push_back({s.robots.size(), static_cast<std::size_t>(count), *region, yaw, item["count"], path});
        for (long long k = 0; k < count; ++k) {
          RobotSpec member = spec;
          if (name) member.name = fmt::format("{}{}", *name, k + 1);
          s.robots.push_back(member);
          decls.push_back({item, path, item["count"], path + ".count", item["name"]});
        }
      } else {
        if (item["region"]) r_.error(item["region"], path + ".region", "region is for groups (with count)");
        if (item["yaw"]) r_.error(item["yaw"], path + ".yaw", "yaw is for groups; a single robot's yaw is in pose");
        if (!item["pose"]) {
          r_.error(item, path, "a robot needs a pose [x, y, yaw_deg] (or count and region for a group)");
          continue;
        }
        auto p = r_.numbers(item["pose"], path + ".pose", 3, "a pose [x, y, yaw] (metres, metres, degrees)");
        if (!p) continue;
        if (std::abs((*p)[0]) > limits_.max_coordinate_m || std::abs((*p)[1]) > limits_.max_coordinate_m) {
          r_.error(item["pose"], path + ".pose",
                   fmt::format("x and y must be within +-{:g} m", limits_.max_coordinate_m));
          continue;
        }
        if (std::abs((*p)[2]) > limits_.max_yaw_deg) {
          r_.error(item["pose"][2], path + ".pose.2",
                   fmt::format("the yaw {} must be {}", (*p)[2], yaw_range(limits_.max_yaw_deg)));
          continue;
        }
        spec.pose = {{(*p)[0], (*p)[1]}, geometry::wrap_angle(geometry::deg_to_rad((*p)[2]))};
        if (name) spec.name = *name;
        s.robots.push_back(spec);
        decls.push_back({item, path, item["pose"], path + ".pose", item["name"]});
      }
    }
    if (!r_.diagnostics().empty()) return;  // placement needs a sound world and robot list
    for (std::size_t id = 0; id < s.robots.size(); ++id) {
      if (s.robots[id].name.empty()) s.robots[id].name = fmt::format("robot{}", id + 1);
      if (!s.robots[id].goal) s.robots[id].goal = s.goal;
    }
    std::set<std::string> names;
    for (std::size_t id = 0; id < s.robots.size(); ++id) {
      if (!names.insert(s.robots[id].name).second) {
        const RobotDecl& d = decls[id];
        if (d.name) {
          r_.error(d.name, d.path + ".name", fmt::format("two robots are named '{}'", s.robots[id].name));
        } else {
          r_.error(d.where, d.where_path, fmt::format("two robots are named '{}'", s.robots[id].name));
        }
      }
    }
    place(s, decls, groups);
  }

  // Checks the given poses, then places each group's robots at random:
  // inside the bounds, clear of obstacles and of every robot placed before.
  void place(Scenario& s, const std::vector<RobotDecl>& decls, const std::vector<GroupSpec>& groups) {
    const world::World w = s.make_world();
    const bool has_world = !s.polygons.empty() || !s.circles.empty() || s.bounds || s.map;
    std::vector<bool> in_group(s.robots.size(), false);
    for (const GroupSpec& g : groups) {
      for (std::size_t k = 0; k < g.count; ++k) in_group[g.first + k] = true;
    }
    const double radius = robot::x80().radius_m;
    // The grid spans every given pose and every group's region.
    constexpr double kInf = std::numeric_limits<double>::infinity();
    Rect box{{kInf, kInf}, {-kInf, -kInf}};
    auto grow = [&box](Vec2 lo, Vec2 hi) {
      box = {{std::min(box.min.x, lo.x), std::min(box.min.y, lo.y)},
             {std::max(box.max.x, hi.x), std::max(box.max.y, hi.y)}};
    };
    for (std::size_t id = 0; id < s.robots.size(); ++id) {
      if (!in_group[id]) grow(s.robots[id].pose.position, s.robots[id].pose.position);
    }
    for (const GroupSpec& g : groups) grow(g.region.min, g.region.max);
    if (box.min.x > box.max.x) box = {{0.0, 0.0}, {0.0, 0.0}};
    DiscGrid placed(box, 2.0 * radius, std::max(1024.0, 16.0 * static_cast<double>(s.robots.size())));
    std::vector<std::size_t> placed_robot;  // robot id by order placed
    placed_robot.reserve(s.robots.size());
    auto place_disc = [&](Vec2 c, std::size_t id) {
      placed.add(c, radius);
      placed_robot.push_back(id);
    };
    auto fits = [&](Vec2 c) {
      if (has_world && w.clearance({c, radius}, radius) < 0.0) return false;
      return !placed.any_overlapping(c, radius);
    };
    int hints = kMaxFreePointHints;
    // Where a robot in contact could start instead: clear of the world and
    // of the robots checked before it.
    auto free_point = [&](Vec2 c) -> std::string {
      if (hints <= 0) return "";
      --hints;
      if (auto f = nearest_fitting(c, fits)) return fmt::format("; the nearest free point is ({:g}, {:g})", f->x, f->y);
      return fmt::format("; no free point is within {:g} m", kFreePointStep * kFreePointRings);
    };
    for (std::size_t id = 0; id < s.robots.size(); ++id) {
      if (in_group[id]) continue;
      const Vec2 c = s.robots[id].pose.position;
      if (has_world && w.clearance({c, radius}, radius) < 0.0) {
        r_.error(decls[id].where, decls[id].where_path,
                 fmt::format("robot '{}' at ({}, {}) overlaps an obstacle or lies outside the bounds{}",
                             s.robots[id].name, c.x, c.y, free_point(c)));
        continue;
      }
      if (auto other = placed.overlapping(c, radius)) {
        r_.error(decls[id].where, decls[id].where_path,
                 fmt::format("robot '{}' overlaps robot '{}'{}", s.robots[id].name, s.robots[placed_robot[*other]].name,
                             free_point(c)));
      }
      place_disc(c, id);
    }
    random::Stream rng(s.seed, 0, static_cast<std::uint64_t>(random::Purpose::placement));
    for (const GroupSpec& g : groups) {
      const Rect& reg = g.region;
      std::size_t done = 0;
      const std::size_t max_tries = 1000 + 200 * g.count;
      // A full region is given up after this many misses in a row, so a
      // huge count in a small region fails at once instead of after
      // max_tries (billions for a count of millions).
      const std::size_t max_misses = 20000;
      std::size_t misses = 0;
      for (std::size_t tries = 0; done < g.count && tries < max_tries && misses < max_misses; ++tries) {
        const Vec2 c{reg.min.x + rng.uniform() * (reg.max.x - reg.min.x),
                     reg.min.y + rng.uniform() * (reg.max.y - reg.min.y)};
        const double yaw = g.yaw ? *g.yaw : geometry::wrap_angle(geometry::kTwoPi * rng.uniform());
        if (!fits(c)) {
          ++misses;
          continue;
        }
        misses = 0;
        const std::size_t id = g.first + done;
        s.robots[id].pose = {c, yaw};
        place_disc(c, id);
        ++done;
      }
      if (done < g.count) {
        r_.error(g.node, g.path + ".count",
                 fmt::format("cannot place {} robots in the region without overlap (placed {})", g.count, done));
      }
    }
    // A goal no robot's centre can come within tolerance of (inside an
    // obstacle, hard against a wall, beyond the bounds) is a run that
    // cannot end in arrival: refused before it runs. signed_distance is
    // 1-Lipschitz, so no point within tolerance of the goal has more room
    // than its clearance plus the tolerance.
    auto footprint_fits = [&](Vec2 c) { return w.clearance({c, radius}, radius) >= 0.0; };
    if (has_world) {
      // Each goal once: a file may give a million robots a goal each.
      std::set<std::pair<double, double>> checked;
      for (std::size_t id = 0; id < s.robots.size(); ++id) {
        const std::optional<sim::Goal>& g = s.robots[id].goal;
        if (!g || !checked.insert({g->position.x, g->position.y}).second) continue;
        const double room = w.signed_distance(g->position, radius + g->tolerance_m + 1.0);
        if (room + g->tolerance_m < radius) {
          const bool own = decls[id].item["goal"].IsDefined();
          std::string hint;
          if (hints > 0) {
            --hints;
            const auto f = nearest_fitting(g->position, footprint_fits);
            hint = f ? fmt::format("; the nearest free point is ({:g}, {:g})", f->x, f->y)
                     : fmt::format("; no free point is within {:g} m", kFreePointStep * kFreePointRings);
          }
          const YAML::Node at = own ? decls[id].item["goal"]["position"] : goal_node_["position"];
          r_.error(at, own ? decls[id].path + ".goal.position" : "goal.position",
                   fmt::format("no robot can arrive at ({}, {}): a footprint of radius {} m centred within {} m of it "
                               "would overlap an obstacle or a wall, or leave the bounds{}",
                               g->position.x, g->position.y, radius, g->tolerance_m, hint));
        }
      }
    }
    if (s.controller.type != ControllerType::leader_follower) {
      for (std::size_t id = 0; id < s.robots.size(); ++id) {
        if (!s.robots[id].goal) {
          r_.error(decls[id].item, decls[id].path,
                   fmt::format("robot '{}' has no goal: set goal, or a goal for the robot", s.robots[id].name));
          break;
        }
      }
    }
  }

  // The leader by name, or by id when no robot has that name; then what a
  // formation needs of the robots.
  void resolve_leader(Scenario& s, const YAML::Node& robots) {
    const bool lf = s.controller.type == ControllerType::leader_follower;
    if (s.formation && !lf) {
      r_.warn(formation_node_, "formation", "a formation runs with controller.type leader_follower; ignored");
      return;
    }
    if (!lf) return;
    if (!s.formation) s.formation = FormationSpec{};
    if (!s.formation->leader.empty()) {
      const std::string& want = s.formation->leader;
      const auto named =
          std::find_if(s.robots.begin(), s.robots.end(), [&](const RobotSpec& r) { return r.name == want; });
      if (named != s.robots.end()) {
        s.sim.leader = static_cast<std::size_t>(named - s.robots.begin());
      } else if (is_index(want) && std::stoul(want) < s.robots.size()) {
        s.sim.leader = std::stoul(want);
      } else {
        r_.error(leader_node_, "formation.leader", fmt::format("no robot is named '{}' (nor has that id)", want));
        return;
      }
    }
    if (s.robots.empty()) return;  // already reported
    if (s.robots.size() < 2) {
      r_.error(robots, "robots", "a formation needs a leader and at least one follower");
      return;
    }
    const formation::FormationParams& p = s.formation->params;
    const std::size_t followers = s.robots.size() - 1;
    if (p.shape == formation::ShapeKind::custom && p.custom.size() < followers) {
      r_.error(
          formation_node_ && formation_node_["slots"] ? formation_node_["slots"] : formation_node_, "formation.slots",
          fmt::format("shape custom needs a slot per follower: {} followers, {} slots", followers, p.custom.size()));
    }
    if (!s.formation->leader_motion && !s.robots[s.sim.leader].goal) {
      r_.error(robots, "robots",
               fmt::format("the leader '{}' navigates and needs a goal (or give formation.leader_motion)",
                           s.robots[s.sim.leader].name));
    }
  }

  fs::path file_;
  Reader r_;
  Limits limits_;
  std::size_t vertices_ = 0;  // of the polygons read so far
  // Each polygon node read, by its place in the text: its index in
  // Scenario::polygons, or nullopt when it was refused.
  std::map<int, std::optional<std::size_t>> polygon_at_;
  YAML::Node leader_node_;
  YAML::Node formation_node_;
  YAML::Node goal_node_;
  bool stop_given_ = false;
};

// The document as run, overrides applied, with the map image made absolute
// so the copy works from wherever it is saved.
std::string effective_yaml(const YAML::Node& root, const fs::path& file, const std::string& name) {
  YAML::Node doc = YAML::Clone(root);
  // Saved as scenario.yaml, the copy must not take its name from that.
  if (!doc["name"]) doc["name"] = name;
  if (doc["world"] && doc["world"]["map"] && doc["world"]["map"]["image"]) {
    const fs::path image = doc["world"]["map"]["image"].Scalar();
    if (image.is_relative())
      doc["world"]["map"]["image"] = fs::absolute(file.parent_path() / image).lexically_normal().string();
  }
  YAML::Emitter out;
  out << doc;
  return std::string("# The scenario as run (overrides applied), from ") + file.string() + "\n" + out.c_str() + "\n";
}

}  // namespace

Scenario load(const fs::path& file, const std::vector<Override>& overrides, const Limits& limits) {
  auto refuse = [&file](const std::string& why) { return ScenarioError({{file.string(), 0, 0, why}}); };
  // Only a regular file of bounded size: a FIFO or a device (/dev/zero)
  // would block or never end.
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (ec) throw refuse("cannot open the scenario file: " + ec.message());
  if (!fs::is_regular_file(status)) {
    throw refuse(fs::is_directory(status) ? "cannot read the scenario file: it is a directory"
                                          : "cannot read the scenario file: it is not a regular file");
  }
  const std::uintmax_t bytes = fs::file_size(file, ec);
  if (ec) throw refuse("cannot read the scenario file: " + ec.message());
  if (bytes > limits.max_file_bytes) {
    throw refuse(fmt::format("the scenario file is {} bytes; at most {} are read", bytes, limits.max_file_bytes));
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw refuse(fmt::format("cannot open the scenario file: {}", std::strerror(errno)));
  std::string text(static_cast<std::size_t>(bytes), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad() || in.gcount() != static_cast<std::streamsize>(text.size())) {
    throw refuse("cannot read the scenario file");
  }
  return load_text(std::move(text), file, overrides, limits);
}

Scenario load_text(std::string text, const fs::path& file, const std::vector<Override>& overrides,
                   const Limits& limits) {
  std::vector<Diagnostic> diags;
  if (text.size() > limits.max_file_bytes) {
    throw ScenarioError(
        {{file.string(), 0, 0,
          fmt::format("the scenario is {} bytes; at most {} are read", text.size(), limits.max_file_bytes)}});
  }
  // YAML counts a lone CR (old Mac line endings) as a line break, as it
  // does CR LF; yaml-cpp does not, so make them LF (lines keep their numbers).
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n')) text[i] = '\n';
  }
  YAML::Node root;
  try {
    // The first document alone: yaml-cpp's LoadAll can run without end
    // (stray flow tokens such as ", 0]" make empty documents forever).
    root = YAML::Load(text);
    if (const auto second = second_document(text)) {
      throw ScenarioError({{file.string(), second->line + 1, second->column + 1,
                            "a scenario file holds one YAML document; this is a second"}});
    }
  } catch (const YAML::Exception& e) {
    throw ScenarioError({{file.string(), e.mark.line + 1, e.mark.column + 1, yaml_message(e)}});
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  for (const Override& o : overrides) apply_override(root, o, diags);
  if (!diags.empty()) throw ScenarioError(diags);
  Loader loader(file, overrides, limits);
  Scenario s;
  try {
    s = loader.run(root);
  } catch (const YAML::Exception& e) {
    loader.diagnostics().push_back({file.string(), e.mark.line + 1, e.mark.column + 1, e.msg});
  }
  if (!loader.diagnostics().empty()) throw ScenarioError(loader.diagnostics());
  s.warnings = std::move(loader.reader().warnings());
  s.effective_yaml = effective_yaml(root, file, s.name);
  return s;
}

std::string_view to_string(ControllerType t) {
  switch (t) {
    case ControllerType::velocity_potential:
      return "velocity_potential";
    case ControllerType::apf:
      return "apf";
    case ControllerType::leader_follower:
      return "leader_follower";
    case ControllerType::self_organizing:
      return "self_organizing";
  }
  return "velocity_potential";
}

std::optional<ControllerType> parse_controller_type(std::string_view name) {
  for (const ControllerType t : {ControllerType::velocity_potential, ControllerType::apf,
                                 ControllerType::leader_follower, ControllerType::self_organizing}) {
    if (name == to_string(t)) return t;
  }
  return std::nullopt;
}

ControllerSpec controller_defaults(ControllerType type) {
  ControllerSpec c;
  c.type = type;
  // A swarm's members navigate with the thesis' navigator unless the file
  // asks for memory: every member would keep a map and plan over it, which
  // in swarms of thousands costs over a hundred times the step.
  if (type == ControllerType::self_organizing) c.velocity_potential.variant = control::NavigatorVariant::thesis;
  return c;
}

}  // namespace formation::scenario

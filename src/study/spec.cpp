#include "formation/study/spec.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "formation/scenario/writer.hpp"
#include "scenario/yaml_keys.hpp"

namespace formation::study {

namespace fs = std::filesystem;
using scenario::Diagnostic;
using scenario::ScenarioError;

std::string hash_text(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : bytes) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 0x100000001b3ull;
  }
  return fmt::format("{:016x}", h);
}

namespace {

constexpr std::size_t kMaxSpecBytes = 16u << 20;  // a spec is a page, not a data file
constexpr std::uint64_t kMaxSeed = (1ull << 53);  // seeds survive JSON readers as numbers

Place place_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? Place{m.line + 1, m.column + 1} : Place{};
}

// The text `--set KEY=VALUE` takes for a YAML value: a scalar as written
// (quoted again when it was quoted, so "3" stays text), anything else in
// flow style.
std::string value_text(const YAML::Node& n) {
  YAML::Emitter e;
  if (n.IsScalar()) {
    if (n.Tag() == "!") {
      e << YAML::DoubleQuoted << n.Scalar();
    } else {
      return n.Scalar();
    }
  } else {
    e << YAML::Flow << n;
  }
  return e.c_str();
}

// Reads a spec, collecting every problem with its place.
class Reader {
 public:
  explicit Reader(const fs::path& file) : file_(file.string()) {}

  void error(const YAML::Node& n, const std::string& path, const std::string& msg) {
    const Place p = place_of(n);
    diags_.push_back({file_, p.line, p.column, path.empty() ? msg : path + ": " + msg});
  }
  std::vector<Diagnostic>& diagnostics() { return diags_; }

  bool expect_map(const YAML::Node& n, const std::string& path, const std::vector<std::string>& allowed) {
    return scenario::check_mapping_keys(
        n, path, allowed, "a sweep is a mapping of keys (worlds, seeds, controllers, set, grid, draws)",
        [this](const YAML::Node& at, const std::string& p, const std::string& m) { error(at, p, m); });
  }

  static std::string join(const std::string& path, const std::string& key) { return scenario::join_key(path, key); }

  std::optional<std::string> text(const YAML::Node& n, const std::string& path) {
    if (!n.IsScalar() || n.Scalar().empty()) {
      error(n, path, "expected text");
      return std::nullopt;
    }
    return n.Scalar();
  }

  std::optional<double> number(const YAML::Node& n, const std::string& path) {
    double v = 0.0;
    if (!n.IsScalar() || n.Tag() == "!" || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
      error(n, path, "expected a finite number");
      return std::nullopt;
    }
    return v;
  }

  std::optional<std::uint64_t> whole(const YAML::Node& n, const std::string& path, std::uint64_t max) {
    const std::string s = n.IsScalar() && n.Tag() != "!" ? n.Scalar() : std::string();
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 19 || std::stoull(s) > max) {
      error(n, path, fmt::format("expected a whole number from 0 to {}", max));
      return std::nullopt;
    }
    return std::stoull(s);
  }

  // A `set:` mapping of dotted keys to YAML values.
  std::vector<Setting> settings(const YAML::Node& n, const std::string& path) {
    std::vector<Setting> out;
    if (!n.IsMap()) {
      error(n, path, "expected a mapping of scenario keys to values, e.g. {controller.type: apf}");
      return out;
    }
    std::set<std::string> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const auto key = key_of(it->first, path);
      if (!key) continue;
      if (!seen.insert(*key).second) {
        error(it->first, join(path, *key), "duplicate key");
        continue;
      }
      out.push_back({*key, value_text(it->second), place_of(it->second)});
    }
    return out;
  }

  std::optional<std::string> key_of(const YAML::Node& k, const std::string& path) {
    if (!k.IsScalar() || k.Scalar().empty() || k.Scalar().front() == '.' || k.Scalar().back() == '.' ||
        k.Scalar().find("..") != std::string::npos || k.Scalar().find('=') != std::string::npos) {
      error(k, path, "expected a dotted scenario key such as controller.params.k_a");
      return std::nullopt;
    }
    if (k.Scalar() == "seed") {
      error(k, path, "the seed is the sweep's: list it under seeds");
      return std::nullopt;
    }
    return k.Scalar();
  }

 private:
  std::string file_;
  std::vector<Diagnostic> diags_;
};

std::string range_text(const scenario::ParamRange& r) {
  return r.min == r.max ? fmt::format("{}", r.min) : fmt::format("{}..{}", r.min, r.max);
}

// A world family entry: its name, parameter ranges, travellers and robots.
bool read_family(Reader& r, const YAML::Node& w, const std::string& path, WorldEntry& e) {
  const auto name = r.text(w["family"], path + ".family");
  if (!name) return false;
  const scenario::WorldFamily* family = scenario::find_world_family(*name);
  if (!family) {
    std::string list;
    for (const auto& f : scenario::world_families()) list += (list.empty() ? "" : ", ") + std::string(f.name);
    r.error(w["family"], path + ".family", fmt::format("no world family '{}' (expected one of: {})", *name, list));
    return false;
  }
  scenario::FamilyOptions o;
  o.family = *name;
  bool ok = true;
  if (const YAML::Node params = w["params"]) {
    std::vector<std::string> names;
    for (const auto& p : family->params) names.emplace_back(p.name);
    if (!r.expect_map(params, path + ".params", names)) return false;
    for (auto it = params.begin(); it != params.end(); ++it) {
      const std::string key = it->first.Scalar();
      const std::string at = path + ".params." + key;
      if (std::find(names.begin(), names.end(), key) == names.end()) {
        ok = false;
        continue;
      }
      // A number fixes the parameter; [MIN, MAX] narrows its range.
      const YAML::Node v = it->second;
      std::optional<double> lo;
      std::optional<double> hi;
      if (v.IsSequence() && v.size() == 2) {
        lo = r.number(v[0], at + "[0]");
        hi = r.number(v[1], at + "[1]");
      } else if (v.IsScalar()) {
        lo = hi = r.number(v, at);
      } else {
        r.error(v, at, "expected a number or [MIN, MAX]");
      }
      if (!lo || !hi) {
        ok = false;
        continue;
      }
      o.params[key] = {*lo, *hi};
    }
  }
  if (w["travellers"]) {
    const auto t = r.text(w["travellers"], path + ".travellers");
    const auto kind = t ? scenario::travellers_from(*t) : std::nullopt;
    if (!kind) {
      if (t) r.error(w["travellers"], path + ".travellers", "expected single, swarm, v or platoon");
      return false;
    }
    o.travellers = *kind;
  }
  o.robots = o.travellers == scenario::Travellers::single ? 1 : o.travellers == scenario::Travellers::swarm ? 5 : 3;
  if (w["robots"]) {
    const auto n = r.whole(w["robots"], path + ".robots", scenario::kMaxFamilyRobots);
    if (!n) return false;
    o.robots = static_cast<std::size_t>(*n);
  }
  if (!ok) return false;
  // Ranges and robot counts the generator refuses are refused here, at the
  // entry, before anything runs (a draw that cannot be certified shows
  // only when its seed is run).
  try {
    scenario::FamilyOptions probe = o;
    for (auto& [k, range] : probe.params) range.max = range.min;
    (void)scenario::generate_world(probe);
  } catch (const std::invalid_argument& ex) {
    r.error(w, path, ex.what());
    return false;
  } catch (const std::exception&) {
    // Not certified at one seed: another may be; the runs will say.
  }
  e.name = *name;
  std::string ranges;
  for (const auto& [k, range] : o.params)
    ranges += fmt::format("{}{}={}", ranges.empty() ? "" : ", ", k, range_text(range));
  e.label = fmt::format("{}{} {}{}", *name, ranges.empty() ? "" : " [" + ranges + "]", to_string(o.travellers),
                        o.travellers == scenario::Travellers::single ? "" : fmt::format(" x{}", o.robots));
  e.family = std::move(o);
  return true;
}

void read_worlds(Reader& r, const YAML::Node& n, const fs::path& spec_file, SweepSpec& spec) {
  if (!n.IsSequence() || n.size() == 0) {
    r.error(n, "worlds", "expected a list of worlds, e.g. [{scenario: thesis/ch8-concave}]");
    return;
  }
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node w = n[i];
    const std::string path = fmt::format("worlds[{}]", i);
    if (!r.expect_map(w, path, {"scenario", "family", "params", "travellers", "robots"})) continue;
    WorldEntry e;
    e.place = place_of(w);
    if (w["scenario"] && w["family"]) {
      r.error(w, path, "a world is a scenario or a family, not both");
      continue;
    }
    if (w["scenario"]) {
      for (const char* k : {"params", "travellers", "robots"}) {
        if (w[k]) r.error(w[k], Reader::join(path, k), "only a family world takes this (a scenario file has its own)");
      }
      const auto name = r.text(w["scenario"], path + ".scenario");
      if (!name) continue;
      e.name = *name;
      e.label = *name;
      // Relative to the spec first, as a scenario's map image is to the scenario.
      const fs::path beside = spec_file.parent_path() / *name;
      std::error_code ec;
      std::optional<fs::path> file;
      if (fs::is_regular_file(beside, ec)) {
        file = beside;
      } else if (const auto bundled = scenario::resolve(*name); bundled && fs::is_regular_file(*bundled, ec)) {
        file = *bundled;
      }
      if (!file) {
        r.error(w["scenario"], path + ".scenario",
                fmt::format("no scenario file '{}' beside the spec, nor a bundled scenario of that name "
                            "(see list-scenarios)",
                            *name));
        continue;
      }
      std::ifstream in(*file, std::ios::binary);
      std::ostringstream bytes;
      bytes << in.rdbuf();
      if (!in && !in.eof()) {
        r.error(w["scenario"], path + ".scenario", fmt::format("cannot read '{}'", file->string()));
        continue;
      }
      e.file = fs::absolute(*file);
      e.text = bytes.str();
    } else if (w["family"]) {
      if (!read_family(r, w, path, e)) continue;
    } else {
      r.error(w, path, "expected scenario: FILE or family: NAME");
      continue;
    }
    spec.worlds.push_back(std::move(e));
  }
}

void read_seeds(Reader& r, const YAML::Node& n, SweepSpec& spec) {
  if (n.IsSequence()) {
    std::set<std::uint64_t> seen;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const auto s = r.whole(n[i], fmt::format("seeds[{}]", i), kMaxSeed);
      if (!s) continue;
      if (!seen.insert(*s).second) {
        r.error(n[i], fmt::format("seeds[{}]", i), "this seed is listed twice");
        continue;
      }
      spec.seeds.push_back(*s);
    }
    if (n.size() == 0) r.error(n, "seeds", "expected at least one seed");
    return;
  }
  if (!r.expect_map(n, "seeds", {"from", "count"})) return;
  if (!n["from"] || !n["count"]) {
    r.error(n, "seeds", "expected a list of seeds or {from: FIRST, count: N}");
    return;
  }
  const auto from = r.whole(n["from"], "seeds.from", kMaxSeed);
  const auto count = r.whole(n["count"], "seeds.count", kMaxRuns);
  if (!from || !count) return;
  if (*count == 0) r.error(n["count"], "seeds.count", "expected at least one seed");
  if (*from + *count > kMaxSeed) r.error(n["count"], "seeds.count", "the seeds run beyond 2^53");
  for (std::uint64_t k = 0; k < *count && *from + k <= kMaxSeed; ++k) spec.seeds.push_back(*from + k);
}

void read_controllers(Reader& r, const YAML::Node& n, SweepSpec& spec) {
  if (!n.IsSequence() || n.size() == 0) {
    r.error(n, "controllers", "expected a list of variants, e.g. [{name: apf, set: {controller.type: apf}}]");
    return;
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node c = n[i];
    const std::string path = fmt::format("controllers[{}]", i);
    if (!r.expect_map(c, path, {"name", "set"})) continue;
    ControllerEntry e;
    e.place = place_of(c);
    const auto name = c["name"] ? r.text(c["name"], path + ".name") : std::nullopt;
    if (!c["name"]) r.error(c, path, "a controller variant needs a name");
    if (!name) continue;
    if (!names.insert(*name).second) {
      r.error(c["name"], path + ".name", fmt::format("a second variant named '{}'", *name));
      continue;
    }
    e.name = *name;
    if (c["set"]) e.settings = r.settings(c["set"], path + ".set");
    spec.controllers.push_back(std::move(e));
  }
}

void read_grid(Reader& r, const YAML::Node& n, SweepSpec& spec) {
  if (!n.IsMap()) {
    r.error(n, "grid", "expected a mapping of scenario keys to lists of values, e.g. {controller.params.k_a: [1, 2]}");
    return;
  }
  for (auto it = n.begin(); it != n.end(); ++it) {
    const auto key = r.key_of(it->first, "grid");
    if (!key) continue;
    const YAML::Node values = it->second;
    const std::string path = "grid." + *key;
    if (!values.IsSequence() || values.size() == 0) {
      r.error(values, path, "expected a list of values");
      continue;
    }
    GridAxis axis{*key, {}};
    std::set<std::string> seen;
    for (std::size_t i = 0; i < values.size(); ++i) {
      Setting s{*key, value_text(values[i]), place_of(values[i])};
      if (!seen.insert(s.value).second) {
        r.error(values[i], fmt::format("{}[{}]", path, i), "this value is listed twice");
        continue;
      }
      axis.values.push_back(std::move(s));
    }
    if (std::any_of(spec.grid.begin(), spec.grid.end(), [&](const GridAxis& a) { return a.key == *key; })) {
      r.error(it->first, path, "duplicate key");
      continue;
    }
    spec.grid.push_back(std::move(axis));
  }
}

void read_draws(Reader& r, const YAML::Node& n, SweepSpec& spec) {
  if (!r.expect_map(n, "draws", {"count", "seed", "keys"})) return;
  if (!n["count"] || !n["keys"]) {
    r.error(n, "draws", "expected count: N and keys: {KEY: {uniform: [LOW, HIGH]}, ...}");
    return;
  }
  if (const auto c = r.whole(n["count"], "draws.count", kMaxRuns)) {
    spec.draws.count = static_cast<std::size_t>(*c);
    if (*c == 0) r.error(n["count"], "draws.count", "expected at least one draw");
  }
  if (n["seed"]) {
    if (const auto s = r.whole(n["seed"], "draws.seed", kMaxSeed)) spec.draws.seed = *s;
  }
  const YAML::Node keys = n["keys"];
  if (!keys.IsMap() || keys.size() == 0) {
    r.error(keys, "draws.keys",
            "expected a mapping of scenario keys to {uniform: [LOW, HIGH]}, "
            "{log_uniform: [LOW, HIGH]} or {choice: [A, B, ...]}");
    return;
  }
  for (auto it = keys.begin(); it != keys.end(); ++it) {
    const auto key = r.key_of(it->first, "draws.keys");
    if (!key) continue;
    const std::string path = "draws.keys." + *key;
    const YAML::Node d = it->second;
    if (!r.expect_map(d, path, {"uniform", "log_uniform", "choice"})) continue;
    if (d.size() != 1) {
      r.error(d, path, "expected one of uniform, log_uniform or choice");
      continue;
    }
    DrawKey k;
    k.key = *key;
    k.place = place_of(d);
    const std::string kind = d.begin()->first.Scalar();
    const YAML::Node v = d.begin()->second;
    if (kind == "choice") {
      k.kind = DrawKey::Kind::choice;
      if (!v.IsSequence() || v.size() == 0) {
        r.error(v, path + ".choice", "expected a list of values");
        continue;
      }
      for (std::size_t i = 0; i < v.size(); ++i) k.choices.push_back({*key, value_text(v[i]), place_of(v[i])});
    } else {
      k.kind = kind == "uniform" ? DrawKey::Kind::uniform : DrawKey::Kind::log_uniform;
      if (!v.IsSequence() || v.size() != 2) {
        r.error(v, path + "." + kind, "expected [LOW, HIGH]");
        continue;
      }
      const auto lo = r.number(v[0], path + "." + kind + "[0]");
      const auto hi = r.number(v[1], path + "." + kind + "[1]");
      if (!lo || !hi) continue;
      if (!(*lo <= *hi)) {
        r.error(v, path + "." + kind, "expected LOW <= HIGH");
        continue;
      }
      if (k.kind == DrawKey::Kind::log_uniform && !(*lo > 0.0)) {
        r.error(v[0], path + "." + kind + "[0]", "a log-uniform range starts above 0");
        continue;
      }
      k.low = *lo;
      k.high = *hi;
    }
    if (std::any_of(spec.grid.begin(), spec.grid.end(), [&](const GridAxis& a) { return a.key == *key; })) {
      r.error(it->first, path, "this key is on the grid too; a key is either on the grid or drawn");
      continue;
    }
    spec.draws.keys.push_back(std::move(k));
  }
}

}  // namespace

SweepSpec parse_spec(const std::string& text, const fs::path& file) {
  if (text.size() > kMaxSpecBytes) {
    throw ScenarioError(
        {{file.string(), 0, 0, fmt::format("the spec is {} bytes; at most {} are read", text.size(), kMaxSpecBytes)}});
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError({{file.string(), e.mark.line + 1, e.mark.column + 1, e.msg}});
  }
  Reader r(file);
  SweepSpec spec;
  spec.file = fs::absolute(file);
  spec.text = text;
  try {
    if (r.expect_map(root, "", {"name", "description", "worlds", "seeds", "controllers", "set", "grid", "draws"})) {
      if (root["name"]) spec.name = r.text(root["name"], "name").value_or("");
      if (spec.name.empty()) spec.name = file.stem().string();
      if (root["description"]) spec.description = r.text(root["description"], "description").value_or("");
      if (root["worlds"]) {
        read_worlds(r, root["worlds"], file, spec);
      } else {
        r.error(root, "", "a sweep needs worlds: [{scenario: FILE}, ...]");
      }
      if (root["seeds"]) {
        read_seeds(r, root["seeds"], spec);
      } else {
        spec.seeds = {1};  // the scenario's own default seed
      }
      if (root["controllers"]) {
        read_controllers(r, root["controllers"], spec);
      } else {
        spec.controllers.push_back({"as-is", {}, {}});  // every world with its own controller
      }
      if (root["set"]) spec.common = r.settings(root["set"], "set");
      if (root["grid"]) read_grid(r, root["grid"], spec);
      if (root["draws"]) read_draws(r, root["draws"], spec);
    }
  } catch (const YAML::Exception& e) {
    r.diagnostics().push_back({file.string(), e.mark.line + 1, e.mark.column + 1, e.msg});
  }
  if (r.diagnostics().empty()) {
    // Counted in doubles: the product of large lists would wrap a size_t.
    double runs = static_cast<double>(spec.worlds.size()) * static_cast<double>(spec.seeds.size()) *
                  static_cast<double>(spec.controllers.size()) *
                  static_cast<double>(std::max<std::size_t>(1, spec.draws.count));
    for (const GridAxis& a : spec.grid) runs *= static_cast<double>(a.values.size());
    if (runs > static_cast<double>(kMaxRuns)) {
      r.diagnostics().push_back(
          {file.string(), 1, 1, fmt::format("the sweep has {:.0f} runs; at most {} are allowed", runs, kMaxRuns)});
    }
  }
  if (!r.diagnostics().empty()) throw ScenarioError(r.diagnostics());
  return spec;
}

SweepSpec load_spec(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    throw ScenarioError(
        {{file.string(), 0, 0, fs::exists(file, ec) ? "the spec is not a regular file" : "no such sweep spec file"}});
  }
  if (fs::file_size(file, ec) > kMaxSpecBytes) {
    throw ScenarioError({{file.string(), 0, 0, fmt::format("the spec is larger than {} bytes", kMaxSpecBytes)}});
  }
  std::ifstream in(file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in && !in.eof()) throw ScenarioError({{file.string(), 0, 0, "cannot read the spec"}});
  return parse_spec(bytes.str(), file);
}

namespace {

// A uniform number in [0, 1) from the generator's next 53 bits: the same
// on every standard library (std::uniform_real_distribution is not), so
// shards on different hosts draw the same values.
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

std::string number_text(double v) { return fmt::format("{}", v); }

// Every draw's values, draw by draw, key by key.
std::vector<std::vector<Setting>> make_draws(const Draws& d) {
  std::vector<std::vector<Setting>> out;
  std::mt19937_64 rng(d.seed);
  for (std::size_t i = 0; i < d.count; ++i) {
    std::vector<Setting> draw;
    for (const DrawKey& k : d.keys) {
      const double u = unit(rng);
      switch (k.kind) {
        case DrawKey::Kind::uniform:
          draw.push_back({k.key, number_text(k.low + u * (k.high - k.low)), k.place});
          break;
        case DrawKey::Kind::log_uniform:
          draw.push_back(
              {k.key, number_text(std::exp(std::log(k.low) + u * (std::log(k.high) - std::log(k.low)))), k.place});
          break;
        case DrawKey::Kind::choice: {
          const auto at =
              std::min(k.choices.size() - 1, static_cast<std::size_t>(u * static_cast<double>(k.choices.size())));
          draw.push_back(k.choices[at]);
          break;
        }
      }
    }
    out.push_back(std::move(draw));
  }
  return out;
}

// Unambiguous text of a list of settings for the keys.
std::string settings_text(const std::vector<std::pair<std::string, std::string>>& s) {
  std::string out;
  for (const auto& [k, v] : s) out += fmt::format("{}:{}={};", k.size(), k, v);
  return out;
}

}  // namespace

std::vector<RunPlan> expand(const SweepSpec& spec) {
  const auto draws = make_draws(spec.draws);
  // The grid's points, the last axis fastest.
  std::vector<std::vector<const Setting*>> points{{}};
  for (const GridAxis& axis : spec.grid) {
    std::vector<std::vector<const Setting*>> next;
    for (const auto& p : points) {
      for (const Setting& v : axis.values) {
        next.push_back(p);
        next.back().push_back(&v);
      }
    }
    points = std::move(next);
  }
  const std::size_t draw_count = std::max<std::size_t>(1, draws.size());
  std::vector<RunPlan> runs;
  for (std::size_t w = 0; w < spec.worlds.size(); ++w) {
    for (std::size_t c = 0; c < spec.controllers.size(); ++c) {
      for (const auto& point : points) {
        for (std::size_t d = 0; d < draw_count; ++d) {
          RunPlan base;
          base.world = w;
          base.controller = c;
          base.settings = spec.common;
          const auto& cs = spec.controllers[c].settings;
          base.settings.insert(base.settings.end(), cs.begin(), cs.end());
          for (const Setting* s : point) {
            base.grid.emplace_back(s->key, s->value);
            base.settings.push_back(*s);
          }
          if (!draws.empty()) {
            base.draw = d;
            for (const Setting& s : draws[d]) {
              base.drawn.emplace_back(s.key, s.value);
              base.settings.push_back(s);
            }
          }
          const std::string group_text = fmt::format(
              "world={}|{}|controller={}|{}|grid={}|draw={}|drawn={}", spec.worlds[w].label, spec.worlds[w].name,
              spec.controllers[c].name, settings_text([&] {
                std::vector<std::pair<std::string, std::string>> all;
                for (const Setting& s : base.settings) all.emplace_back(s.key, s.value);
                return all;
              }()),
              settings_text(base.grid), base.draw ? std::to_string(*base.draw) : "-", settings_text(base.drawn));
          base.group = hash_text(group_text);
          for (const std::uint64_t seed : spec.seeds) {
            RunPlan r = base;
            r.index = runs.size();
            r.seed = seed;
            r.key = hash_text(group_text + fmt::format("|seed={}", seed));
            r.settings.push_back({"seed", std::to_string(seed), {}});
            runs.push_back(std::move(r));
          }
        }
      }
    }
  }
  return runs;
}

std::string spec_hash(const SweepSpec& spec, const std::vector<RunPlan>& runs) {
  std::string all = "formation sweep 1\n";
  for (const WorldEntry& w : spec.worlds) all += fmt::format("world {} {}\n{}\n", w.label, w.text.size(), w.text);
  // A family's instances are the generator's: its version is in their hash
  // through the first seed's world.
  for (const WorldEntry& w : spec.worlds) {
    if (w.family && !runs.empty()) {
      scenario::FamilyOptions o = *w.family;
      o.seed = runs.front().seed;
      try {
        all += scenario::to_yaml(scenario::generate_world(o), {o.family + ".png", {}});
      } catch (const std::exception& e) {
        all += e.what();
      }
    }
  }
  for (const RunPlan& r : runs) all += r.key + "\n";
  return hash_text(all);
}

namespace {

// The label an override from the spec carries into the loader, so its
// errors can be put back at the setting's place in the spec.
std::string label_of(const Setting& s, std::size_t k) { return fmt::format("\x1f{}\x1f{}", k, s.key); }

}  // namespace

namespace {

// The scenario text of a family's instance for the seed, and the
// parameters it drew. A cave's bitmap goes to a file of its own, which the
// text names, and is removed once loaded (by the caller).
struct FamilyText {
  std::string text;
  std::vector<std::pair<std::string, double>> values;
  std::optional<fs::path> map_png;
};

FamilyText family_text(const WorldEntry& world, std::uint64_t seed, const std::string& key) {
  scenario::FamilyOptions o = *world.family;
  o.seed = seed;
  scenario::GenerationReport report;
  scenario::Scenario g;
  try {
    g = scenario::generate_world(o, &report);
  } catch (const std::exception& e) {
    throw ScenarioError({{world.label, 0, 0, fmt::format("seed {}: {}", seed, e.what())}});
  }
  FamilyText out;
  out.values = std::move(report.values);
  scenario::YamlOptions y;
  if (g.map) {
    std::error_code ec;
    const fs::path png =
        fs::temp_directory_path(ec) / fmt::format("formation-sweep-{}-{}-{}.png", ::getpid(), key,
                                                  std::hash<std::thread::id>{}(std::this_thread::get_id()));
    g.map->save_png(png.string());
    out.map_png = png;
    y.map_image = png.string();
  }
  try {
    out.text = scenario::to_yaml(g, y);
  } catch (...) {
    std::error_code ec;
    if (out.map_png) fs::remove(*out.map_png, ec);
    throw;
  }
  return out;
}

}  // namespace

LoadedRun load_run(const SweepSpec& spec, const RunPlan& run) {
  const WorldEntry& world = spec.worlds[run.world];
  std::vector<scenario::Override> overrides;
  overrides.reserve(run.settings.size());
  for (std::size_t k = 0; k < run.settings.size(); ++k) {
    overrides.push_back({run.settings[k].key, run.settings[k].value, label_of(run.settings[k], k)});
  }
  LoadedRun loaded;
  try {
    if (world.family) {
      FamilyText f = family_text(world, run.seed, run.key);
      loaded.world_values = std::move(f.values);
      struct Remove {
        std::optional<fs::path> png;
        ~Remove() {
          std::error_code ec;
          if (png) fs::remove(*png, ec);
        }
      } remove{f.map_png};
      // Named beside the spec, as the family's instance would be written there.
      loaded.scenario =
          scenario::load_text(std::move(f.text), spec.file.parent_path() / (world.name + ".yaml"), overrides);
    } else {
      loaded.scenario = scenario::load_text(world.text, *world.file, overrides);
    }
    return loaded;
  } catch (const ScenarioError& e) {
    std::vector<Diagnostic> placed;
    for (Diagnostic d : e.diagnostics()) {
      if (d.file == world.label && world.family) {
        d.file = spec.file.string();
        d.line = world.place.line;
        d.column = world.place.column;
        d.message = fmt::format("world '{}': {}", world.label, d.message);
      }
      for (std::size_t k = 0; k < run.settings.size(); ++k) {
        if (d.file != overrides[k].label) continue;
        const Setting& s = run.settings[k];
        d.file = spec.file.string();
        d.line = s.place.line;
        d.column = s.place.column;
        d.message = fmt::format("{}={} in world '{}' with controller '{}': {}", s.key, s.value, world.label,
                                spec.controllers[run.controller].name, d.message);
        break;
      }
      placed.push_back(std::move(d));
    }
    throw ScenarioError(std::move(placed));
  }
}

void check_runs(const SweepSpec& spec, const std::vector<RunPlan>& runs) {
  // The seed changes only random choices, never whether a key is valid.
  std::set<std::string> checked;
  for (const RunPlan& r : runs) {
    if (checked.insert(r.group).second) (void)load_run(spec, r);
  }
}

}  // namespace formation::study

#include "study/summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "formation/io/file_error.hpp"
#include "formation/io/text.hpp"
#include "render/chart.hpp"

namespace formation::study {

using io::csv_field;

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

std::vector<GroupSummary> summarize(const std::vector<Row>& rows) {
  std::vector<const Row*> sorted;
  sorted.reserve(rows.size());
  for (const Row& r : rows) sorted.push_back(&r);
  std::sort(sorted.begin(), sorted.end(), [](const Row* a, const Row* b) { return a->index < b->index; });
  std::vector<GroupSummary> groups;
  std::map<std::string, std::size_t> at;
  struct Samples {
    std::vector<double> times;
    std::vector<double> ratios;
    std::vector<double> clearances;
    std::size_t with_goal = 0;
    std::size_t arrived = 0;
  };
  std::vector<Samples> samples;
  for (const Row* r : sorted) {
    auto [it, fresh] = at.try_emplace(r->group, groups.size());
    if (fresh) {
      GroupSummary g;
      g.group = r->group;
      g.world = r->world;
      g.controller = r->controller;
      g.grid = r->grid;
      g.draw = r->draw;
      g.drawn = r->drawn;
      g.first_index = r->index;
      groups.push_back(std::move(g));
      samples.emplace_back();
    }
    GroupSummary& g = groups[it->second];
    Samples& s = samples[it->second];
    const Outcome& o = r->outcome;
    ++g.runs;
    if (o.success()) {
      ++g.successes;
      if (o.time_to_arrive_s) s.times.push_back(*o.time_to_arrive_s);
      if (o.path_ratio) s.ratios.push_back(*o.path_ratio);
    }
    s.with_goal += o.with_goal;
    s.arrived += o.arrived;
    if (o.obstacle_collisions + o.robot_collisions > 0) ++g.contacts;
    if (o.min_clearance_m) s.clearances.push_back(*o.min_clearance_m);
    g.wall_time_s += o.wall_time_s;
  }
  for (std::size_t k = 0; k < groups.size(); ++k) {
    GroupSummary& g = groups[k];
    const Samples& s = samples[k];
    g.success_rate = static_cast<double>(g.successes) / static_cast<double>(g.runs);
    g.success_interval = *wilson_interval(g.successes, g.runs);
    g.arrival_fraction = s.with_goal > 0 ? static_cast<double>(s.arrived) / static_cast<double>(s.with_goal) : 0.0;
    g.time_to_arrive = quartiles(s.times);
    g.path_ratio = quartiles(s.ratios);
    if (!s.clearances.empty()) {
      g.min_clearance_m = *std::min_element(s.clearances.begin(), s.clearances.end());
      g.median_clearance_m = quantile(s.clearances, 0.5);
    }
  }
  return groups;
}

namespace {

template <class T>
std::string opt(const std::optional<T>& v) {
  return v ? fmt::format("{}", *v) : std::string();
}

// A number for a person: 3 significant digits.
std::string g3(double v) { return fmt::format("{:.3g}", v); }

json pairs_object(const std::vector<std::pair<std::string, std::string>>& p) {
  json o = json::object();
  for (const auto& [k, v] : p) o[k] = v;
  return o;
}

json quartiles_json(const std::optional<Quartiles>& q) {
  if (!q) return nullptr;
  return {{"q1", q->q1}, {"median", q->median}, {"q3", q->q3}};
}

template <class T>
json opt_json(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

}  // namespace

std::string summary_csv(const std::vector<GroupSummary>& groups, const std::vector<std::string>& grid_keys,
                        const std::vector<std::string>& draw_keys) {
  std::string out = "group,world,controller";
  for (const auto& k : grid_keys) out += "," + csv_field("grid." + k);
  out += ",draw";
  for (const auto& k : draw_keys) out += "," + csv_field("draw." + k);
  out +=
      ",runs,successes,success_rate,success_low,success_high,arrival_fraction,contacts,time_q1,time_median,time_q3,"
      "ratio_q1,ratio_median,ratio_q3,min_clearance,median_clearance,wall_time\n";
  for (const GroupSummary& g : groups) {
    out += fmt::format("{},{},{}", g.group, csv_field(g.world), csv_field(g.controller));
    for (const auto& k : grid_keys) out += "," + csv_field(value_of(g.grid, k));
    out += "," + opt(g.draw);
    for (const auto& k : draw_keys) out += "," + csv_field(value_of(g.drawn, k));
    const auto& t = g.time_to_arrive;
    const auto& q = g.path_ratio;
    out += fmt::format(",{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", g.runs, g.successes, g.success_rate,
                       g.success_interval.low, g.success_interval.high, g.arrival_fraction, g.contacts,
                       t ? fmt::format("{}", t->q1) : "", t ? fmt::format("{}", t->median) : "",
                       t ? fmt::format("{}", t->q3) : "", q ? fmt::format("{}", q->q1) : "",
                       q ? fmt::format("{}", q->median) : "", q ? fmt::format("{}", q->q3) : "", opt(g.min_clearance_m),
                       opt(g.median_clearance_m), g.wall_time_s);
  }
  return out;
}

std::string summary_json(const std::vector<GroupSummary>& groups, const std::string& name, std::size_t runs_total) {
  json a = json::array();
  std::size_t runs = 0;
  for (const GroupSummary& g : groups) {
    runs += g.runs;
    a.push_back({{"group", g.group},
                 {"world", g.world},
                 {"controller", g.controller},
                 {"grid", pairs_object(g.grid)},
                 {"draw", opt_json(g.draw)},
                 {"drawn", pairs_object(g.drawn)},
                 {"runs", g.runs},
                 {"successes", g.successes},
                 {"success_rate", g.success_rate},
                 {"success_interval", {g.success_interval.low, g.success_interval.high}},
                 {"arrival_fraction", g.arrival_fraction},
                 {"contacts", g.contacts},
                 {"time_to_arrive", quartiles_json(g.time_to_arrive)},
                 {"path_ratio", quartiles_json(g.path_ratio)},
                 {"min_clearance", opt_json(g.min_clearance_m)},
                 {"median_clearance", opt_json(g.median_clearance_m)},
                 {"wall_time", g.wall_time_s}});
  }
  const json j = {{"name", name},
                  {"runs", runs},
                  {"runs_total", runs_total},
                  {"interval", "Wilson score, 95 %"},
                  {"quantiles", "linear interpolation between order statistics (Hyndman-Fan 7)"},
                  {"groups", a}};
  return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

namespace {

// A cell of a Markdown table: a '|' would end it.
std::string md_cell(std::string text) {
  for (std::size_t at = text.find('|'); at != std::string::npos; at = text.find('|', at + 2)) text.insert(at, "\\");
  return text;
}

// A share as a percentage, whole unless that would round a share short
// of all (or above none) to 100 % (or 0 %): 199 of 200 reads 99.5 %.
std::string percent(double fraction) {
  const double p = 100.0 * fraction;
  if (p > 99.5 - 1e-9 && p < 100.0) return fmt::format("{:.1f}", std::floor(10.0 * p) / 10.0);
  if (p > 0.0 && p < 0.5) return fmt::format("{:.1f}", std::ceil(10.0 * p) / 10.0);
  return fmt::format("{:.0f}", p);
}

std::string settings_label(const GroupSummary& g) {
  std::string s;
  for (const auto& [k, v] : g.grid) s += (s.empty() ? "" : ", ") + k + "=" + v;
  if (g.draw) {
    s += (s.empty() ? "" : ", ") + fmt::format("draw {}", *g.draw);
    for (const auto& [k, v] : g.drawn) s += fmt::format(" {}={}", k, v);
  }
  return s;
}

}  // namespace

std::string summary_md(const std::vector<GroupSummary>& groups, const std::string& name, std::size_t runs_total) {
  std::size_t runs = 0;
  for (const GroupSummary& g : groups) runs += g.runs;
  std::string out = fmt::format(
      "# Sweep {}\n\n{} of {} runs finished. Success: every robot with a goal arrived (a formation: its leader "
      "arrived and every follower was in its slot, team_arrived); "
      "the interval is Wilson's 95 % score interval. Arrived: the share of robots with a goal that reached it (a "
      "formation's followers share the leader's goal but stop in their slots, so for a formation it is mostly its "
      "leaders'). Times and path ratios (a single robot's path over its certified "
      "shortest one) are of successful runs: "
      "median [first quartile, third quartile] (linear interpolation between order "
      "statistics).\n",
      md_cell(name), runs, runs_total);
  std::vector<std::string> worlds;
  for (const GroupSummary& g : groups) {
    if (std::find(worlds.begin(), worlds.end(), g.world) == worlds.end()) worlds.push_back(g.world);
  }
  for (const std::string& w : worlds) {
    out += fmt::format("\n## {}\n\n", md_cell(w));
    out +=
        "| controller | settings | runs | success | 95 % interval | arrived | contacts | time to arrive [s] | "
        "path ratio | min clearance [m] |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (const GroupSummary& g : groups) {
      if (g.world != w) continue;
      const auto& t = g.time_to_arrive;
      const auto& q = g.path_ratio;
      out += fmt::format("| {} | {} | {} | {}/{} ({} %) | {:.0f}-{:.0f} % | {} % | {} | {} | {} | {} |\n",
                         md_cell(g.controller), md_cell(settings_label(g)), g.runs, g.successes, g.runs,
                         percent(g.success_rate), 100.0 * g.success_interval.low, 100.0 * g.success_interval.high,
                         percent(g.arrival_fraction), g.contacts,
                         t ? fmt::format("{} [{}, {}]", g3(t->median), g3(t->q1), g3(t->q3)) : "-",
                         q ? fmt::format("{} [{}, {}]", g3(q->median), g3(q->q1), g3(q->q3)) : "-",
                         g.min_clearance_m ? g3(*g.min_clearance_m) : "-");
    }
  }
  return out;
}

namespace {

// A file name's part from any text: letters and digits kept, runs of
// anything else one '-'.
std::string slug(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (keep) {
      out += c;
    } else if (!out.empty() && out.back() != '-') {
      out += '-';
    }
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out.empty() ? "x" : out;
}

// A world's boxes beyond this are left out of its box plot (said in its
// title): the labels would not be legible.
constexpr std::size_t kMaxBoxes = 60;

void write_both(const render::Plot& plot, const fs::path& stem, std::vector<std::string>& written) {
  for (const auto& [ext, format] : {std::pair{".png", render::PlotFormat::png}, {".svg", render::PlotFormat::svg}}) {
    const fs::path file = fs::path(stem.string() + ext);
    render::write_plot(plot, file.string(), format);
    written.push_back(file.string());
  }
}

// Success against `key` in one world (or against the controllers with no
// key), pooled over every other input.
render::Plot success_plot(const std::vector<Row>& rows, const std::string& world, const std::string* key) {
  render::Plot plot;
  plot.title = key ? fmt::format("{}: success against {}", world, *key) : fmt::format("{}: success", world);
  plot.x_label = key ? *key : "controller";
  plot.y_label = "success rate (Wilson 95 %)";
  plot.y_min = 0.0;
  plot.y_max = 1.0;
  std::vector<std::string> controllers;
  std::vector<std::string> values;
  for (const Row& r : rows) {
    if (r.world != world) continue;
    if (std::find(controllers.begin(), controllers.end(), r.controller) == controllers.end()) {
      controllers.push_back(r.controller);
    }
    const std::string v = key ? value_of(r.grid, *key) : r.controller;
    if (std::find(values.begin(), values.end(), v) == values.end()) values.push_back(v);
  }
  // Numbers in their order; on a categorical axis either way, evenly
  // spaced (a grid is often geometric) and with room at the ends for the bars.
  bool numeric = key != nullptr;
  for (const std::string& v : values) numeric = numeric && io::parse_number(v).has_value();
  if (numeric) {
    std::stable_sort(values.begin(), values.end(), [](const std::string& a, const std::string& b) {
      return *io::parse_number(a) < *io::parse_number(b);
    });
  }
  plot.x_categories = values;
  auto add_series = [&](const std::string& name, auto&& belongs) {
    render::Series s;
    s.name = name;
    for (std::size_t i = 0; i < values.size(); ++i) {
      std::size_t n = 0;
      std::size_t ok = 0;
      for (const Row& r : rows) {
        if (r.world != world || !belongs(r) || (key ? value_of(r.grid, *key) : r.controller) != values[i]) continue;
        ++n;
        if (r.outcome.success()) ++ok;
      }
      if (n == 0) continue;
      const Interval ci = *wilson_interval(ok, n);
      s.x.push_back(static_cast<double>(i));
      s.y.push_back(static_cast<double>(ok) / static_cast<double>(n));
      s.y_low.push_back(ci.low);
      s.y_high.push_back(ci.high);
    }
    plot.series.push_back(std::move(s));
  };
  if (key) {
    for (const std::string& c : controllers) add_series(c, [&](const Row& r) { return r.controller == c; });
  } else {
    add_series("all seeds", [](const Row&) { return true; });
  }
  return plot;
}

// A box's name under it: the controller and the settings' values, each
// key by its last part (k_a=0.5), which is what tells the boxes apart.
std::string group_label(const GroupSummary& g) {
  std::string s = g.controller;
  auto last = [](const std::string& key) { return key.substr(key.rfind('.') + 1); };
  for (const auto& [k, v] : g.grid) s += " " + last(k) + "=" + v;
  if (g.draw) s += fmt::format(" draw {}", *g.draw);
  return s;
}

}  // namespace

void write_plots(const std::vector<Row>& rows, const std::vector<GroupSummary>& groups,
                 const std::vector<std::string>& grid_keys, const fs::path& dir, std::vector<std::string>& written) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw io::FileError(fmt::format("cannot create '{}': {}", dir.string(), ec.message()));
  std::vector<std::string> worlds;
  for (const GroupSummary& g : groups) {
    if (std::find(worlds.begin(), worlds.end(), g.world) == worlds.end()) worlds.push_back(g.world);
  }
  for (const std::string& w : worlds) {
    if (grid_keys.empty()) write_both(success_plot(rows, w, nullptr), dir / ("success-" + slug(w)), written);
    for (const std::string& k : grid_keys) {
      write_both(success_plot(rows, w, &k), dir / fmt::format("success-{}-{}", slug(w), slug(k)), written);
    }
    render::Plot box;
    box.x_label = "group (controller, settings)";
    box.y_label = "time to arrive [s]";
    std::size_t in_world = 0;
    for (const GroupSummary& g : groups) {
      if (g.world != w) continue;
      if (++in_world > kMaxBoxes) continue;
      const double x = static_cast<double>(box.x_categories.size());
      box.x_categories.push_back(group_label(g));
      std::vector<double> times;
      std::vector<double> ratios;
      for (const Row& r : rows) {
        if (r.group == g.group && r.outcome.success() && r.outcome.time_to_arrive_s) {
          times.push_back(*r.outcome.time_to_arrive_s);
        }
      }
      if (const auto q = quartiles(times)) {
        box.boxes.push_back({x, *std::min_element(times.begin(), times.end()), q->q1, q->median, q->q3,
                             *std::max_element(times.begin(), times.end())});
      }
    }
    box.title = in_world > kMaxBoxes
                    ? fmt::format("{}: time to arrive, successful runs (first {} of {} groups)", w, kMaxBoxes, in_world)
                    : fmt::format("{}: time to arrive, successful runs", w);
    write_both(box, dir / ("time-" + slug(w)), written);
  }
}

}  // namespace formation::study

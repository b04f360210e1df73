// The formation command line: thin wiring of scenario, sim, io and render.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "formation/build_info.hpp"
#include "formation/control/param_table.hpp"
#include "formation/formation/param_table.hpp"
#include "formation/hardware/x80_plant.hpp"
#include "formation/io/atomic_file.hpp"
#include "formation/io/file_error.hpp"
#include "formation/io/text.hpp"
#include "formation/progress_settings.hpp"
#include "formation/render/final_image.hpp"
#include "formation/run/outputs.hpp"
#include "formation/run/progress.hpp"
#include "formation/run/runner.hpp"
#include "formation/scenario/keys.hpp"
#include "formation/scenario/scenario.hpp"
#include "formation/scenario/standard_world.hpp"
#include "formation/scenario/world_families.hpp"
#include "formation/scenario/writer.hpp"
#include "formation/stop_on_signal.hpp"
#include "formation/sweep_command.hpp"
#include "formation/usage_error.hpp"
#include "formation/world/occupancy_map.hpp"
#include "formation/x80_commands.hpp"

namespace fs = std::filesystem;
using formation::scenario::Override;
using formation::scenario::ScenarioError;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;
// A robot's link failed: no answer at the start, or lost during a run
// (every robot stopped first).
constexpr int kExitLink = 3;
// A run ended by a signal (Ctrl-C, SIGTERM, ...), simulated or on real
// robots: the step under way finished, every output written up to then.
constexpr int kExitInterrupted = 130;

using formation::app::UsageError;

fs::path resolve_or_throw(const std::string& arg) {
  auto path = formation::scenario::resolve(arg);
  if (!path) {
    throw ScenarioError(
        {{arg, 0, 0, "no such scenario file, nor a bundled scenario of that name (see list-scenarios)"}});
  }
  return *path;
}

std::vector<Override> parse_overrides(const std::vector<std::string>& sets) {
  std::vector<Override> out;
  for (const std::string& s : sets) {
    auto o = formation::scenario::parse_override(s);
    if (!o) throw ScenarioError({{"--set " + s, 0, 0, "expected KEY=VALUE, e.g. --set sim.max_time=60"}});
    out.push_back(*o);
  }
  return out;
}

// Resident memory now (Linux /proc/self/statm), or -1 when unknown.
std::int64_t rss_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::int64_t pages = 0;
  std::int64_t resident = 0;
  if (!(statm >> pages >> resident)) return -1;
  return resident * static_cast<std::int64_t>(sysconf(_SC_PAGESIZE));
}

// The peak resident memory (Linux /proc/self/status), or -1 when unknown.
// VmHWM is the kernel's high-water mark, but it is sampled from counters
// that lag the current figure; VmRSS (and `now`, read from statm) are taken
// too, so the peak is never reported below what is resident now.
std::int64_t peak_rss_bytes(std::int64_t now) {
  std::ifstream status("/proc/self/status");
  std::int64_t peak = now;
  std::string key;
  std::int64_t kib = 0;
  std::string unit;
  while (status >> key >> kib >> unit) {
    if (key == "VmHWM:" || key == "VmRSS:") peak = std::max(peak, kib * 1024);
    status.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return peak;
}

struct RunOptions {
  std::string scenario;
  std::string out;
  std::optional<std::string> seed;  // checked by the loader, like the file's seed
  std::vector<std::string> sets;
  int record_every = 0;  // 0: run::default_record_every
  int threads = 1;
  bool no_trajectory = false;
  bool quiet = false;
  std::string layers;  // --layers as typed; empty: the defaults
  formation::run::OutputOptions outputs;
  formation::app::BackendOptions backend;
};

// The picture and animation options shared by run and render.
void add_output_options(CLI::App* cmd, formation::run::OutputOptions& o, std::string& layers) {
  cmd->add_option("--layers", layers,
                  "what every picture, snapshot, GIF and MP4 shows, comma-separated: trails, beams, links, goals, "
                  "scale, caption, all (default: everything but beams in final.*; beams too in snapshots and "
                  "animations of up to 200 robots)");
  cmd->add_option("--snapshots", o.snapshots_every_s,
                  "a picture every S simulated seconds (snap-0010.0s.png, ...); 0: none")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--video", o.video, "write run.mp4 (needs ffmpeg)");
  cmd->add_flag("--gif", o.gif, "write an animated run.gif");
  cmd->add_option("--video-speed", o.video_speed, "simulated seconds per second of video (default: about 20 s in all)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--plots", o.plots, "write plots/ (speed, turn rate, distance to goal, clearance, separation)");
  cmd->add_flag("--replay", o.replay, "write replay.html, an interactive replay for a browser");
  cmd->add_option("--width", o.width_px, "picture width [px]")->check(CLI::Range(200, 8000));
  cmd->add_option("--height", o.height_px, "largest picture height [px]")->check(CLI::Range(200, 8000));
}

void create_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw UsageError{fmt::format("cannot create output directory '{}': {}", dir.string(), ec.message())};
}

void print_outputs(const fs::path& dir, const std::vector<std::string>& written,
                   const std::vector<std::string>& notes) {
  fmt::print("  outputs in {}/\n", dir.string());
  for (const std::string& w : written) fmt::print("    {}\n", w);
  for (const std::string& n : notes) fmt::print("  note: {}\n", n);
}

void check_outputs(const formation::run::OutputOptions& o) {
  auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(o.snapshots_every_s) || (o.video_speed && !finite(*o.video_speed))) {
    throw UsageError{"--snapshots and --video-speed take finite numbers"};
  }
  if (std::isnan(o.from_s) || std::isnan(o.to_s) || o.from_s > o.to_s) {
    throw UsageError{fmt::format("--from {} --to {}: the window must run forward", o.from_s, o.to_s)};
  }
}

// --layers: only the layers named are drawn, in every picture.
formation::render::Layers parse_layers(const std::string& text) {
  using L = formation::render::Layers;
  static constexpr std::pair<std::string_view, bool L::*> kNames[] = {
      {"trails", &L::trails}, {"beams", &L::beams},     {"links", &L::links},
      {"goals", &L::goals},   {"scale", &L::scale_bar}, {"caption", &L::caption}};
  L l{false, false, false, false, false, false};
  std::stringstream in(text);
  std::string name;
  while (std::getline(in, name, ',')) {
    const auto* named =
        std::find_if(std::begin(kNames), std::end(kNames), [&](const auto& n) { return n.first == name; });
    if (name == "all") {
      for (const auto& n : kNames) l.*n.second = true;
    } else if (named != std::end(kNames)) {
      l.*named->second = true;
    } else {
      throw UsageError{
          fmt::format("--layers: unknown layer '{}' (trails, beams, links, goals, scale, caption, all)", name)};
    }
  }
  return l;
}

// What the run summary says of arrivals: for a formation the leader's, its
// followers' apart (they need no goal of their own); else n/M of the M
// robots with a goal.
std::string arrivals_summary(const formation::sim::Simulation& sim) {
  const auto& m = sim.metrics();
  const std::size_t with_goal = sim.goal_count();
  if (const formation::formation::Team* team = sim.team()) {
    const std::size_t leader = team->leader();
    std::string text = fmt::format("leader '{}' ", sim.name(leader));
    if (!sim.goal(leader)) {
      text += "drove its prescribed motion (no goal)";
    } else if (m.robots[leader].arrived) {
      text += fmt::format("arrived at {:.1f} s", *m.robots[leader].arrival_time_s);
    } else {
      text += fmt::format("did not arrive ({:.2f} m from its goal)",
                          formation::geometry::distance(sim.poses()[leader].position, sim.goal(leader)->position));
    }
    const std::size_t followers = sim.robot_count() - 1;
    if (sim.config().stop == formation::sim::StopCondition::team_arrived) {
      const auto& f = *m.formation;
      if (f.team_arrival_time_s)
        return text + fmt::format("; the team was in its slots at {:.1f} s", *f.team_arrival_time_s);
      return text + fmt::format("; {} follower{}, the farthest {:.2f} m from its slot", followers,
                                followers == 1 ? "" : "s", f.final_error_m);
    }
    const std::size_t followers_with_goal = with_goal - (sim.goal(leader) ? 1 : 0);
    const std::size_t followers_arrived = m.arrived_count - (m.robots[leader].arrived ? 1 : 0);
    text += fmt::format("; {} follower{}", followers, followers == 1 ? "" : "s");
    if (followers_with_goal == 0) return text + ", no goals of their own";
    text += fmt::format(", {}/{} at their goal", followers_arrived, followers_with_goal);
    if (followers_with_goal < followers) text += fmt::format(" ({} without one)", followers - followers_with_goal);
    // Followers keep their slots, so they are seldom at the goal when the leader is.
    if (sim.config().stop == formation::sim::StopCondition::leader_arrived) {
      text += " (the run ends when the leader arrives)";
    }
    return text;
  }
  std::string text = fmt::format("arrived {}/{}", m.arrived_count, with_goal);
  if (with_goal < sim.robot_count()) text += fmt::format(" ({} without a goal)", sim.robot_count() - with_goal);
  if (sim.config().stop == formation::sim::StopCondition::first_arrived && m.arrived_count > 0) {
    text += " (the run stops at the first arrival)";
  }
  return text;
}

std::string shape_text(const formation::formation::ShapeState& s) {
  std::string text(formation::formation::to_string(s.kind));
  if (s.kind == formation::formation::ShapeKind::v) {
    text += fmt::format(" {:.3g} deg", formation::geometry::rad_to_deg(s.angle_rad));
  }
  return text;
}

// The run summary on stdout: the stop, the arrivals, the formation's error
// and changes of shape, the contacts.
void print_summary(const formation::scenario::Scenario& scn, const formation::sim::Simulation& sim, double wall) {
  const auto& m = sim.metrics();
  fmt::print("{} ({}): {} after {:.1f} s ({} steps, {:.3f} s wall)\n", scn.name, sim.controller_type(),
             to_string(*sim.stop_reason()), sim.time(), sim.tick(), wall);
  fmt::print("  {}\n", arrivals_summary(sim));
  if (const formation::formation::Team* team = sim.team(); team && m.formation) {
    const formation::sim::FormationMetrics& f = *m.formation;
    const auto& p = team->params();
    fmt::print("  formation {}: error final {:.3f} m, rms {:.3f} m, max {:.3f} m", to_string(p.shape), f.final_error_m,
               f.rms_error_m(), f.max_error_m);
    if (p.settle_time_s > 0.0) fmt::print(" (from {:g} s)", p.settle_time_s);
    fmt::print("\n");
    const auto& events = team->reconfigurations();
    if (events.empty()) {
      fmt::print("  reconfigurations: none\n");
    } else {
      // The first few in full; metrics.json has every one.
      constexpr std::size_t kListed = 8;
      fmt::print("  reconfigurations: {}\n", events.size());
      for (std::size_t k = 0; k < events.size() && k < kListed; ++k) {
        const auto& e = events[k];
        fmt::print("    {:.1f} s: {} -> {} ({})\n", e.time_s, shape_text(e.from), shape_text(e.to), e.why);
      }
      if (events.size() > kListed) fmt::print("    ... {} more in metrics.json\n", events.size() - kListed);
    }
  }
  fmt::print("  collisions {} obstacle / {} robot\n", m.obstacle_collisions, m.robot_collisions);
}

int run_command(RunOptions opt) {
  // First of all: the stop signals are blocked in every thread started
  // after this (the loader's and the simulation's TBB workers among them),
  // so one reaches the waiter rather than ending the process, and the run
  // finishes its step and writes its outputs, on any backend.
  formation::app::StopOnSignal interrupt;
  check_outputs(opt.outputs);
  if (!opt.layers.empty()) opt.outputs.layers = parse_layers(opt.layers);
  const formation::run::ProgressSettings progress_settings = formation::app::progress_settings(opt.quiet);
  const fs::path file = resolve_or_throw(opt.scenario);
  auto overrides = parse_overrides(opt.sets);
  if (opt.seed) overrides.push_back({"seed", *opt.seed, "--seed " + *opt.seed});
  formation::scenario::Scenario scn = formation::scenario::load(file, overrides);
  scn.sim.threads = opt.threads;
  if (!opt.quiet) {
    for (const auto& w : scn.warnings) fmt::print(stderr, "{}\n", formation::scenario::format(w, "warning"));
  }
  if (opt.outputs.snapshots_every_s > 0.0 && scn.sim.max_time_s / opt.outputs.snapshots_every_s > 10000) {
    throw UsageError{fmt::format("--snapshots {} could write {:.0f} pictures over max_time; at most 10000 are allowed",
                                 opt.outputs.snapshots_every_s, scn.sim.max_time_s / opt.outputs.snapshots_every_s)};
  }
  formation::run::Progress progress("formation run", progress_settings);
  formation::run::RunSettings settings;
  settings.out = opt.out.empty() ? fs::path("out") / scn.name : fs::path(opt.out);
  settings.scenario_file = file;
  settings.trajectory = !opt.no_trajectory;
  settings.record_every = opt.record_every;
  settings.outputs = opt.outputs;
  settings.version = formation::app::version();
  settings.commit = formation::app::commit();
  settings.backend = opt.backend.backend;
  settings.addresses = formation::app::robot_addresses(scn, opt.backend);
  settings.stop_requested = [&interrupt] { return interrupt.flag().load(); };
  settings.progress = &progress;
  // A big swarm writes a row per robot per recorded step: unless asked,
  // it keeps about as many rows per step as run::kFullTrajectoryRobots do.
  if (settings.trajectory && settings.record_every == 0 && !opt.quiet) {
    if (const int every = formation::run::default_record_every(scn.robots.size()); every > 1) {
      fmt::print(stderr, "note: {} robots: trajectory.csv keeps one step in {} (--record-every 1 for all)\n",
                 scn.robots.size(), every);
    }
  }
  const fs::path out = settings.out;
  formation::run::Runner runner(scn, std::move(settings));
  auto sim = formation::scenario::make_simulation(scn, formation::app::make_plant(scn, opt.backend, &interrupt));
  const formation::run::RunResult result = runner.run(*sim);
  progress.clear();
  if (!opt.quiet) {
    print_summary(scn, *sim, result.wall_time_s);
    print_outputs(out, result.written, result.notes);
  }
  if (result.end == formation::run::RunEnd::link_lost) {
    fmt::print(stderr, "formation: robot link: {} (at {:.1f} s)\n", result.link_error, sim->time());
    return kExitLink;
  }
  if (const std::string unconfirmed = sim->plant().unconfirmed_stop(); !unconfirmed.empty()) {
    fmt::print(stderr, "formation: robot link: {}: the robots may still be moving\n", unconfirmed);
    return kExitLink;
  }
  if (result.end == formation::run::RunEnd::interrupted) {
    fmt::print(stderr, "formation: interrupted at {:.1f} s; {}\n", sim->time(),
               opt.backend.backend == "sim" ? "outputs written" : "every robot stopped");
    return kExitInterrupted;
  }
  return kExitOk;
}

struct RenderOptions {
  std::string run_dir;
  std::string out;
  std::string format = "png";
  std::string layers;  // --layers as typed; empty: the defaults
  bool quiet = false;
};

int render_command(RenderOptions opt, formation::run::OutputOptions outputs) {
  check_outputs(outputs);
  if (!opt.layers.empty()) outputs.layers = parse_layers(opt.layers);
  formation::run::Progress progress("formation render", formation::app::progress_settings(opt.quiet));
  const fs::path dir = opt.run_dir;
  const formation::run::FinishedRun run = formation::run::read_run(dir);
  const formation::sim::Recording& rec = run.recording;
  const auto format = opt.format == "png"   ? formation::render::ImageFormat::png
                      : opt.format == "svg" ? formation::render::ImageFormat::svg
                      : opt.format == "pdf"
                          ? formation::render::ImageFormat::pdf
                          : throw UsageError{fmt::format("--format: '{}' is not png, svg or pdf", opt.format)};
  outputs.format = format;
  const fs::path out = opt.out.empty() ? dir : fs::path(opt.out);
  create_dir(out);
  std::vector<std::string> written, notes;
  formation::run::write_outputs(run.world, rec, run.scenario.name, out, outputs, written, notes, &progress);
  progress.clear();
  if (!opt.quiet) {
    fmt::print("{}: {} frames of {} robots redrawn\n", dir.string(), rec.frame_count(), rec.robot_count());
    print_outputs(out, written, notes);
  }
  return kExitOk;
}

int validate_command(const std::string& arg, const std::vector<std::string>& sets) {
  const fs::path file = resolve_or_throw(arg);
  const auto scn = formation::scenario::load(file, parse_overrides(sets));
  for (const auto& w : scn.warnings) fmt::print(stderr, "{}\n", formation::scenario::format(w, "warning"));
  std::string map;
  if (scn.map) {
    const auto cell = scn.map->cell_size();
    map = fmt::format(", a {} x {} px map ({:g} x {:g} m cells)", scn.map->cols(), scn.map->rows(), cell.x, cell.y);
  }
  fmt::print("{}: ok: '{}', {} robot{}, {} obstacle{}{}{}, controller {}\n", file.string(), scn.name, scn.robots.size(),
             scn.robots.size() == 1 ? "" : "s", scn.polygons.size() + scn.circles.size(),
             scn.polygons.size() + scn.circles.size() == 1 ? "" : "s", scn.bounds ? ", bounds" : "", map,
             formation::scenario::to_string(scn.controller.type));
  return kExitOk;
}

int list_command() {
  const auto all = formation::scenario::list_bundled();
  std::size_t width = 0;
  for (const auto& b : all) width = std::max(width, b.name.size());
  for (const auto& b : all) fmt::print("{:<{}}  {}\n", b.name, width, b.description);
  if (all.empty()) fmt::print(stderr, "no bundled scenarios under {}\n", formation::scenario::bundled_dir().string());
  return kExitOk;
}

template <class P>
void print_fields(std::span<const formation::control::ParamField<P>> fields) {
  const P defaults{};
  for (const auto& f : fields) {
    if (!f.is_scalar_key()) continue;
    fmt::print("  {:<26} {:>6}  {:<8} {}\n", f.key, f.value_text(defaults), f.unit, f.doc);
  }
}

// The scenario keys under `section` ("" for all): one line each with the
// default, unit, type and range, then the doc; or a Markdown table.
int print_keys(const std::string& section, bool markdown) {
  const std::string prefix = section.empty() ? std::string() : section + ".";
  std::vector<const formation::scenario::KeyInfo*> keys;
  for (const auto& k : formation::scenario::scenario_keys()) {
    if (section.empty() || k.path == section || k.path.starts_with(prefix) || k.path.starts_with(section + "[]"))
      keys.push_back(&k);
  }
  if (keys.empty()) return -1;
  if (markdown) {
    // A '|' inside a cell would end it.
    auto cell = [](std::string text) {
      for (std::size_t at = text.find('|'); at != std::string::npos; at = text.find('|', at + 2)) text.insert(at, "\\");
      return text;
    };
    fmt::print("| key | type | unit | default | range | meaning |\n| --- | --- | --- | --- | --- | --- |\n");
    for (const auto* k : keys) {
      fmt::print("| `{}` | {} | {} | {} | {} | {} |\n", k->path, cell(k->type), k->unit, cell(k->default_value),
                 k->range, cell(k->doc));
    }
    return kExitOk;
  }
  for (const auto* k : keys) {
    std::string facts = k->type;
    if (!k->unit.empty()) facts += ", " + k->unit;
    if (!k->default_value.empty()) facts += ", default " + k->default_value;
    if (!k->range.empty()) facts += ", " + k->range;
    fmt::print("{}  ({})\n    {}\n", k->path, facts, k->doc);
  }
  return kExitOk;
}

int params_command(const std::string& what, bool markdown) {
  namespace control = formation::control;
  if (!markdown && what == "velocity_potential") {
    print_fields(control::velocity_potential_fields());
  } else if (!markdown && what == "apf") {
    print_fields(control::apf_fields());
  } else if (!markdown && what == "leader_follower") {
    fmt::print("controller.params (the leader's navigation, and the followers' avoidance):\n");
    print_fields(control::velocity_potential_fields());
    fmt::print("controller.follower:\n");
    print_fields(control::leader_follower_fields());
    fmt::print("formation:\n");
    print_fields(formation::formation::formation_fields());
  } else if (!markdown && what == "self_organizing") {
    fmt::print("controller.params (every member's navigation; its neighbours are obstacles):\n");
    print_fields(control::velocity_potential_fields());
    fmt::print("controller:\n");
    print_fields(control::self_organizing_fields());
  } else if (print_keys(what, markdown) != kExitOk) {
    throw UsageError{
        fmt::format("'{}' is neither a controller (velocity_potential | apf | leader_follower | "
                    "self_organizing) nor a scenario section (sim, world, goal, robots, controller, "
                    "formation, ...)",
                    what)};
  }
  return kExitOk;
}

struct BenchOptions {
  std::size_t robots = 0;  // 0: 1000 in a standard world, the scenario's own otherwise
  std::int64_t steps = 100;
  int threads = 1;
  std::string world = "cave";
  std::uint64_t seed = 1;
  bool json = false;
  bool quiet = false;
};

// A standard world's or a placement's progress, as the scenario layer
// reports it, shown as stages of `progress`.
formation::scenario::PlacementProgress placement_progress(formation::run::Progress& progress) {
  return [&progress, stage = std::string()](std::string_view name, std::size_t done, std::size_t total) mutable {
    if (name != stage) {
      stage = name;
      progress.stage(stage, total > 0 ? "robots" : "");
    }
    progress.update([&] {
      return formation::run::ProgressState{static_cast<double>(done), static_cast<double>(total),
                                           static_cast<std::int64_t>(done),
                                           total > 0 ? fmt::format("{}/{}", done, total) : std::string()};
    });
  };
}

// The scenario a bench steps: a standard world (docs/worlds.md) of the
// robots asked for, or a scenario file (or bundled name, or a ch8 world by
// its short name) with its robots, or that many placed in its world.
formation::scenario::Scenario bench_scenario(const BenchOptions& opt, formation::run::Progress& progress) {
  if (formation::scenario::is_standard_world(opt.world)) {
    formation::scenario::StandardWorldOptions w;
    w.world = opt.world;
    w.robots = opt.robots == 0 ? 1000 : opt.robots;
    w.seed = opt.seed;
    w.progress = placement_progress(progress);
    try {
      return formation::scenario::standard_world(w);
    } catch (const std::invalid_argument& e) {
      throw UsageError{fmt::format("bench: {}", e.what())};
    }
  }
  const auto resolved = formation::scenario::resolve("thesis/ch8-" + opt.world);
  const fs::path file = resolved ? *resolved : resolve_or_throw(opt.world);
  auto scn = formation::scenario::load(file);
  if (opt.robots != 0 && opt.robots != scn.robots.size()) {
    formation::scenario::PlacementOptions p;
    p.robots = opt.robots;
    p.seed = opt.seed;
    p.progress = placement_progress(progress);
    try {
      formation::scenario::place_robots(scn, p);
    } catch (const formation::scenario::PlacementError& e) {
      throw UsageError{fmt::format("bench: {}: {}", file.string(), e.what())};
    }
  }
  return scn;
}

int bench_command(const BenchOptions& opt) {
  formation::run::Progress progress("formation bench", formation::app::progress_settings(opt.quiet));
  auto scn = bench_scenario(opt, progress);
  scn.sim.threads = opt.threads;
  const fs::path file = scn.file.empty() ? fs::path(scn.name) : scn.file;
  // Step time only: a finished run is rebuilt outside the timed part.
  double wall = 0.0;
  std::uint64_t rays = 0;
  std::int64_t done_steps = 0;
  auto sim = formation::scenario::make_simulation(scn);
  if (sim->done()) throw UsageError{fmt::format("bench: '{}' is over before its first step", file.string())};
  progress.stage("stepping", "steps");
  while (done_steps < opt.steps) {
    if (sim->done()) {
      rays += sim->rays_cast();
      sim = formation::scenario::make_simulation(scn);
    }
    const auto t0 = std::chrono::steady_clock::now();
    std::int64_t k = 0;
    for (; k < opt.steps - done_steps && !sim->done(); ++k) {
      sim->step();
      // Inside the timed part: a counter and a comparison, the clock read only every so often.
      progress.update([&] {
        const std::int64_t n = done_steps + k + 1;
        return formation::run::ProgressState{static_cast<double>(n), static_cast<double>(opt.steps), n,
                                             fmt::format("step {}/{}", n, opt.steps)};
      });
    }
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    done_steps += k;
  }
  progress.clear();
  rays += sim->rays_cast();
  // What the run holds (the scenario, the world, the simulation), apart
  // from the peak, which for a generated world is its generation's.
  const std::int64_t resident = rss_bytes();
  const std::int64_t peak = peak_rss_bytes(resident);
  const double robot_steps = static_cast<double>(done_steps) * static_cast<double>(scn.robots.size());
  const double rps = wall > 0.0 ? robot_steps / wall : 0.0;
  const double rays_ps = wall > 0.0 ? static_cast<double>(rays) / wall : 0.0;
  if (opt.json) {
    nlohmann::json j;
    j["robots"] = scn.robots.size();
    j["steps"] = done_steps;
    j["threads"] = opt.threads;
    j["world"] = opt.world;
    j["wall_time"] = wall;
    j["robot_steps_per_s"] = rps;
    j["rays_per_s"] = rays_ps;
    j["us_per_robot_step"] = rps > 0 ? 1e6 / rps : 0.0;
    j["peak_rss_bytes"] = peak;
    j["rss_bytes"] = resident;
    j["rss_bytes_per_robot"] = resident / static_cast<std::int64_t>(std::max<std::size_t>(1, scn.robots.size()));
    fmt::print("{}\n", j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  } else {
    fmt::print("robots {}  steps {}  threads {}  world {}  wall {:.3f} s\n", scn.robots.size(), done_steps, opt.threads,
               opt.world, wall);
    fmt::print("robot_steps_per_s {:.1f}  ({:.3f} us per robot-step)\n", rps, rps > 0 ? 1e6 / rps : 0.0);
    fmt::print("rays_per_s {:.1f}\npeak_rss_bytes {}\nrss_bytes {} ({} per robot, after the steps)\n", rays_ps, peak,
               resident, resident / static_cast<std::int64_t>(std::max<std::size_t>(1, scn.robots.size())));
  }
  return kExitOk;
}

struct NewOptions {
  std::size_t robots = 0;      // 0: not given
  std::string world = "open";  // a standard world, a world family, or a scenario file
  std::string goal;            // "x,y"; empty: each robot its own
  std::uint64_t seed = 1;
  std::optional<double> area_per_robot;
  std::string out;
  bool quiet = false;
  // A world family's (docs/worlds.md, "Families"): any of them given, or a
  // family's own name, selects the family's generator.
  bool family = false;
  std::string team;                 // single | swarm | v | platoon; empty: single
  std::vector<std::string> params;  // NAME=VALUE or NAME=MIN:MAX
  bool list_worlds = false;
};

// The families and their parameters, as --list-worlds prints them.
void print_world_families() {
  namespace sc = formation::scenario;
  fmt::print(
      "World families (formation new --world NAME --seed S [--team single|swarm|v|platoon] [--robots N]\n"
      "[--param NAME=VALUE|NAME=MIN:MAX]...; docs/worlds.md). Each instance draws every parameter uniformly\n"
      "from its range; --param fixes it or narrows the range, within the limits.\n");
  for (const sc::WorldFamily& f : sc::world_families()) {
    fmt::print("\n{}: {}\n", f.name, f.doc);
    for (const sc::FamilyParam& p : f.params) {
      const std::string unit = p.unit.empty() ? "" : " " + std::string(p.unit);
      fmt::print("  {:<10} {:>6g} to {:<6g}{:<4} {} (limits {:g} to {:g}{})\n", p.name, p.default_min, p.default_max,
                 unit, p.doc, p.limit_min, p.limit_max, p.integer ? ", whole numbers" : "");
    }
  }
}

// --param NAME=VALUE or NAME=MIN:MAX, each name once.
std::map<std::string, formation::scenario::ParamRange, std::less<>> parse_family_params(
    const std::vector<std::string>& params) {
  std::map<std::string, formation::scenario::ParamRange, std::less<>> out;
  for (const std::string& text : params) {
    const UsageError bad{
        fmt::format("--param '{}': expected NAME=VALUE or NAME=MIN:MAX, e.g. --param width=1.2 or "
                    "--param width=0.8:1.5 (formation new --list-worlds lists the names)",
                    text)};
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0) throw bad;
    auto number = [&](std::string_view part) {
      const auto v = formation::io::parse_number(part);
      if (!v) throw bad;
      return *v;
    };
    const std::string_view value = std::string_view(text).substr(eq + 1);
    const auto colon = value.find(':');
    formation::scenario::ParamRange r;
    if (colon == std::string_view::npos) {
      r.min = r.max = number(value);
    } else {
      r.min = number(value.substr(0, colon));
      r.max = number(value.substr(colon + 1));
    }
    if (!out.emplace(text.substr(0, eq), r).second) {
      throw UsageError{fmt::format("--param {}: given twice", text.substr(0, eq))};
    }
  }
  return out;
}

// "x,y" in metres, as --goal takes it.
formation::geometry::Vec2 parse_point(const std::string& text, const char* option) {
  const UsageError bad{fmt::format("{} '{}': expected x,y in metres, e.g. {} 12.5,-3", option, text, option)};
  auto number = [&](std::string_view part) {
    const auto v = formation::io::parse_number(part);
    if (!v) throw bad;
    return *v;
  };
  const auto comma = text.find(',');
  if (comma == std::string::npos) throw bad;
  const std::string_view all(text);
  return {number(all.substr(0, comma)), number(all.substr(comma + 1))};
}

// Writes a scenario of N robots, as the thesis' AutoConfig wrote Stage
// world files: a standard world built for them, or an existing scenario's
// world with them placed in it; the robots listed one by one.
int new_command(const NewOptions& opt) {
  namespace sc = formation::scenario;
  if (opt.list_worlds) {
    print_world_families();
    return kExitOk;
  }
  if (opt.out.empty()) throw UsageError{"--out is required: the scenario file to write"};
  // The family's generator for a family's own name, or for any family
  // option; open, cave and clutter without one are the standard worlds, as
  // they always were.
  const bool family = sc::find_world_family(opt.world) != nullptr &&
                      (!sc::is_standard_world(opt.world) || opt.family || !opt.team.empty() || !opt.params.empty());
  if (!family && (opt.family || !opt.team.empty() || !opt.params.empty())) {
    throw UsageError{
        fmt::format("--family, --team and --param are for a world family (trap, gap, rooms, maze, clutter, "
                    "cave), not --world {}",
                    opt.world)};
  }
  if (!family && opt.robots == 0) throw UsageError{"--robots is required (robots to place)"};
  std::optional<formation::geometry::Vec2> goal;
  if (!opt.goal.empty()) goal = parse_point(opt.goal, "--goal");
  // What validate would refuse is refused here, before the work and before
  // anything is written.
  if (opt.robots > sc::kLimits.max_robots) {
    throw UsageError{
        fmt::format("--robots {}: at most {} robots are allowed in a scenario", opt.robots, sc::kLimits.max_robots)};
  }
  const bool standard = !family && sc::is_standard_world(opt.world);
  if (!standard && !family) {
    // Written over, the world's own file would be lost with its world.
    std::error_code ec;
    const auto source = sc::resolve(opt.world);
    if (source && fs::equivalent(*source, opt.out, ec)) {
      throw UsageError{fmt::format("--out '{}' is the --world file itself; write the new scenario elsewhere", opt.out)};
    }
  }
  formation::run::Progress progress("formation new", formation::app::progress_settings(opt.quiet));
  sc::Scenario scn;
  std::string made;
  try {
    if (family) {
      if (opt.area_per_robot || goal) {
        throw UsageError{
            "--area-per-robot and --goal are for the standard worlds; a family draws its own size and goal"};
      }
      sc::FamilyOptions o;
      o.family = opt.world;
      o.seed = opt.seed;
      const std::string team = opt.team.empty() ? "single" : opt.team;
      const auto travellers = sc::travellers_from(team);
      if (!travellers) throw UsageError{fmt::format("--team '{}': expected single, swarm, v or platoon", opt.team)};
      o.travellers = *travellers;
      // A swarm of five by default; a formation of three, as the thesis' X80 runs.
      o.robots = opt.robots != 0                         ? opt.robots
                 : *travellers == sc::Travellers::single ? 1
                 : *travellers == sc::Travellers::swarm  ? 5
                                                         : 3;
      o.params = parse_family_params(opt.params);
      progress.stage(fmt::format("building a {} world", opt.world), "");
      sc::GenerationReport report;
      scn = sc::generate_world(o, &report);
      made =
          fmt::format("formation new --world {} --seed {} --team {} --robots {}", opt.world, opt.seed, team, o.robots);
      for (const auto& [name, r] : o.params) {
        made += r.min == r.max ? fmt::format(" --param {}={}", name, r.min)
                               : fmt::format(" --param {}={}:{}", name, r.min, r.max);
      }
    } else if (standard) {
      sc::StandardWorldOptions o;
      o.world = opt.world;
      o.robots = opt.robots;
      o.seed = opt.seed;
      if (opt.area_per_robot) o.area_per_robot_m2 = *opt.area_per_robot;
      o.goal = goal;
      o.progress = placement_progress(progress);
      scn = sc::standard_world(o);
    } else {
      if (opt.area_per_robot) {
        throw UsageError{
            "--area-per-robot sizes a standard world (open, cave, clutter); a scenario file's world keeps its size"};
      }
      const auto file = sc::resolve(opt.world);
      if (!file) {
        throw UsageError{
            fmt::format("--world '{}': not a standard world (open, cave, clutter) nor a scenario file", opt.world)};
      }
      scn = sc::load(*file);
      const std::size_t had = scn.robots.size();
      sc::place_robots(scn, {opt.robots, opt.seed, goal, placement_progress(progress)});
      if (!opt.quiet) {
        // Everything but the robots comes from the file; say so, and how the robots were made.
        progress.clear();
        fmt::print(
            stderr, "note: kept {}'s world, {}sim and controller ({}){}; its {} robot{} replaced by {} new: {}\n",
            file->string(), scn.goal ? "goal, " : "", formation::scenario::to_string(scn.controller.type),
            scn.formation ? " and formation" : "", had, had == 1 ? " is" : "s are", opt.robots,
            scn.formation ? "the leader where the file has it, the followers in their slots" : "placed at random");
      }
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError{e.what()};
  } catch (const sc::PlacementError& e) {
    throw UsageError{e.what()};
  }
  scn.name.clear();  // named by the file's stem, as any scenario file without a name
  const fs::path out = opt.out;
  if (out.has_parent_path()) create_dir(out.parent_path());
  sc::YamlOptions yaml;
  if (!family) {
    made = fmt::format("formation new --robots {} --world {} --seed {}", opt.robots, opt.world, opt.seed);
    if (goal) made += fmt::format(" --goal {},{}", goal->x, goal->y);
    if (opt.area_per_robot) made += fmt::format(" --area-per-robot {}", *opt.area_per_robot);
  }
  yaml.comments = {
      fmt::format("Written by {}: robots listed by pose [x m, y m, yaw deg], each with its goal "
                  "unless they share the scenario's.",
                  made)};
  if (family) {
    yaml.comments.push_back(
        "Every robot is certified to reach its goal; shortest_path is the length of its shortest way there for its "
        "footprint and a 0.02 m margin (docs/worlds.md).");
  }
  if (scn.formation) {
    yaml.comments.push_back(family ? "The leader starts at the start, the followers in their slots behind it."
                                   : "The leader starts where the world's file has it, the followers in their slots.");
  }
  std::string also;
  const fs::path png =
      out.parent_path() / (out.stem().string() + (standard || family ? "-" + opt.world : "-map") + ".png");
  if (scn.map) {
    const auto pixels = static_cast<std::uint64_t>(scn.map->cols()) * static_cast<std::uint64_t>(scn.map->rows());
    if (pixels > formation::world::OccupancyMap::kMaxMapPixels) {
      throw UsageError{
          fmt::format("the world's map would be {} x {} px; a map has at most {} pixels (fewer robots, "
                      "or another world)",
                      scn.map->cols(), scn.map->rows(), formation::world::OccupancyMap::kMaxMapPixels)};
    }
    // Beside the scenario, named after it; the file refers to it relatively.
    yaml.map_image = png.filename().string();
  }
  // Followers in their slots can land beyond the coordinates a scenario
  // may have (a leader far out, a wide formation).
  auto far = [](formation::geometry::Vec2 p) {
    return !(std::abs(p.x) <= sc::kLimits.max_coordinate_m && std::abs(p.y) <= sc::kLimits.max_coordinate_m);
  };
  for (const sc::RobotSpec& r : scn.robots) {
    if (far(r.pose.position) || (r.goal && far(r.goal->position))) {
      throw UsageError{fmt::format("robot '{}' would start or end beyond +-{:g} m, which no scenario may", r.name,
                                   sc::kLimits.max_coordinate_m)};
    }
  }
  const std::string text = sc::to_yaml(scn, yaml);
  if (text.size() > sc::kLimits.max_file_bytes) {
    throw UsageError{fmt::format("the scenario would be {} bytes; a scenario file has at most {} (fewer robots)",
                                 text.size(), sc::kLimits.max_file_bytes)};
  }
  if (scn.map) {
    scn.map->save_png(png.string());
    also = fmt::format(" and {}", png.string());
  }
  progress.stage("writing " + out.string(), "");
  // Whole or not at all: a full disk is an error, never a short file.
  formation::io::write_file_atomically(out, text);
  progress.clear();
  if (!opt.quiet) fmt::print("wrote {}{}: {}\n", out.string(), also, scn.description);
  return kExitOk;
}

}  // namespace

// What can throw outside main's try (building the options, printing an
// error in a handler) is out of memory or a broken stderr: terminate is the
// answer to those.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  // A video encoder that dies must show as a write error, not end us.
  std::signal(SIGPIPE, SIG_IGN);
  CLI::App app{"formation: navigation, formations and swarms of differential-drive robots"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "all subcommands' help");
  app.set_version_flag("--version",
                       fmt::format("formation {} (commit {})", formation::app::version(), formation::app::commit()));
  // Every option's help shows its default (subcommands inherit this).
  app.option_defaults()->always_capture_default();

  RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "run a scenario and write metrics.json, trajectory.csv and final.png");
  run_cmd->add_option("scenario", run.scenario, "scenario file, or a bundled name such as thesis/ch8-concave")
      ->required();
  run_cmd->add_option("--out", run.out, "output directory (default out/<scenario name>)");
  run_cmd->add_option("--seed", run.seed, "seed for every random choice (default: the scenario's)");
  run_cmd->add_option("--set", run.sets, "override a scenario key: KEY=VALUE, the value read as YAML")
      ->allow_extra_args(false);
  run_cmd
      ->add_option("--record-every", run.record_every,
                   "keep every K-th step in trajectory.csv (0, the default: every step up to 1000 robots; above, "
                   "about 1000 robots' worth of rows per step)")
      ->check(CLI::Range(0, 1000000));
  run_cmd->add_option("--threads", run.threads, "threads that sense and decide (results do not depend on it)")
      ->check(CLI::Range(1, 1024));
  run_cmd->add_flag("--no-trajectory", run.no_trajectory, "do not write trajectory.csv");
  run_cmd->add_flag("--quiet", run.quiet, "print nothing on success, and no progress");
  add_output_options(run_cmd, run.outputs, run.layers);
  formation::app::add_backend_options(run_cmd, run.backend);

  RenderOptions render_opt;
  formation::run::OutputOptions render_outputs;
  auto* render_cmd = app.add_subcommand("render", "redraw a run directory's pictures from its files");
  render_cmd
      ->add_option("run_dir", render_opt.run_dir, "a run's output directory (with scenario.yaml and trajectory.csv)")
      ->required();
  render_cmd->add_option("--out", render_opt.out, "where to write (default: the run directory)");
  render_cmd->add_option("--format", render_opt.format, "png | svg | pdf");
  render_cmd->add_option("--from", render_outputs.from_s, "start of the time window [s]");
  render_cmd->add_option("--to", render_outputs.to_s, "end of the time window [s] (inf: the end of the run)");
  render_cmd->add_flag("--quiet", render_opt.quiet, "print nothing on success, and no progress");
  add_output_options(render_cmd, render_outputs, render_opt.layers);

  std::string validate_arg;
  auto* validate_cmd = app.add_subcommand("validate", "check a scenario file and report every error");
  validate_cmd->add_option("scenario", validate_arg, "scenario file or bundled name")->required();
  std::vector<std::string> validate_sets;
  validate_cmd->add_option("--set", validate_sets, "override a scenario key as run does: KEY=VALUE, read as YAML");

  auto* list_cmd = app.add_subcommand("list-scenarios", "list the bundled scenarios");

  std::string params_type;
  bool params_markdown = false;
  auto* params_cmd = app.add_subcommand(
      "params", "list the scenario keys with types, units, defaults and ranges: all, a section's, or a controller's");
  params_cmd->add_option("what", params_type,
                         "a controller (velocity_potential | apf | leader_follower | self_organizing) or a "
                         "section (sim, world, goal, robots, controller, formation, ...); default: every key");
  params_cmd->add_flag("--markdown", params_markdown, "print a Markdown table (as in docs/scenario-format.md)");

  BenchOptions bench;
  auto* bench_cmd = app.add_subcommand("bench", "time the sense-decide-act step");
  bench_cmd->add_option("--robots", bench.robots, "robots (default: 1000 in a standard world, else the scenario's)")
      ->check(CLI::Range(1, 10000000))
      ->default_str("");  // the default depends on --world; the text says what it is
  bench_cmd->add_option("--steps", bench.steps, "steps to time")->check(CLI::Range(1, 100000000));
  bench_cmd->add_option("--threads", bench.threads, "worker threads")->check(CLI::Range(1, 1024));
  bench_cmd->add_option("--world", bench.world,
                        "open | cave | clutter (docs/worlds.md; default cave), a ch8 world (no-obstacles, "
                        "one-obstacle, concave, narrow-passage) or a scenario file");
  bench_cmd->add_option("--seed", bench.seed, "seed of the standard world and the placement");
  bench_cmd->add_flag("--json", bench.json, "print a JSON object");
  bench_cmd->add_flag("--quiet", bench.quiet, "no progress on stderr");

  NewOptions new_opt;
  auto* new_cmd = app.add_subcommand(
      "new", "write a scenario: N robots in a standard world or a scenario's world, or a certified world of a family");
  new_cmd
      ->add_option("--robots", new_opt.robots,
                   "robots to place (required for a standard world or a file's; a family's default: single 1, "
                   "swarm 5, v and platoon 3)")
      ->check(CLI::Range(1, 10000000))
      ->default_str("");  // the default depends on the world; the text says what it is
  new_cmd->add_option("--world", new_opt.world,
                      "open | cave | clutter (standard worlds), trap | gap | rooms | maze | clutter | cave (world "
                      "families: with --family, --team or --param for clutter and cave), or a scenario file whose "
                      "world to use (docs/worlds.md)");
  new_cmd->add_flag("--family", new_opt.family, "build clutter or cave as a world family, not the standard world");
  new_cmd->add_option("--team", new_opt.team, "a family's travellers: single | swarm | v | platoon (default single)");
  new_cmd
      ->add_option("--param", new_opt.params,
                   "a family's parameter: NAME=VALUE fixes it, NAME=MIN:MAX narrows its range (repeatable; default: "
                   "every parameter drawn from its default range, see --list-worlds)")
      ->allow_extra_args(false);
  new_cmd->add_flag("--list-worlds", new_opt.list_worlds, "list the world families and their parameters, and exit");
  new_cmd->add_option("--goal", new_opt.goal,
                      "x,y: one goal for every robot [m] (default: each its start mirrored through the centre)");
  // Checked as text: parsed, "-1" would wrap to 2^64 - 1.
  const CLI::Validator whole_number(
      [](std::string& text) {
        return text.find_first_not_of("0123456789") == std::string::npos && !text.empty()
                   ? std::string()
                   : "expected a whole number >= 0, got '" + text + "'";
      },
      "UINT");
  new_cmd->add_option("--seed", new_opt.seed, "seed for the world and the placement")->check(whole_number);
  new_cmd->add_option("--area-per-robot", new_opt.area_per_robot,
                      "free area per robot in a standard world [m^2] (default 2.5)");
  new_cmd->add_option("--out", new_opt.out,
                      "the scenario file to write (a cave's bitmap goes beside it); no default: required but with "
                      "--list-worlds");
  new_cmd->add_flag("--quiet", new_opt.quiet, "print nothing on success, and no progress");

  formation::app::EmulatorOptions emulator_opt;
  auto* emulator_cmd = formation::app::add_emulator_command(app, emulator_opt);
  formation::app::TeleopCliOptions teleop_opt;
  auto* teleop_cmd = formation::app::add_teleop_command(app, teleop_opt);
  formation::app::SweepCliOptions sweep_opt;
  const formation::app::SweepCommands sweep_cmds = formation::app::add_sweep_command(app, sweep_opt);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  try {
    if (*run_cmd) return run_command(run);
    if (*render_cmd) return render_command(render_opt, render_outputs);
    if (*validate_cmd) return validate_command(validate_arg, validate_sets);
    if (*list_cmd) return list_command();
    if (*params_cmd) return params_command(params_type, params_markdown);
    if (*bench_cmd) return bench_command(bench);
    if (*new_cmd) return new_command(new_opt);
    if (*emulator_cmd) return formation::app::emulator_command(emulator_opt);
    if (*teleop_cmd) return formation::app::teleop_command(teleop_opt);
    if (*sweep_cmds.sweep) return formation::app::sweep_command(sweep_opt, sweep_cmds);
  } catch (const ScenarioError& e) {
    for (const auto& d : e.diagnostics()) fmt::print(stderr, "{}\n", formation::scenario::format(d));
    return kExitBadInput;
  } catch (const UsageError& e) {
    fmt::print(stderr, "formation: error: {}\n", e.message);
    return kExitBadInput;
  } catch (const formation::io::FileError& e) {
    fmt::print(stderr, "formation: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const formation::world::MapError& e) {
    fmt::print(stderr, "formation: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    // What the library refuses of the values it was given: the user's.
    fmt::print(stderr, "formation: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const formation::hardware::AddressError& e) {
    fmt::print(stderr, "formation: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const formation::hardware::Interrupted& e) {
    fmt::print(stderr, "formation: {}\n", e.what());
    return kExitInterrupted;
  } catch (const formation::hardware::LinkError& e) {
    fmt::print(stderr, "formation: robot link: {}\n", e.what());
    return kExitLink;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "formation: error: out of memory (is the scenario much larger than intended?)\n");
    return kExitInternal;
  } catch (const std::exception& e) {
    fmt::print(stderr, "formation: internal error: {}\n", e.what());
    return kExitInternal;
  }
  return kExitInternal;
}

// libFuzzer target for the scenario loader: any text, loaded as a scenario
// file (within a budget of work, kBudget), must either load into a
// scenario within those limits or be refused with diagnostics; nothing else may escape, crash
// or trip a sanitizer. Built with clang (-fsanitize=fuzzer,address,
// undefined,float-cast-overflow) and run for a bounded time by `make test`
// (tests/CMakeLists.txt). FORMATION_FUZZ_FILE names the text as a file in
// tests/fuzz/, so a map image such as corpus/png_map/grey8.png is found.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "formation/scenario/scenario.hpp"

namespace sc = formation::scenario;

namespace {

// The loader's limits, but a smaller budget of work per input: at the real
// limits one input (a million robots to place) would take the whole run.
constexpr sc::Limits kBudget = [] {
  sc::Limits l;
  l.max_robots = 2000;
  l.max_polygon_vertices = 2000;
  l.max_total_vertices = 20000;
  l.max_file_bytes = 1 << 16;
  return l;
}();

bool within_limits(formation::geometry::Vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::abs(p.x) <= kBudget.max_coordinate_m &&
         std::abs(p.y) <= kBudget.max_coordinate_m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const sc::Scenario s = sc::load_text(std::move(text), FORMATION_FUZZ_FILE, {}, kBudget);
    if (s.robots.empty() || s.robots.size() > kBudget.max_robots) __builtin_trap();
    for (const sc::RobotSpec& r : s.robots) {
      if (!within_limits(r.pose.position) || !std::isfinite(r.pose.theta)) __builtin_trap();
      if (r.goal && !within_limits(r.goal->position)) __builtin_trap();
    }
    if (!(s.sim.dt_s > 0.0) || !std::isfinite(s.sim.max_time_s)) __builtin_trap();
    // The world it describes is built and asked about each start.
    const formation::world::World w = s.make_world();
    for (const sc::RobotSpec& r : s.robots) {
      if (std::isnan(w.signed_distance(r.pose.position, 1.0))) __builtin_trap();
    }
  } catch (const sc::ScenarioError& e) {
    if (e.diagnostics().empty()) __builtin_trap();
    for (const sc::Diagnostic& d : e.diagnostics()) {
      if (d.message.empty() || sc::format(d).empty()) __builtin_trap();
    }
  }
  return 0;
}

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "formation/study/row.hpp"
#include "formation/study/spec.hpp"
#include "study/summary.hpp"
#include "support/files.hpp"

namespace formation::study {
namespace {

namespace fs = std::filesystem;

constexpr const char* kWorld = R"(name: open
sim: {max_time: 5}
goal: {position: [3, 0]}
robots:
  - pose: [0, 0, 0]
)";

// A spec beside a scenario file of its own.
fs::path spec_dir(const std::string& name) {
  const fs::path dir = testing::fresh_dir(name);
  std::ofstream(dir / "open.yaml") << kWorld;
  return dir;
}

SweepSpec parse(const std::string& name, const std::string& text) {
  const fs::path dir = spec_dir(name);
  return parse_spec(text, dir / "spec.yaml");
}

std::vector<scenario::Diagnostic> errors_of(const std::string& name, const std::string& text) {
  try {
    (void)parse(name, text);
  } catch (const scenario::ScenarioError& e) {
    return e.diagnostics();
  }
  return {};
}

TEST(Spec, ExpandsTheCartesianProductSeedsInnermost) {
  const SweepSpec spec = parse("expand", R"(worlds: [{scenario: open.yaml}]
seeds: [4, 5]
controllers:
  - {name: vp}
  - {name: apf, set: {controller.type: apf}}
set: {sim.max_time: 2}
grid: {controller.params.k_a: [0.5, 1], sim.dt: [0.1]}
)");
  const auto runs = expand(spec);
  ASSERT_EQ(runs.size(), 8u);
  EXPECT_EQ(runs[0].seed, 4u);
  EXPECT_EQ(runs[1].seed, 5u);
  EXPECT_EQ(runs[0].group, runs[1].group);
  EXPECT_NE(runs[0].key, runs[1].key);
  EXPECT_NE(runs[0].group, runs[2].group);
  EXPECT_EQ(runs[2].grid[0].second, "1");
  EXPECT_EQ(runs[4].controller, 1u);
  // Common, controller, grid, then the seed: a later one wins, as with --set.
  const auto& s = runs[4].settings;
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(s[0].key, "sim.max_time");
  EXPECT_EQ(s[1].key, "controller.type");
  EXPECT_EQ(s[2].key, "controller.params.k_a");
  EXPECT_EQ(s[3].key, "sim.dt");
  EXPECT_EQ(s[4].key, "seed");
  EXPECT_EQ(s[4].value, "4");
  std::set<std::string> keys;
  for (const auto& r : runs) keys.insert(r.key);
  EXPECT_EQ(keys.size(), runs.size());
  // The same spec again: the same keys and hash.
  const auto again = expand(spec);
  EXPECT_EQ(again[7].key, runs[7].key);
  EXPECT_EQ(spec_hash(spec, again), spec_hash(spec, runs));
}

TEST(Spec, SettingsApplyAsSetDoes) {
  const SweepSpec spec = parse("apply", R"(worlds: [{scenario: open.yaml}]
seeds: {from: 7, count: 1}
controllers: [{name: apf, set: {controller.type: apf}}]
set: {sim.max_time: 3}
)");
  const auto runs = expand(spec);
  const scenario::Scenario scn = load_run(spec, runs[0]).scenario;
  EXPECT_EQ(scn.controller.type, ::formation::scenario::ControllerType::apf);
  EXPECT_DOUBLE_EQ(scn.sim.max_time_s, 3.0);
  EXPECT_EQ(scn.seed, 7u);
  // As formation run --set would load it.
  const scenario::Scenario same =
      scenario::load(spec.file.parent_path() / "open.yaml",
                     {{"sim.max_time", "3", {}}, {"controller.type", "apf", {}}, {"seed", "7", {}}});
  EXPECT_EQ(same.effective_yaml, scn.effective_yaml);
}

TEST(Spec, ABadSettingIsPlacedInTheSpec) {
  const SweepSpec spec = parse("bad_setting", "worlds: [{scenario: open.yaml}]\ngrid:\n  sim.max_time: [1, -2]\n");
  const auto runs = expand(spec);
  try {
    check_runs(spec, runs);
    FAIL() << "a negative max_time was taken";
  } catch (const scenario::ScenarioError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u);
    const auto& d = e.diagnostics()[0];
    EXPECT_EQ(d.file, spec.file.string());
    EXPECT_EQ(d.line, 3);
    EXPECT_EQ(d.column, 21);
    EXPECT_NE(d.message.find("sim.max_time=-2"), std::string::npos) << d.message;
  }
}

TEST(Spec, UnknownKeysAndBadValuesAreRefusedWhereTheyAre) {
  auto d = errors_of("unknown", "worlds: [{scenario: open.yaml}]\nseedz: [1]\n");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].line, 2);
  EXPECT_EQ(d[0].column, 1);
  EXPECT_NE(d[0].message.find("unknown key 'seedz'"), std::string::npos);
  d = errors_of("dup_seed", "worlds: [{scenario: open.yaml}]\nseeds: [1, 2, 1]\n");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].column, 15);
  d = errors_of("family", "worlds: [{family: tarp}]\n");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NE(d[0].message.find("no world family 'tarp' (expected one of: trap, gap"), std::string::npos) << d[0].message;
  d = errors_of("family_param", "worlds:\n  - family: gap\n    params: {widht: 1}\n");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].line, 3);
  EXPECT_NE(d[0].message.find("unknown key 'widht'"), std::string::npos) << d[0].message;
  d = errors_of("family_travellers", "worlds: [{family: gap, travellers: crowd}]\n");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NE(d[0].message.find("single, swarm, v or platoon"), std::string::npos);
  d = errors_of("log", "worlds: [{scenario: open.yaml}]\ndraws: {count: 1, keys: {sim.dt: {log_uniform: [0, 1]}}}\n");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NE(d[0].message.find("starts above 0"), std::string::npos);
  EXPECT_TRUE(errors_of("ok", "worlds: [{scenario: open.yaml}]\n").empty());
}

TEST(Spec, AFamilyWorldIsTheSameForEveryControllerAndChangesWithTheSeed) {
  const SweepSpec spec = parse("family", R"(worlds: [{family: gap}]
seeds: [1, 2]
controllers:
  - {name: vp}
  - {name: slow, set: {controller.params.v_max: 0.2}}
set: {sim.max_time: 2}
)");
  const auto runs = expand(spec);
  ASSERT_EQ(runs.size(), 4u);
  const LoadedRun a1 = load_run(spec, runs[0]);
  const LoadedRun a2 = load_run(spec, runs[1]);
  const LoadedRun b1 = load_run(spec, runs[2]);
  EXPECT_EQ(runs[2].seed, 1u);
  // Controllers are compared on the same worlds.
  ASSERT_EQ(a1.scenario.polygons.size(), b1.scenario.polygons.size());
  EXPECT_EQ(a1.scenario.polygons[0].vertices().front().x, b1.scenario.polygons[0].vertices().front().x);
  EXPECT_EQ(a1.world_values, b1.world_values);
  EXPECT_NE(a1.world_values, a2.world_values);
  EXPECT_DOUBLE_EQ(b1.scenario.controller.velocity_potential.v_max, 0.2);
  ASSERT_EQ(a1.scenario.robots.size(), 1u);
  ASSERT_TRUE(a1.scenario.robots[0].shortest_path_m.has_value());
  EXPECT_GT(*a1.scenario.robots[0].shortest_path_m, 0.0);
  EXPECT_EQ(a1.scenario.seed, 1u);
}

TEST(Spec, DrawsAreSeededAndWithinTheirRanges) {
  const std::string text = R"(worlds: [{scenario: open.yaml}]
draws:
  count: 50
  seed: 11
  keys:
    sim.max_time: {uniform: [2, 4]}
    controller.params.k_a: {log_uniform: [0.01, 100]}
    controller.type: {choice: [apf, velocity_potential]}
)";
  const auto a = expand(parse("draws_a", text));
  const auto b = expand(parse("draws_b", text));
  ASSERT_EQ(a.size(), 50u);
  std::set<std::string> types;
  double least = 1e9;
  double most = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].drawn, b[i].drawn);
    EXPECT_EQ(a[i].draw, i);
    const double t = std::stod(a[i].drawn[0].second);
    EXPECT_GE(t, 2.0);
    EXPECT_LE(t, 4.0);
    const double k = std::stod(a[i].drawn[1].second);
    least = std::min(least, k);
    most = std::max(most, k);
    types.insert(a[i].drawn[2].second);
  }
  // Log-uniform over 4 decades: some below 0.1 and some above 10.
  EXPECT_LT(least, 0.1);
  EXPECT_GT(most, 10.0);
  EXPECT_EQ(types.size(), 2u);
}

Row row(const std::string& group, std::size_t index, bool ok, double time, std::int64_t hits, double clearance) {
  Row r;
  r.index = index;
  r.group = group;
  r.world = "w";
  r.controller = "c";
  r.outcome.with_goal = 2;
  r.outcome.arrived = ok ? 2 : 1;
  r.outcome.all_arrived = ok;
  if (ok) r.outcome.time_to_arrive_s = time;
  r.outcome.obstacle_collisions = hits;
  r.outcome.min_clearance_m = clearance;
  return r;
}

TEST(Summary, GroupsByEveryInputButTheSeed) {
  const std::vector<Row> rows = {row("b", 3, true, 10.0, 0, 0.5), row("a", 0, true, 20.0, 1, 0.2),
                                 row("a", 1, false, 0.0, 0, 0.4), row("a", 2, true, 40.0, 0, 0.3)};
  const auto groups = summarize(rows);
  ASSERT_EQ(groups.size(), 2u);
  const GroupSummary& a = groups[0];  // by first run
  EXPECT_EQ(a.group, "a");
  EXPECT_EQ(a.runs, 3u);
  EXPECT_EQ(a.successes, 2u);
  EXPECT_DOUBLE_EQ(a.success_rate, 2.0 / 3.0);
  EXPECT_NEAR(a.success_interval.low, 0.207659, 1e-5);  // Wilson's 2/3
  EXPECT_NEAR(a.success_interval.high, 0.938510, 1e-5);
  EXPECT_DOUBLE_EQ(a.arrival_fraction, 5.0 / 6.0);
  EXPECT_EQ(a.contacts, 1u);
  ASSERT_TRUE(a.time_to_arrive.has_value());
  EXPECT_DOUBLE_EQ(a.time_to_arrive->median, 30.0);  // of the successful runs: 20 and 40
  EXPECT_DOUBLE_EQ(a.time_to_arrive->q1, 25.0);
  EXPECT_DOUBLE_EQ(*a.min_clearance_m, 0.2);
  EXPECT_DOUBLE_EQ(*a.median_clearance_m, 0.3);
  EXPECT_EQ(groups[1].runs, 1u);
  const std::string md = summary_md(groups, "t", 4);
  EXPECT_NE(md.find("| c |  | 3 | 2/3 (67 %) | 21-94 % | 83 % | 1 | 30 [25, 35] | - | 0.2 |"), std::string::npos) << md;
}

TEST(Summary, AShareShortOfAllIsNotRoundedToAll) {
  // 199 of 200 runs (399 of 400 robots) and 1 of 400: not "100 %", "0 %".
  std::vector<Row> rows;
  for (std::size_t k = 0; k < 200; ++k) rows.push_back(row("a", k, k != 7, 10.0, 0, 0.5));
  const std::string md = summary_md(summarize(rows), "t", 200);
  EXPECT_NE(md.find("| 199/200 (99.5 %) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 99.7 % |"), std::string::npos) << md;  // 399 of 400 robots: 99.75 floored
  std::vector<Row> few;
  for (std::size_t k = 0; k < 400; ++k) few.push_back(row("b", k, k == 3, 10.0, 0, 0.5));
  const std::string low = summary_md(summarize(few), "t", 400);
  EXPECT_NE(low.find("| 1/400 (0.3 %) |"), std::string::npos) << low;
  EXPECT_NE(summary_md(summarize({row("c", 0, true, 1.0, 0, 0.5)}), "t", 1).find("| 1/1 (100 %) |"), std::string::npos);
}

TEST(Rows, AJsonLineReadsBackAndATornOneDoesNot) {
  Row r = row("g", 5, true, 12.5, 2, 0.125);
  r.key = "0123456789abcdef";
  r.grid = {{"controller.params.k_a", "0.5"}};
  r.overrides = {{"sim.max_time", "4"}, {"controller.params.k_a", "0.5"}};
  r.outcome.leader_arrived = true;
  const std::string line = to_json_line(r);
  const auto back = parse_json_line(line);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(to_json_line(*back), line);
  EXPECT_FALSE(parse_json_line(line.substr(0, line.size() - 3)).has_value());
  EXPECT_FALSE(parse_json_line("").has_value());
}

}  // namespace
}  // namespace formation::study

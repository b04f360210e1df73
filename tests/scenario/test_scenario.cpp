#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "formation/control/param_table.hpp"
#include "formation/geometry/angle.hpp"
#include "formation/scenario/scenario.hpp"
#include "formation/scenario/writer.hpp"

namespace fs = std::filesystem;
using formation::geometry::kPi;
using formation::geometry::Vec2;
namespace control = formation::control;
namespace sc = formation::scenario;

namespace {

constexpr double kTol = 1e-12;     // values read from text and converted once
constexpr double kRadius = 0.19;   // the X80's footprint [m]
constexpr double kContact = 1e-9;  // slack for a footprint exactly touching

const fs::path kSource = FORMATION_SOURCE_DIR;
const fs::path kBadDir = kSource / "tests" / "scenarios" / "bad";

// A small scenario written to a temp file; the name keeps files of
// different tests apart.
fs::path write_scenario(const std::string& name, const std::string& text) {
  const fs::path p = fs::path(::testing::TempDir()) / ("formation_test_scenario_" + name + ".yaml");
  std::ofstream(p) << text;
  return p;
}

// The diagnostics of a load that must fail; a failure when it loads.
std::vector<sc::Diagnostic> load_errors(const fs::path& file, const std::vector<sc::Override>& overrides = {}) {
  try {
    sc::load(file, overrides);
  } catch (const sc::ScenarioError& e) {
    return e.diagnostics();
  }
  ADD_FAILURE() << file << " loaded without error";
  return {};
}

std::string dump(const std::vector<sc::Diagnostic>& ds) {
  std::string out;
  for (const auto& d : ds) out += "  " + sc::format(d) + "\n";
  return out;
}

sc::Override set_key(const std::string& text) {
  auto o = sc::parse_override(text);
  EXPECT_TRUE(o) << text;
  return o.value_or(sc::Override{});
}

// ---------------------------------------------------------------- bad files

struct Expectation {
  int line = 0;
  int column = 0;
  std::string substring;
};

std::vector<Expectation> read_expectations(const fs::path& file) {
  static const std::regex kExpect(R"(^# expect: (\d+):(\d+): (.+)$)");
  std::vector<Expectation> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, kExpect)) out.push_back({std::stoi(m[1]), std::stoi(m[2]), m[3]});
  }
  return out;
}

std::vector<fs::path> bad_files() {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(kBadDir, ec)) {
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

class BadScenario : public ::testing::TestWithParam<fs::path> {};

TEST_P(BadScenario, ReportsEveryExpectedError) {
  const fs::path file = GetParam();
  const auto expected = read_expectations(file);
  ASSERT_FALSE(expected.empty()) << file << " has no '# expect: LINE:COLUMN: SUBSTRING' line";
  const auto diags = load_errors(file);
  for (const Expectation& e : expected) {
    const bool found = std::any_of(diags.begin(), diags.end(), [&](const sc::Diagnostic& d) {
      return d.file == file.string() && d.line == e.line && d.column == e.column &&
             d.message.find(e.substring) != std::string::npos;
    });
    EXPECT_TRUE(found) << "expected " << e.line << ":" << e.column << ": " << e.substring << "\ngot:\n" << dump(diags);
  }
  // One expectation per problem: nothing reported that the file does not announce.
  EXPECT_EQ(diags.size(), expected.size()) << dump(diags);
}

INSTANTIATE_TEST_SUITE_P(Files, BadScenario, ::testing::ValuesIn(bad_files()),
                         [](const ::testing::TestParamInfo<fs::path>& param) {
                           std::string n = param.param.stem().string();
                           std::replace_if(
                               n.begin(), n.end(), [](unsigned char c) { return !std::isalnum(c); }, '_');
                           return n;
                         });

TEST(BadScenarioFiles, ThereAreAtLeastThirty) { EXPECT_GE(bad_files().size(), 30u); }

TEST(BadScenarioFiles, SeveralErrorsAreAllReported) {
  const auto diags = load_errors(kBadDir / "several_errors.yaml");
  EXPECT_GE(diags.size(), 5u) << dump(diags);
  std::set<int> lines;
  for (const auto& d : diags) lines.insert(d.line);
  EXPECT_GE(lines.size(), 5u) << "errors on different lines, each at its own line\n" << dump(diags);
}

TEST(Diagnostics, FormatHasFileLineColumn) {
  EXPECT_EQ(sc::format({"a.yaml", 3, 7, "sim.dt: bad"}), "a.yaml:3:7: error: sim.dt: bad");
  EXPECT_EQ(sc::format({"a.yaml", 3, 7, "odd"}, "warning"), "a.yaml:3:7: warning: odd");
  // Without a position (the whole file, or a --set) it is put at 1:1, so every message has one shape.
  EXPECT_EQ(sc::format({"--set sim.dt=-1", 0, 0, "sim.dt: bad"}), "--set sim.dt=-1:1:1: error: sim.dt: bad");
}

TEST(Diagnostics, ErrorTextListsEveryDiagnostic) {
  const sc::ScenarioError e({{"a.yaml", 1, 2, "first"}, {"a.yaml", 3, 4, "second"}});
  EXPECT_STREQ(e.what(), "a.yaml:1:2: error: first\na.yaml:3:4: error: second");
  ASSERT_EQ(e.diagnostics().size(), 2u);
  EXPECT_EQ(e.diagnostics()[1].line, 3);
}

TEST(Load, MissingFileIsAnError) {
  const fs::path p = fs::path(::testing::TempDir()) / "formation_test_scenario_does_not_exist.yaml";
  const auto diags = load_errors(p);
  ASSERT_EQ(diags.size(), 1u);
  EXPECT_EQ(diags[0].file, p.string());
  EXPECT_NE(diags[0].message.find("cannot open"), std::string::npos);
}

// ---------------------------------------------------------------- bundled

TEST(Bundled, EveryBundledScenarioLoads) {
  const auto all = sc::list_bundled();
  ASSERT_FALSE(all.empty());
  for (const auto& b : all) {
    SCOPED_TRACE(b.file.string());
    try {
      const sc::Scenario s = sc::load(b.file);
      EXPECT_FALSE(s.robots.empty());
      EXPECT_TRUE(s.warnings.empty()) << dump(s.warnings);
      EXPECT_NE(sc::make_simulation(s), nullptr);
    } catch (const sc::ScenarioError& e) {
      ADD_FAILURE() << e.what();
    }
  }
}

TEST(Bundled, ListHasTheFourChapter8ScenariosWithDescriptions) {
  const auto all = sc::list_bundled();
  std::vector<std::string> ch8;
  for (const auto& b : all) {
    if (b.name.starts_with("thesis/ch8-")) {
      ch8.push_back(b.name);
      EXPECT_FALSE(b.description.empty()) << b.name;
      EXPECT_TRUE(fs::is_regular_file(b.file)) << b.file;
    }
  }
  EXPECT_EQ(ch8, (std::vector<std::string>{"thesis/ch8-concave", "thesis/ch8-narrow-passage", "thesis/ch8-no-obstacles",
                                           "thesis/ch8-one-obstacle"}));
  EXPECT_TRUE(std::is_sorted(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.name < b.name; }));
}

TEST(Bundled, ResolveFindsABundledNameAndAFile) {
  const auto p = sc::resolve("thesis/ch8-concave");
  ASSERT_TRUE(p);
  EXPECT_TRUE(fs::equivalent(*p, kSource / "scenarios" / "thesis" / "ch8-concave.yaml"));
  EXPECT_EQ(sc::load(*p).name, "thesis/ch8-concave");

  const fs::path file = write_scenario("resolve", "robots: []\n");
  const auto q = sc::resolve(file.string());
  ASSERT_TRUE(q);
  EXPECT_EQ(*q, file);

  EXPECT_FALSE(sc::resolve("thesis/no-such-scenario"));
}

TEST(Bundled, DirectoryComesFromTheEnvironment) {
  const char* old = std::getenv("FORMATION_SCENARIOS");
  const std::optional<std::string> saved = old ? std::optional<std::string>(old) : std::nullopt;
  const fs::path dir = fs::path(::testing::TempDir()) / "formation_test_bundled";
  fs::create_directories(dir / "mine");
  std::ofstream(dir / "mine" / "demo.yaml") << "description: a demo\nrobots: []\n";
  ::setenv("FORMATION_SCENARIOS", dir.c_str(), 1);
  const auto all = sc::list_bundled();
  const auto resolved = sc::resolve("mine/demo");
  if (saved) {
    ::setenv("FORMATION_SCENARIOS", saved->c_str(), 1);
  } else {
    ::unsetenv("FORMATION_SCENARIOS");
  }
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].name, "mine/demo");
  EXPECT_EQ(all[0].description, "a demo");
  ASSERT_TRUE(resolved);
  EXPECT_TRUE(fs::equivalent(*resolved, dir / "mine" / "demo.yaml"));
}

// ---------------------------------------------------------------- contents

constexpr const char* kBase = R"(seed: 1
sim: {dt: 0.1, max_time: 60}
world:
  bounds: {min: [-1, -1], max: [10, 10]}
  obstacles:
    - rect: {min: [4, 4], max: [5, 5]}
goal: {position: [8, 8], tolerance: 0.2}
robots:
  - name: first
    pose: [0, 0, 0]
  - pose: [2, 0, 45]
controller:
  type: velocity_potential
  params: {v_max: 0.3, k_a: 0.8}
)";

TEST(Load, ReadsTheSections) {
  const fs::path p = write_scenario("sections", R"(name: my/run
description: two robots
seed: 42
sim: {dt: 0.05, max_time: 60, stop: first_arrived}
world:
  obstacles:
    - polygon: [[3, 3], [4, 3], [4, 4]]
    - circle: {center: [6, 6], radius: 0.5}
    - rect: {min: [7, 0], max: [8, 1]}
goal: {position: [9, 9]}
robots:
  - pose: [0, 0, 0]
)");
  const sc::Scenario s = sc::load(p);
  EXPECT_EQ(s.name, "my/run");
  EXPECT_EQ(s.description, "two robots");
  EXPECT_EQ(s.file, p);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.sim.seed, 42u);
  EXPECT_NEAR(s.sim.dt_s, 0.05, kTol);
  EXPECT_NEAR(s.sim.max_time_s, 60.0, kTol);
  EXPECT_EQ(s.sim.stop, formation::sim::StopCondition::first_arrived);
  EXPECT_EQ(s.polygons.size(), 2u);  // the polygon and the rect
  ASSERT_EQ(s.circles.size(), 1u);
  EXPECT_NEAR(s.circles[0].radius, 0.5, kTol);
  ASSERT_TRUE(s.goal);
  EXPECT_NEAR(s.goal->tolerance_m, 0.1, kTol);  // the documented default
}

TEST(Load, NameDefaultsToTheFileStem) {
  const fs::path p = write_scenario("stem", "goal: {position: [5, 5]}\nrobots:\n  - pose: [0, 0, 0]\n");
  EXPECT_EQ(sc::load(p).name, "formation_test_scenario_stem");
}

TEST(Load, PoseYawIsDegreesWrappedToRadians) {
  const fs::path p = write_scenario("yaw", R"(goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 90]
  - pose: [1, 0, 270]
  - pose: [2, 0, 180]
  - pose: [3, 0, -45]
  - pose: [4, 0, 720]
)");
  const sc::Scenario s = sc::load(p);
  ASSERT_EQ(s.robots.size(), 5u);
  EXPECT_NEAR(s.robots[0].pose.theta, kPi / 2, kTol);
  EXPECT_NEAR(s.robots[1].pose.theta, -kPi / 2, kTol);
  EXPECT_NEAR(s.robots[2].pose.theta, kPi, kTol);
  EXPECT_NEAR(s.robots[3].pose.theta, -kPi / 4, kTol);
  EXPECT_NEAR(s.robots[4].pose.theta, 0.0, kTol);
  EXPECT_NEAR(s.robots[1].pose.position.x, 1.0, kTol);
}

TEST(Load, RobotGoalFallsBackToTheScenarioGoal) {
  const fs::path p = write_scenario("goal", R"(goal: {position: [8, 7], tolerance: 0.2}
robots:
  - pose: [0, 0, 0]
    goal: {position: [1, 5], tolerance: 0.3}
  - pose: [2, 0, 0]
)");
  const sc::Scenario s = sc::load(p);
  ASSERT_EQ(s.robots.size(), 2u);
  ASSERT_TRUE(s.robots[0].goal);
  EXPECT_NEAR(s.robots[0].goal->position.x, 1.0, kTol);
  EXPECT_NEAR(s.robots[0].goal->position.y, 5.0, kTol);
  EXPECT_NEAR(s.robots[0].goal->tolerance_m, 0.3, kTol);
  ASSERT_TRUE(s.robots[1].goal);
  EXPECT_NEAR(s.robots[1].goal->position.x, 8.0, kTol);
  EXPECT_NEAR(s.robots[1].goal->position.y, 7.0, kTol);
  EXPECT_NEAR(s.robots[1].goal->tolerance_m, 0.2, kTol);
}

TEST(Load, EveryRobotWithItsOwnGoalNeedsNoScenarioGoal) {
  const fs::path p = write_scenario("own_goals", R"(robots:
  - pose: [0, 0, 0]
    goal: {position: [1, 5]}
)");
  const sc::Scenario s = sc::load(p);
  EXPECT_FALSE(s.goal);
  ASSERT_TRUE(s.robots[0].goal);
}

// ---------------------------------------------------------------- parameters

TEST(Params, EmptyVelocityPotentialParamsAreTheDefaults) {
  const fs::path p = write_scenario("vp_defaults", R"(goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  type: velocity_potential
  params: {}
)");
  const sc::Scenario s = sc::load(p);
  EXPECT_EQ(s.controller.type, ::formation::scenario::ControllerType::velocity_potential);
  const control::VelocityPotentialParams defaults{};
  const auto& got = s.controller.velocity_potential;
  ASSERT_FALSE(control::velocity_potential_fields().empty());
  for (const auto& f : control::velocity_potential_fields()) {
    SCOPED_TRACE(std::string(f.key));
    if (auto* d = std::get_if<double control::VelocityPotentialParams::*>(&f.member)) {
      EXPECT_NEAR(got.*(*d), defaults.*(*d), kTol);
    } else if (auto* b = std::get_if<bool control::VelocityPotentialParams::*>(&f.member)) {
      EXPECT_EQ(got.*(*b), defaults.*(*b));
    }
  }
}

TEST(Params, EmptyApfParamsAreTheDefaults) {
  const fs::path p = write_scenario("apf_defaults", R"(goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  type: apf
  params: {}
)");
  const sc::Scenario s = sc::load(p);
  EXPECT_EQ(s.controller.type, ::formation::scenario::ControllerType::apf);
  const control::ApfParams defaults{};
  ASSERT_FALSE(control::apf_fields().empty());
  for (const auto& f : control::apf_fields()) {
    SCOPED_TRACE(std::string(f.key));
    if (auto* d = std::get_if<double control::ApfParams::*>(&f.member)) {
      EXPECT_NEAR(s.controller.apf.*(*d), defaults.*(*d), kTol);
    } else if (auto* b = std::get_if<bool control::ApfParams::*>(&f.member)) {
      EXPECT_EQ(s.controller.apf.*(*b), defaults.*(*b));
    }
  }
}

// Each key sets its own member and no other: the table and the parser agree.
TEST(Params, EachVelocityPotentialKeySetsOnlyItsMember) {
  using VP = control::VelocityPotentialParams;
  const fs::path p = write_scenario("vp_each", "goal: {position: [5, 5]}\nrobots:\n  - pose: [0, 0, 0]\n");
  const VP defaults{};
  for (const auto& f : control::velocity_potential_fields()) {
    SCOPED_TRACE(std::string(f.key));
    std::string value;
    if (auto* d = std::get_if<double VP::*>(&f.member)) {
      value = std::to_string(defaults.*(*d) + 0.5);
      ASSERT_LE(defaults.*(*d) + 0.5, f.max);
    } else if (auto* c = std::get_if<control::ChoiceMember<VP>>(&f.member)) {
      value = std::string(c->names[static_cast<std::size_t>(c->get(defaults) + 1) % c->names.size()]);
    } else {
      value = defaults.*std::get<bool VP::*>(f.member) ? "false" : "true";
    }
    const sc::Scenario s = sc::load(p, {set_key("controller.params." + std::string(f.key) + "=" + value)});
    for (const auto& g : control::velocity_potential_fields()) {
      const bool same = g.key == f.key;
      if (auto* d = std::get_if<double VP::*>(&g.member)) {
        EXPECT_NEAR(s.controller.velocity_potential.*(*d), defaults.*(*d) + (same ? 0.5 : 0.0), 1e-6) << g.key;
      } else if (auto* c = std::get_if<control::ChoiceMember<VP>>(&g.member)) {
        EXPECT_EQ(c->get(s.controller.velocity_potential) != c->get(defaults), same) << g.key;
      } else {
        auto* b = std::get_if<bool VP::*>(&g.member);
        EXPECT_EQ(s.controller.velocity_potential.*(*b), same ? !(defaults.*(*b)) : defaults.*(*b)) << g.key;
      }
    }
  }
}

TEST(Params, AParameterOfTheOtherTypeIsAWarningWithItsPlace) {
  const fs::path p = write_scenario("other_type", R"(goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  type: velocity_potential
  params:
    k_a: 0.8
    zeta: 1.0
)");
  const sc::Scenario s = sc::load(p);
  ASSERT_EQ(s.warnings.size(), 1u) << dump(s.warnings);
  EXPECT_EQ(s.warnings[0].file, p.string());
  EXPECT_EQ(s.warnings[0].line, 8);
  EXPECT_EQ(s.warnings[0].column, 5);
  EXPECT_NE(s.warnings[0].message.find("ignored, not read by velocity_potential: controller.params.zeta"),
            std::string::npos)
      << s.warnings[0].message;
  EXPECT_NEAR(s.controller.velocity_potential.k_a, 0.8, kTol);
}

// ---------------------------------------------------------------- overrides

TEST(Overrides, SetAControllerParameter) {
  const fs::path p = write_scenario("ov_ka", kBase);
  EXPECT_NEAR(sc::load(p).controller.velocity_potential.k_a, 0.8, kTol);
  const sc::Scenario s = sc::load(p, {set_key("controller.params.k_a=1.5")});
  EXPECT_NEAR(s.controller.velocity_potential.k_a, 1.5, kTol);
  EXPECT_NEAR(s.controller.velocity_potential.v_max, 0.3, kTol);  // the rest of the section is kept
}

TEST(Overrides, SetARobotPoseInDegrees) {
  const fs::path p = write_scenario("ov_pose", kBase);
  const sc::Scenario s = sc::load(p, {set_key("robots.0.pose=[1,2,90]")});
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_NEAR(s.robots[0].pose.position.x, 1.0, kTol);
  EXPECT_NEAR(s.robots[0].pose.position.y, 2.0, kTol);
  EXPECT_NEAR(s.robots[0].pose.theta, kPi / 2, kTol);
  EXPECT_EQ(s.robots[0].name, "first");  // the rest of the item is kept
  EXPECT_NEAR(s.robots[1].pose.position.x, 2.0, kTol);
}

TEST(Overrides, CreatesMissingSections) {
  const fs::path p = write_scenario("ov_create", "goal: {position: [5, 5]}\nrobots:\n  - pose: [0, 0, 0]\n");
  const sc::Scenario s = sc::load(p, {set_key("sim.max_time=42"), set_key("seed=9")});
  EXPECT_NEAR(s.sim.max_time_s, 42.0, kTol);
  EXPECT_EQ(s.seed, 9u);
}

TEST(Overrides, ABadValueIsReportedAgainstTheSet) {
  const fs::path p = write_scenario("ov_dt", kBase);
  const auto diags = load_errors(p, {set_key("sim.dt=-1")});
  ASSERT_EQ(diags.size(), 1u) << dump(diags);
  EXPECT_EQ(diags[0].file, "--set sim.dt=-1");
  EXPECT_EQ(diags[0].line, 0);
  EXPECT_NE(diags[0].message.find("sim.dt: -1 must be > 0"), std::string::npos) << diags[0].message;
}

TEST(Overrides, TheLastSetOfAKeyIsTheOneBlamed) {
  const fs::path p = write_scenario("ov_last", kBase);
  const auto diags = load_errors(p, {set_key("sim.dt=0.2"), set_key("sim.dt=-1")});
  ASSERT_EQ(diags.size(), 1u) << dump(diags);
  EXPECT_EQ(diags[0].file, "--set sim.dt=-1");
}

TEST(Overrides, AValueInsideASetSectionIsReportedAgainstTheSet) {
  const fs::path p = write_scenario("ov_section", kBase);
  const auto diags = load_errors(p, {set_key("sim={dt: 0.1, stop: never}")});
  ASSERT_EQ(diags.size(), 1u) << dump(diags);
  EXPECT_EQ(diags[0].file, "--set sim={dt: 0.1, stop: never}");
  EXPECT_NE(diags[0].message.find("sim.stop"), std::string::npos);
}

TEST(Overrides, AnUnknownKeyIsReportedAgainstTheSet) {
  const fs::path p = write_scenario("ov_unknown", kBase);
  const auto diags = load_errors(p, {set_key("sim.dtt=0.1")});
  ASSERT_EQ(diags.size(), 1u) << dump(diags);
  EXPECT_EQ(diags[0].file, "--set sim.dtt=0.1");
  EXPECT_NE(diags[0].message.find("unknown key 'dtt'"), std::string::npos);
}

TEST(Overrides, APathIntoANonMapIsAnError) {
  const fs::path p = write_scenario("ov_nonmap", kBase);  // has seed: 1
  const auto diags = load_errors(p, {set_key("seed.x=1")});
  ASSERT_EQ(diags.size(), 1u) << dump(diags);
  EXPECT_EQ(diags[0].file, "--set seed.x=1");
  EXPECT_NE(diags[0].message.find("not a mapping"), std::string::npos) << diags[0].message;
}

TEST(Overrides, APathIntoAMissingValueIsReportedAgainstTheSet) {
  // No seed in the file: the --set makes seed a mapping, which is then wrong.
  const fs::path p = write_scenario("ov_new_map", "goal: {position: [5, 5]}\nrobots:\n  - pose: [0, 0, 0]\n");
  const auto diags = load_errors(p, {set_key("seed.x=1")});
  ASSERT_EQ(diags.size(), 1u) << dump(diags);
  EXPECT_EQ(diags[0].file, "--set seed.x=1");
  EXPECT_NE(diags[0].message.find("seed: expected a non-negative integer"), std::string::npos) << diags[0].message;
}

TEST(Overrides, ABadListIndexIsAnError) {
  const fs::path p = write_scenario("ov_index", kBase);
  auto diags = load_errors(p, {set_key("robots.9.pose=[0,0,0]")});
  ASSERT_EQ(diags.size(), 1u) << dump(diags);
  EXPECT_EQ(diags[0].file, "--set robots.9.pose=[0,0,0]");
  EXPECT_NE(diags[0].message.find("'9' is not an index"), std::string::npos) << diags[0].message;

  diags = load_errors(p, {set_key("robots.first.pose=[0,0,0]")});
  ASSERT_EQ(diags.size(), 1u) << dump(diags);
  EXPECT_NE(diags[0].message.find("not an index"), std::string::npos) << diags[0].message;

  diags = load_errors(p, {set_key("robots.2=[0,0,0]")});
  ASSERT_EQ(diags.size(), 1u) << dump(diags);
  EXPECT_NE(diags[0].message.find("'2' is not an index"), std::string::npos) << diags[0].message;
}

TEST(Overrides, AValueThatIsNotYamlIsAnError) {
  const fs::path p = write_scenario("ov_yaml", kBase);
  const auto diags = load_errors(p, {set_key("robots.0.pose=[1, 2")});
  ASSERT_EQ(diags.size(), 1u) << dump(diags);
  EXPECT_EQ(diags[0].file, "--set robots.0.pose=[1, 2");
  EXPECT_NE(diags[0].message.find("not valid YAML"), std::string::npos) << diags[0].message;
}

TEST(Overrides, AnEmptyPathSegmentIsAnError) {
  const fs::path p = write_scenario("ov_segment", kBase);
  const auto diags = load_errors(p, {set_key("sim..dt=0.1")});
  ASSERT_EQ(diags.size(), 1u) << dump(diags);
  EXPECT_NE(diags[0].message.find("dotted path"), std::string::npos) << diags[0].message;
}

TEST(Overrides, EveryBadSetIsReported) {
  const fs::path p = write_scenario("ov_several", kBase);
  const auto diags = load_errors(p, {set_key("seed.x=1"), set_key("robots.9.pose=[0,0,0]")});
  EXPECT_EQ(diags.size(), 2u) << dump(diags);
}

TEST(Overrides, AMisplacedPoseIsReportedAgainstTheSet) {
  const fs::path p = write_scenario("ov_misplaced", kBase);  // rect obstacle [4, 5] x [4, 5]
  const auto diags = load_errors(p, {set_key("robots.1.pose=[4.5,4.5,0]")});
  ASSERT_EQ(diags.size(), 1u) << dump(diags);
  EXPECT_EQ(diags[0].file, "--set robots.1.pose=[4.5,4.5,0]");
  EXPECT_NE(diags[0].message.find("robots.1.pose: robot 'robot2' at (4.5, 4.5) overlaps an obstacle"),
            std::string::npos)
      << diags[0].message;
}

// The type changed by --set leaves the file's tuning behind: said once, at
// the --set, not once a parameter.
TEST(Overrides, ControllerTypeApfOnAVelocityPotentialFileWarnsOnce) {
  const fs::path p = write_scenario("ov_apf", R"(goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  type: velocity_potential
  params: {v_max: 0.3, k_a: 0.8, k_n: 1.0, k_t: 1.0, goal_radius: 1.0, obstacle_radius: 1.0}
)");
  const sc::Scenario s = sc::load(p, {set_key("controller.type=apf")});
  EXPECT_EQ(s.controller.type, ::formation::scenario::ControllerType::apf);
  // v_max is a parameter of both; the others are not apf's.
  EXPECT_NEAR(s.controller.apf.v_max, 0.3, kTol);
  ASSERT_EQ(s.warnings.size(), 1u) << dump(s.warnings);
  EXPECT_EQ(s.warnings[0].file, "--set controller.type=apf");
  EXPECT_NE(s.warnings[0].message.find("ignored, not read by apf: controller.params.k_a, "
                                       "controller.params.k_n, controller.params.k_t, controller.params.goal_radius, "
                                       "controller.params.obstacle_radius"),
            std::string::npos)
      << s.warnings[0].message;
  EXPECT_NE(sc::make_simulation(s), nullptr);
}

TEST(Overrides, AParameterOfTheOtherTypeSetOnTheCommandLineWarnsAgainstTheSet) {
  const fs::path p = write_scenario("ov_zeta", kBase);
  const sc::Scenario s = sc::load(p, {set_key("controller.params.zeta=1")});
  ASSERT_EQ(s.warnings.size(), 1u) << dump(s.warnings);
  EXPECT_EQ(s.warnings[0].file, "--set controller.params.zeta=1");
}

TEST(ParseOverride, SplitsAtTheFirstEquals) {
  auto o = sc::parse_override("controller.params.k_a=1.5");
  ASSERT_TRUE(o);
  EXPECT_EQ(o->key, "controller.params.k_a");
  EXPECT_EQ(o->value, "1.5");

  o = sc::parse_override("name=a=b");
  ASSERT_TRUE(o);
  EXPECT_EQ(o->key, "name");
  EXPECT_EQ(o->value, "a=b");

  o = sc::parse_override("robots.0.pose=[0, 0, 90]");
  ASSERT_TRUE(o);
  EXPECT_EQ(o->value, "[0, 0, 90]");

  o = sc::parse_override("description=");
  ASSERT_TRUE(o);
  EXPECT_EQ(o->key, "description");
  EXPECT_EQ(o->value, "");
}

TEST(ParseOverride, RejectsNoEqualsOrAnEmptyKey) {
  EXPECT_FALSE(sc::parse_override("controller.type"));
  EXPECT_FALSE(sc::parse_override("=apf"));
  EXPECT_FALSE(sc::parse_override(""));
  EXPECT_FALSE(sc::parse_override("="));
}

// ---------------------------------------------------------------- groups

constexpr const char* kGroup = R"(seed: %SEED%
world:
  bounds: {min: [-1, -1], max: [8, 8]}
  obstacles:
    - circle: {center: [3, 3], radius: 1}
    - rect: {min: [0, 4.5], max: [2, 6]}
goal: {position: [7, 7]}
robots:
  - count: 20
    region: {min: [0, 0], max: [6, 6]}
)";

sc::Scenario load_group(const std::string& name, int seed, const std::string& text = kGroup) {
  std::string t = text;
  t.replace(t.find("%SEED%"), 6, std::to_string(seed));
  return sc::load(write_scenario(name, t));
}

double distance_to_rect(Vec2 p, Vec2 lo, Vec2 hi) {
  const double dx = std::max({lo.x - p.x, 0.0, p.x - hi.x});
  const double dy = std::max({lo.y - p.y, 0.0, p.y - hi.y});
  return std::hypot(dx, dy);
}

TEST(Groups, PlacedInsideTheRegionClearOfObstaclesAndEachOther) {
  const sc::Scenario s = load_group("group", 7);
  ASSERT_EQ(s.robots.size(), 20u);
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    SCOPED_TRACE(i);
    const Vec2 c = s.robots[i].pose.position;
    EXPECT_GE(c.x, 0.0);
    EXPECT_LE(c.x, 6.0);
    EXPECT_GE(c.y, 0.0);
    EXPECT_LE(c.y, 6.0);
    EXPECT_GE(std::hypot(c.x - 3.0, c.y - 3.0), 1.0 + kRadius - kContact);
    EXPECT_GE(distance_to_rect(c, {0, 4.5}, {2, 6}), kRadius - kContact);
    EXPECT_GE(std::min({c.x + 1.0, 8.0 - c.x, c.y + 1.0, 8.0 - c.y}), kRadius - kContact);  // the bounds
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_GE(std::hypot(c.x - s.robots[j].pose.position.x, c.y - s.robots[j].pose.position.y),
                2 * kRadius - kContact)
          << "robots " << j << " and " << i;
    }
    EXPECT_GT(s.robots[i].pose.theta, -kPi);
    EXPECT_LE(s.robots[i].pose.theta, kPi);
    ASSERT_TRUE(s.robots[i].goal);  // the scenario's
    EXPECT_NEAR(s.robots[i].goal->position.x, 7.0, kTol);
  }
}

TEST(Groups, PlacementIsDeterministicForASeed) {
  const sc::Scenario a = load_group("det_a", 7);
  const sc::Scenario b = load_group("det_b", 7);
  const sc::Scenario c = load_group("det_c", 8);
  ASSERT_EQ(a.robots.size(), b.robots.size());
  ASSERT_EQ(a.robots.size(), c.robots.size());
  double differs = 0.0;
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    // The same seed gives the same bits, not merely close values.
    EXPECT_EQ(a.robots[i].pose.position.x, b.robots[i].pose.position.x);
    EXPECT_EQ(a.robots[i].pose.position.y, b.robots[i].pose.position.y);
    EXPECT_EQ(a.robots[i].pose.theta, b.robots[i].pose.theta);
    differs = std::max(differs, std::hypot(a.robots[i].pose.position.x - c.robots[i].pose.position.x,
                                           a.robots[i].pose.position.y - c.robots[i].pose.position.y));
  }
  EXPECT_GT(differs, 0.01) << "another seed places the group elsewhere";
}

TEST(Groups, RandomYawVariesAndAFixedYawIsInDegrees) {
  const sc::Scenario r = load_group("yaw_random", 3);
  std::set<double> yaws;
  for (const auto& robot : r.robots) yaws.insert(robot.pose.theta);
  EXPECT_GT(yaws.size(), 10u);

  const sc::Scenario f = load_group("yaw_fixed", 3, std::string(kGroup) + "    yaw: 90\n");
  for (const auto& robot : f.robots) EXPECT_NEAR(robot.pose.theta, kPi / 2, kTol);
}

TEST(Groups, DefaultNamesFollowTheIdsAndANamedGroupIsNumbered) {
  const fs::path p = write_scenario("names", R"(goal: {position: [9, 9]}
robots:
  - name: lead
    pose: [8, 0, 0]
  - count: 3
    region: {min: [0, 0], max: [4, 4]}
  - name: scout
    count: 2
    region: {min: [0, 5], max: [4, 8]}
  - pose: [8, 8, 0]
)");
  const sc::Scenario s = sc::load(p);
  std::vector<std::string> names;
  for (const auto& r : s.robots) names.push_back(r.name);
  EXPECT_EQ(names, (std::vector<std::string>{"lead", "robot2", "robot3", "robot4", "scout1", "scout2", "robot7"}));
  // Ids follow the file: the group members come between the robots around them.
  EXPECT_NEAR(s.robots[0].pose.position.x, 8.0, kTol);
  EXPECT_NEAR(s.robots[6].pose.position.y, 8.0, kTol);
  for (std::size_t id = 1; id <= 3; ++id) EXPECT_LE(s.robots[id].pose.position.y, 4.0);
  for (std::size_t id = 4; id <= 5; ++id) EXPECT_GE(s.robots[id].pose.position.y, 5.0);
}

TEST(Groups, AGroupKeepsClearOfRobotsPlacedBefore) {
  const fs::path p = write_scenario("clear_of_robots", R"(seed: 5
goal: {position: [9, 9]}
robots:
  - pose: [1, 1, 0]
  - pose: [1.5, 1.5, 0]
  - count: 12
    region: {min: [0, 0], max: [2.5, 2.5]}
)");
  const sc::Scenario s = sc::load(p);
  ASSERT_EQ(s.robots.size(), 14u);
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const Vec2 a = s.robots[i].pose.position;
      const Vec2 b = s.robots[j].pose.position;
      EXPECT_GE(std::hypot(a.x - b.x, a.y - b.y), 2 * kRadius - kContact) << j << " and " << i;
    }
  }
}

TEST(Groups, AGroupThatCannotBePlacedIsAnErrorAtItsCount) {
  const fs::path p = write_scenario("too_many", R"(goal: {position: [9, 9]}
robots:
  - count: 30
    region: {min: [0, 0], max: [1.5, 1.5]}
)");
  const auto diags = load_errors(p);
  ASSERT_EQ(diags.size(), 1u) << dump(diags);
  EXPECT_EQ(diags[0].line, 3);
  EXPECT_EQ(diags[0].column, 12);
  EXPECT_NE(diags[0].message.find("cannot place 30 robots"), std::string::npos) << diags[0].message;
}

TEST(Groups, AGroupFillingItsRegionDenselyStillLoads) {
  // 40 footprints in 3.5 m x 3.5 m: about a third of the area covered.
  const fs::path p = write_scenario("dense", R"(seed: 2
goal: {position: [9, 9]}
robots:
  - count: 40
    region: {min: [0, 0], max: [3.5, 3.5]}
)");
  EXPECT_EQ(sc::load(p).robots.size(), 40u);
}

// ---------------------------------------------------------------- simulation

TEST(MakeSimulation, BuildsTheRobotsGoalsAndControllersOfTheScenario) {
  const fs::path p = write_scenario("make_sim", kBase);
  const sc::Scenario s = sc::load(p);
  const auto sim = sc::make_simulation(s);
  ASSERT_NE(sim, nullptr);
  EXPECT_EQ(sim->controller_type(), "velocity_potential");
  EXPECT_NEAR(sim->config().dt_s, 0.1, kTol);
  ASSERT_EQ(sim->robot_count(), 2u);
  EXPECT_EQ(sim->name(0), "first");
  EXPECT_EQ(sim->name(1), "robot2");
  EXPECT_NEAR(sim->poses()[1].position.x, 2.0, kTol);
  EXPECT_NEAR(sim->poses()[1].theta, kPi / 4, kTol);
  ASSERT_TRUE(sim->goal(1));
  EXPECT_NEAR(sim->goal(1)->position.x, 8.0, kTol);
  const auto apf = sc::make_simulation(sc::load(p, {set_key("controller.type=apf")}));
  EXPECT_EQ(apf->controller_type(), "apf");
}

}  // namespace

namespace formation::scenario {
namespace {

// Writes text to a fresh file under the test temp dir and returns its path.
std::string temp_scenario(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/review_" + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

const char* const kOneRobot =
    "goal: {position: [3, 0]}\nrobots:\n  - {name: a, pose: [0, 0, 0]}\n  - {name: b, pose: [0, 1, 0]}\n";

std::vector<Diagnostic> errors_of(const std::string& path, const std::vector<Override>& o = {}) {
  try {
    load(path, o);
  } catch (const ScenarioError& e) {
    return e.diagnostics();
  }
  return {};
}

TEST(Loader, TheFormationLeaderIsResolvedByNameOrId) {
  const std::string p =
      temp_scenario("leader", std::string(kOneRobot) + "controller: {type: leader_follower}\nformation: {leader: b}\n");
  EXPECT_EQ(load(p).sim.leader, 1u);
  const std::string by_id = temp_scenario(
      "leader_id", std::string(kOneRobot) + "controller: {type: leader_follower}\nformation: {leader: '1'}\n");
  EXPECT_EQ(load(by_id).sim.leader, 1u);
  const std::string bad = temp_scenario(
      "leader_bad", std::string(kOneRobot) + "controller: {type: leader_follower}\nformation: {leader: nosuch}\n");
  const auto errs = errors_of(bad);
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_EQ(errs[0].line, 6);
  EXPECT_NE(errs[0].message.find("nosuch"), std::string::npos);
}

TEST(Loader, TooManyStepsAreRejected) {
  const std::string p = temp_scenario("ticks", std::string(kOneRobot) + "sim: {dt: 1e-9, max_time: 100}\n");
  const auto errs = errors_of(p);
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_NE(errs[0].message.find("steps"), std::string::npos);
}

TEST(Loader, FarCoordinatesAndBadTextAreRejected) {
  EXPECT_EQ(errors_of(temp_scenario("far", std::string(kOneRobot) + "world: {bounds: {min: [0, 0], max: [1e9, 1]}}\n"))
                .size(),
            1u);
  EXPECT_EQ(errors_of(temp_scenario("utf8", std::string(kOneRobot) + "name: bad\xff\n")).size(), 1u);
  EXPECT_EQ(errors_of(temp_scenario("abs", std::string(kOneRobot) + "name: /tmp/elsewhere\n")).size(), 1u);
  EXPECT_EQ(errors_of(temp_scenario("dots", std::string(kOneRobot) + "name: ../up\n")).size(), 1u);
  EXPECT_EQ(errors_of(temp_scenario("docs", std::string(kOneRobot) + "---\nseed: 2\n")).size(), 1u);
}

// Old Mac line endings (CR alone) are line breaks, as YAML says; errors
// keep their line numbers.
TEST(Loader, CarriageReturnLineEndingsAreRead) {
  const std::string p =
      temp_scenario("cr", "goal: {position: [3, 0]}\rrobots:\r  - pose: [0, 0, 0]\rsim: {dt: 0.05}\r");
  EXPECT_NEAR(load(p).sim.dt_s, 0.05, 1e-12);
  const std::string bad =
      temp_scenario("cr_bad", "goal: {position: [3, 0]}\rrobots:\r  - pose: [0, 0, 0]\rsim: {dt: -1}\r");
  const auto errs = errors_of(bad);
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_EQ(errs[0].line, 4);
  const std::string crlf =
      temp_scenario("crlf", "goal: {position: [3, 0]}\r\nrobots:\r\n  - pose: [0, 0, 0]\r\nsim: {dt: 0.05}\r\n");
  EXPECT_NEAR(load(crlf).sim.dt_s, 0.05, 1e-12);
}

// robots[].shortest_path is read, written back exactly, and absent where
// not given (tests/scenarios/bad/shortest_path_* are the refusals).
TEST(Loader, TheShortestPathOfARobotRoundTrips) {
  const std::string p = temp_scenario("shortest",
                                      "goal: {position: [3, 0]}\nrobots:\n"
                                      "  - {pose: [0, 0, 0], shortest_path: 3.0000000000000004}\n"
                                      "  - {pose: [0, 1, 0], shortest_path: 0}\n  - pose: [0, 2, 0]\n");
  const sc::Scenario s = load(p);
  ASSERT_EQ(s.robots.size(), 3u);
  EXPECT_EQ(s.robots[0].shortest_path_m, 3.0000000000000004);
  EXPECT_EQ(s.robots[1].shortest_path_m, 0.0);
  EXPECT_FALSE(s.robots[2].shortest_path_m);
  const std::string text = sc::to_yaml(s);
  EXPECT_NE(text.find("shortest_path: 3.0000000000000004"), std::string::npos) << text;
  const sc::Scenario back = load(temp_scenario("shortest_back", text));
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(back.robots[i].shortest_path_m, s.robots[i].shortest_path_m) << i;
}

// A map stretched over a size of another shape than its image is read,
// with a warning that its cells are not square.
TEST(Loader, AMapWithNonSquareCellsIsAWarning) {
  const world::OccupancyMap m(4, 2, std::vector<std::uint8_t>(8, 0), {0, 0}, {4, 2});
  const std::string png = ::testing::TempDir() + "/review_map_4x2.png";
  m.save_png(png);
  const std::string head =
      "goal: {position: [3, 0.5]}\nrobots:\n  - pose: [0.5, 0.5, 0]\nworld:\n  map: {image: " + png;
  EXPECT_TRUE(load(temp_scenario("square", head + ", size: [4, 2]}\n")).warnings.empty());
  const Scenario s = load(temp_scenario("stretched", head + ", size: [4, 4]}\n"));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].message.find("1 m wide and 2 m high"), std::string::npos) << s.warnings[0].message;
  // A file that is not a PNG is named as such.
  const std::string text = ::testing::TempDir() + "/review_map.txt";
  std::ofstream(text) << "not an image";
  const auto errs = errors_of(temp_scenario("notpng",
                                            "goal: {position: [3, 0.5]}\nrobots:\n  - pose: [0.5, 0.5, 0]\n"
                                            "world:\n  map: {image: " +
                                                text + ", size: [4, 2]}\n"));
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_NE(errs[0].message.find("is not a PNG file"), std::string::npos) << errs[0].message;
}

// A goal inside an obstacle, against a wall or beyond the bounds is
// refused at its position, with the nearest free point; one a robot fits
// at is not.
TEST(Loader, AGoalNoRobotCanReachIsAnError) {
  const std::string world =
      "robots:\n  - pose: [0, 0, 0]\nworld:\n  bounds: {min: [-1, -1], max: [6, 1]}\n"
      "  obstacles:\n    - circle: {center: [3, 0], radius: 0.5}\n";
  EXPECT_TRUE(load(temp_scenario("goal_free", world + "goal: {position: [5, 0]}\n")).warnings.empty());
  // At the rim: a centre 0.19 m out, within the tolerance of 0.2 m.
  EXPECT_TRUE(load(temp_scenario("goal_rim", world + "goal: {position: [3.5, 0], tolerance: 0.2}\n")).warnings.empty());
  for (const char* goal : {"[3, 0]", "[5.95, 0]", "[8, 0]"}) {
    SCOPED_TRACE(goal);
    const auto errs = errors_of(temp_scenario("goal_bad", world + "goal: {position: " + std::string(goal) + "}\n"));
    ASSERT_EQ(errs.size(), 1u);
    EXPECT_EQ(errs[0].line, 7);
    EXPECT_EQ(errs[0].column, 18);
    EXPECT_NE(errs[0].message.find("goal.position: no robot can arrive at"), std::string::npos) << errs[0].message;
    // The point it names is one a footprint fits at, inside the bounds.
    const std::regex point(R"(the nearest free point is \((-?[0-9.e+-]+), (-?[0-9.e+-]+)\))");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(errs[0].message, m, point)) << errs[0].message;
    const Scenario ok =
        load(temp_scenario("goal_fixed", world + "goal: {position: [" + m[1].str() + ", " + m[2].str() + "]}\n"));
    EXPECT_TRUE(ok.warnings.empty());
  }
  const auto own = errors_of(temp_scenario("goal_own",
                                           "robots:\n  - {pose: [0, 0, 0], goal: {position: [3, 0.1]}}\nworld:\n"
                                           "  obstacles:\n    - circle: {center: [3, 0], radius: 0.5}\n"));
  ASSERT_EQ(own.size(), 1u);
  EXPECT_NE(own[0].message.find("robots.0.goal.position: no robot can arrive"), std::string::npos) << own[0].message;
}

TEST(Loader, OverridesWithATrailingDotOrALabelAreReported) {
  const std::string p = temp_scenario("trailing", kOneRobot);
  auto errs = errors_of(p, {{"controller.", "x", {}}});
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_EQ(errs[0].file, "--set controller.=x");
  errs = errors_of(p, {{"seed", "-1", "--seed -1"}});
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_EQ(errs[0].file, "--seed -1");
}

}  // namespace
}  // namespace formation::scenario

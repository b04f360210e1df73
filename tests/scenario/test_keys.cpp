// The parameter tables cover their structs, the loader reads every key of
// them into its own member, and docs/scenario-format.md documents every key
// the loader accepts: the three ways a struct, its keys and their
// documentation drift apart.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "formation/control/param_table.hpp"
#include "formation/formation/param_table.hpp"
#include "formation/scenario/keys.hpp"
#include "formation/scenario/scenario.hpp"
#include "formation/scenario/writer.hpp"
#include "sim/config_table.hpp"
#include "support/aggregate_members.hpp"

namespace fs = std::filesystem;
namespace control = formation::control;
namespace sc = formation::scenario;

namespace {

// Every member of P has exactly one row, and every row is a member.
template <class P>
void expect_table_covers_struct(std::span<const control::ParamField<P>> table) {
  const P p{};
  const std::vector<const void*> members = formation::test::member_addresses(p);
  ASSERT_EQ(members.size(), formation::test::member_count<P>());
  std::vector<const void*> rows;
  for (const auto& f : table) rows.push_back(f.address(p));
  const std::set<const void*> distinct(rows.begin(), rows.end());
  EXPECT_EQ(distinct.size(), rows.size()) << "two rows set the same member";
  for (std::size_t i = 0; i < members.size(); ++i) {
    EXPECT_TRUE(distinct.count(members[i])) << "member #" << i << " (in declaration order) has no row";
  }
  EXPECT_EQ(rows.size(), members.size());
}

}  // namespace

TEST(ParamTables, EveryMemberOfEveryParameterStructHasARow) {
  {
    SCOPED_TRACE("VelocityPotentialParams");
    expect_table_covers_struct(control::velocity_potential_fields());
  }
  {
    SCOPED_TRACE("ApfParams");
    expect_table_covers_struct(control::apf_fields());
  }
  {
    SCOPED_TRACE("LeaderFollowerParams");
    expect_table_covers_struct(control::leader_follower_fields());
  }
  {
    SCOPED_TRACE("SelfOrganizingParams");
    expect_table_covers_struct(control::self_organizing_fields());
  }
  {
    SCOPED_TRACE("FormationParams");
    expect_table_covers_struct(formation::formation::formation_fields());
  }
  {
    SCOPED_TRACE("SimConfig");
    expect_table_covers_struct(formation::sim::sim_fields());
  }
}

// The counting the coverage test relies on: a struct with a member that no
// row names is seen as such.
TEST(ParamTables, TheMemberCountSeesEveryKindOfMember) {
  struct Mixed {
    double a = 0;
    bool b = false;
    std::vector<int> c;
    std::optional<double> d;
    formation::formation::ShapeKind e = formation::formation::ShapeKind::v;
  };
  EXPECT_EQ(formation::test::member_count<Mixed>(), 5u);
  const Mixed m;
  const auto where = formation::test::member_addresses(m);
  ASSERT_EQ(where.size(), 5u);
  EXPECT_EQ(where[0], static_cast<const void*>(&m.a));
  EXPECT_EQ(where[4], static_cast<const void*>(&m.e));
}

namespace {

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("formation_test_keys_" + name + ".yaml");
  std::ofstream(p) << text;
  return p;
}

sc::Override set(const std::string& key, const std::string& value) { return {key, value, {}}; }

// A value of row f other than its default, as a scenario spells it.
template <class P>
std::string other_value(const control::ParamField<P>& f) {
  const P defaults{};
  if (std::holds_alternative<double P::*>(f.member)) {
    const double now = std::stod(f.value_text(defaults));  // in the file's unit
    // Half the default stays within every range here (and below
    // avoid_radius for avoid_full); a default of 0 grows instead.
    const double next = now > 0.0 ? now / 2.0 : now + 0.5;
    return fmt::format("{}", next);
  }
  if (auto* b = std::get_if<bool P::*>(&f.member)) return defaults.*(*b) ? "false" : "true";
  const auto& c = std::get<control::ChoiceMember<P>>(f.member);
  return std::string(c.names[static_cast<std::size_t>(c.get(defaults) + 1) % c.names.size()]);
}

// Setting each key of a table through the loader changes its own member
// and no other: the loader reads the table as the table says.
template <class P, class Get>
void expect_each_key_sets_its_member(const fs::path& file, const std::string& section,
                                     std::span<const control::ParamField<P>> table, Get get) {
  const P defaults{};
  for (const auto& f : table) {
    if (!f.is_scalar_key()) continue;
    const std::string key = section + "." + std::string(f.key);
    SCOPED_TRACE(key);
    const std::string value = other_value(f);
    const sc::Scenario s = sc::load(file, {set(key, value)});
    const P& got = get(s);
    for (const auto& g : table) {
      if (!g.is_scalar_key()) continue;
      const bool same = g.key == f.key;
      EXPECT_EQ(g.value_text(got) == g.value_text(defaults), !same) << g.key << " = " << g.value_text(got);
    }
    EXPECT_EQ(f.value_text(got), value);
  }
}

}  // namespace

TEST(ParamTables, EachKeyOfEachSectionSetsOnlyItsMember) {
  const fs::path nav = write_file("nav", "goal: {position: [5, 5]}\nrobots:\n  - pose: [0, 0, 0]\n");
  expect_each_key_sets_its_member(nav, "sim", formation::sim::sim_fields(),
                                  [](const sc::Scenario& s) -> const formation::sim::SimConfig& { return s.sim; });
  expect_each_key_sets_its_member(
      nav, "controller.params", control::velocity_potential_fields(),
      [](const sc::Scenario& s) -> const auto& { return s.controller.velocity_potential; });
  const fs::path apf = write_file("apf",
                                  "goal: {position: [5, 5]}\nrobots:\n  - pose: [0, 0, 0]\n"
                                  "controller: {type: apf}\n");
  expect_each_key_sets_its_member(
      apf, "controller.params", control::apf_fields(),
      [](const sc::Scenario& s) -> const auto& { return s.controller.apf; });
  const fs::path swarm = write_file("swarm",
                                    "goal: {position: [5, 5]}\nrobots:\n  - pose: [0, 0, 0]\n"
                                    "controller: {type: self_organizing}\n");
  expect_each_key_sets_its_member(
      swarm, "controller", control::self_organizing_fields(),
      [](const sc::Scenario& s) -> const auto& { return s.controller.self_organizing; });
  const fs::path team = write_file("team",
                                   "goal: {position: [5, 5]}\nrobots:\n  - pose: [0, 0, 0]\n"
                                   "  - pose: [-1, 0, 0]\ncontroller: {type: leader_follower}\n"
                                   "formation: {shape: v, slots: [[0.75, 180]]}\n");
  expect_each_key_sets_its_member(
      team, "controller.follower", control::leader_follower_fields(),
      [](const sc::Scenario& s) -> const auto& { return s.controller.follower; });
  expect_each_key_sets_its_member(
      team, "formation", formation::formation::formation_fields(),
      [](const sc::Scenario& s) -> const auto& { return s.formation->params; });
}

TEST(ParamTables, TheFollowersLeaderFrameIsAKey) {
  const fs::path team = write_file("frame",
                                   "goal: {position: [5, 5]}\nrobots:\n  - pose: [0, 0, 0]\n"
                                   "  - pose: [-1, 0, 0]\ncontroller:\n  type: leader_follower\n"
                                   "  follower: {leader_frame: false}\n");
  EXPECT_FALSE(sc::load(team).controller.follower.leader_frame);
}

TEST(ScenarioKeys, EverySectionTheLoaderReadsHasKeys) {
  for (const char* section :
       {"", "sim", "world", "world.bounds", "world.obstacles[]", "world.obstacles[].circle", "world.map", "goal",
        "robots[]", "controller", "controller.params", "controller.follower", "formation", "formation.leader_motion"}) {
    SCOPED_TRACE(section);
    EXPECT_FALSE(sc::keys_of(section).empty());
  }
  const auto top = sc::keys_of("");
  EXPECT_EQ(top, (std::vector<std::string>{"name", "description", "seed", "sim", "world", "goal", "robots",
                                           "controller", "formation"}));
}

// An unknown key's error lists what the section takes, from the same table.
TEST(ScenarioKeys, AnUnknownKeyIsRefusedWithTheSectionsKeys) {
  const fs::path p = write_file("unknown",
                                "goal: {position: [5, 5]}\nrobots:\n  - pose: [0, 0, 0]\n"
                                "sim: {dt: 0.1, steps: 3}\n");
  try {
    sc::load(p);
    FAIL() << "sim.steps was accepted";
  } catch (const sc::ScenarioError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u);
    EXPECT_NE(e.diagnostics()[0].message.find("unknown key 'steps' (expected one of: dt, max_time, stop)"),
              std::string::npos)
        << e.diagnostics()[0].message;
  }
}

// docs/scenario-format.md names every key the loader knows, each in a row
// of a table (a line that starts with "| `KEY` |"), and no key it does not.
TEST(ScenarioKeys, TheFormatDocumentDocumentsEveryKey) {
  const fs::path doc = fs::path(FORMATION_SOURCE_DIR) / "docs" / "scenario-format.md";
  std::ifstream in(doc);
  ASSERT_TRUE(in) << "cannot read " << doc;
  std::set<std::string> documented;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.starts_with("| `")) continue;
    const std::size_t end = line.find('`', 3);
    if (end != std::string::npos) documented.insert(line.substr(3, end - 3));
  }
  std::set<std::string> known;
  for (const sc::KeyInfo& k : sc::scenario_keys()) {
    known.insert(k.path);
    EXPECT_TRUE(documented.count(k.path)) << "docs/scenario-format.md has no row for `" << k.path << "`";
  }
  for (const std::string& d : documented) {
    EXPECT_TRUE(known.count(d)) << "docs/scenario-format.md documents `" << d << "`, which the loader does not know";
  }
}

// The other way round: a key the README or a doc names in backticks
// (`formation.view_side`, `robots.0.pose`) is one the loader accepts, so
// no page documents a key that is refused as unknown.
TEST(ScenarioKeys, EveryKeyTheDocsNameIsAccepted) {
  std::set<std::string> known;
  for (const sc::KeyInfo& k : sc::scenario_keys()) known.insert(k.path);
  std::vector<fs::path> pages{fs::path(FORMATION_SOURCE_DIR) / "README.md"};
  for (const auto& e : fs::directory_iterator(fs::path(FORMATION_SOURCE_DIR) / "docs")) {
    if (e.path().extension() == ".md") pages.push_back(e.path());
  }
  const std::regex key("`((sim|world|goal|robots|controller|formation)\\.[A-Za-z0-9_.]*[A-Za-z0-9_])");
  const std::regex index("\\.[0-9]+(\\.|$)");
  std::size_t seen = 0;
  for (const fs::path& page : pages) {
    std::ifstream in(page);
    ASSERT_TRUE(in) << page;
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    for (auto it = std::sregex_iterator(text.begin(), text.end(), key); it != std::sregex_iterator(); ++it) {
      // A list's item by index is any item: robots.0.pose is robots[].pose.
      const std::string path = std::regex_replace((*it)[1].str(), index, "[]$1");
      ++seen;
      EXPECT_TRUE(known.count(path)) << page.filename().string() << " names `" << (*it)[1].str()
                                     << "`, which the loader does not accept";
    }
  }
  EXPECT_GT(seen, 50u);
}

// What `new` writes reads back the same for every key of the sim, the
// formation and the follower tables, whatever their values: the writer
// walks the tables, so a key added to one is written too.
TEST(ParamTables, TheWriterWritesEveryKeyOfTheTables) {
  const fs::path team = write_file("written",
                                   "goal: {position: [5, 5]}\nrobots:\n  - pose: [0, 0, 0]\n"
                                   "  - pose: [-1, 0, 0]\ncontroller: {type: leader_follower}\n"
                                   "formation: {shape: custom, slots: [[0.75, 180]]}\n");
  std::vector<sc::Override> sets;
  auto set_all = [&sets](const std::string& section, auto table, std::string_view skip = {}) {
    for (const auto& f : table) {
      if (f.is_scalar_key() && f.key != skip) sets.push_back(set(section + "." + std::string(f.key), other_value(f)));
    }
  };
  set_all("sim", formation::sim::sim_fields());
  set_all("formation", formation::formation::formation_fields(), "shape");  // custom stays: it has slots
  set_all("controller.follower", control::leader_follower_fields());
  const sc::Scenario s = sc::load(team, sets);
  const fs::path copy = write_file("written_copy", sc::to_yaml(s));
  const sc::Scenario back = sc::load(copy);
  auto expect_same = [](const auto& a, const auto& b, auto table) {
    for (const auto& f : table) {
      if (f.is_scalar_key()) {
        EXPECT_EQ(f.value_text(b), f.value_text(a)) << f.key;
      }
    }
  };
  expect_same(s.sim, back.sim, formation::sim::sim_fields());
  expect_same(s.formation->params, back.formation->params, formation::formation::formation_fields());
  expect_same(s.controller.follower, back.controller.follower, control::leader_follower_fields());
  EXPECT_EQ(back.formation->params.shape, formation::formation::ShapeKind::custom);
}

#pragma once

// A sweep: a study as a file (docs/sweeps.md). The spec lists worlds,
// seeds, controller variants, a grid and random draws of scenario keys;
// expand() makes the list of runs, their cartesian product, each a set of
// `--set` overrides with exactly the meaning `formation run --set` gives them.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "formation/scenario/scenario.hpp"
#include "formation/scenario/world_families.hpp"

namespace formation::study {

/// Where something was written in the spec (1-based line and column).
struct Place {
  int line = 0;
  int column = 0;
};

/// One `KEY: VALUE` of a `set:` mapping (or a grid or draw value): the
/// value as the YAML text `--set KEY=VALUE` would take.
struct Setting {
  std::string key;
  std::string value;
  Place place;  ///< of the value in the spec
};

/// A world: a scenario file, or an instance of a world family per seed.
struct WorldEntry {
  /// As written: a bundled name, a path relative to the spec, or the family's name.
  std::string name;
  Place place;
  /// Set for a scenario file: where it is, and its text (read once).
  std::optional<std::filesystem::path> file;
  std::string text;
  /// Set for a family: what to generate (its seed is each run's; the
  /// ranges are those given, the family's defaults for the others).
  std::optional<scenario::FamilyOptions> family;
  /// What rows and summaries call it: the name, with a family's ranges,
  /// travellers and robots when it is one.
  std::string label;
};

/// A named controller variant: overrides applied to every world.
struct ControllerEntry {
  std::string name;
  std::vector<Setting> settings;
  Place place;
};

/// One axis of the grid: a key and the values it takes.
struct GridAxis {
  std::string key;
  std::vector<Setting> values;  ///< each with the axis' key
};

/// How a key is drawn: uniform or log-uniform in [low, high], or one of choices.
struct DrawKey {
  enum class Kind { uniform, log_uniform, choice };
  std::string key;
  Kind kind = Kind::uniform;
  double low = 0.0;
  double high = 0.0;
  std::vector<Setting> choices;
  Place place;
};

/// The random draws: `count` draws of every key, from `seed`.
struct Draws {
  std::size_t count = 0;
  std::uint64_t seed = 1;
  std::vector<DrawKey> keys;
};

/// A validated spec.
struct SweepSpec {
  std::filesystem::path file;
  std::string text;  ///< the spec file's bytes
  std::string name;
  std::string description;
  std::vector<WorldEntry> worlds;
  std::vector<std::uint64_t> seeds;
  std::vector<ControllerEntry> controllers;
  std::vector<Setting> common;  ///< `set:`, applied to every run first
  std::vector<GridAxis> grid;
  Draws draws;
};

/// The most a spec may ask for: a sweep larger than this is a mistake (its
/// plan alone, some hundreds of bytes a run, would take gigabytes).
inline constexpr std::size_t kMaxRuns = 1'000'000;

/// Reads and validates a spec file; every problem is a scenario::Diagnostic
/// at its FILE:LINE:COLUMN in a scenario::ScenarioError (unknown keys,
/// wrong types, missing scenario files, unknown families, empty lists...).
/// Scenario files are resolved relative to the spec's folder, then as
/// bundled names.
SweepSpec load_spec(const std::filesystem::path& file);
/// The same from a spec's text.
SweepSpec parse_spec(const std::string& text, const std::filesystem::path& file);

/// One run of the sweep.
struct RunPlan {
  std::size_t index = 0;  ///< in the whole sweep, worlds outermost, seeds innermost
  std::string key;        ///< 16 hex digits from the inputs: stable over edits that keep them
  std::string group;      ///< the same from every input but the seed
  std::size_t world = 0;  ///< into SweepSpec::worlds
  std::uint64_t seed = 1;
  std::size_t controller = 0;                              ///< into SweepSpec::controllers
  std::vector<std::pair<std::string, std::string>> grid;   ///< key and value, by axis
  std::optional<std::size_t> draw;                         ///< which draw, when there are draws
  std::vector<std::pair<std::string, std::string>> drawn;  ///< key and value drawn
  /// Common, controller, grid, draw settings in that order (a later one
  /// wins, as with repeated --set), then the seed.
  std::vector<Setting> settings;
};

/// Every run of the spec, in index order.
std::vector<RunPlan> expand(const SweepSpec& spec);

/// A hash of everything that decides the runs' results: every run's
/// inputs and every scenario file's text. Two directories with the same
/// hash hold runs of the same sweep (16 hex digits).
std::string spec_hash(const SweepSpec& spec, const std::vector<RunPlan>& runs);

/// A run's scenario, and for a family's instance the parameters it drew.
struct LoadedRun {
  scenario::Scenario scenario;
  std::vector<std::pair<std::string, double>> world_values;  ///< by name, in the family's order
};

/// The scenario of one run: a scenario file's text, or the family instance
/// of the run's seed (written as a scenario file would be), with the run's
/// settings applied as `--set` would. The same seed gives the same world
/// whatever the controller. Throws scenario::ScenarioError with the errors
/// of a setting placed at the setting in the spec, those of a family's
/// instance at its entry, those of a scenario file in that file.
LoadedRun load_run(const SweepSpec& spec, const RunPlan& run);

/// Loads every distinct combination of world, controller, grid point and
/// draw once (with the first seed), so a bad override is refused before
/// anything runs; throws as load_run does.
void check_runs(const SweepSpec& spec, const std::vector<RunPlan>& runs);

/// FNV-1a, 64 bits, as 16 hex digits: keys and hashes in sweep files.
std::string hash_text(std::string_view bytes);

}  // namespace formation::study

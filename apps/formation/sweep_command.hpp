#pragma once

// `formation sweep`: a study as a file (docs/sweeps.md). Wiring only: the
// study layer does the work.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace formation::app {

struct SweepCliOptions {
  std::string spec;
  std::string out;       // empty: out/sweep-<spec name>
  std::size_t jobs = 0;  // 0: the number of cores
  std::string shard;     // "K/N"; empty: the whole sweep
  bool quiet = false;
  std::vector<std::string> merge_dirs;
  std::string merge_out;
};

/// The `sweep` command and its `merge` subcommand.
struct SweepCommands {
  CLI::App* sweep = nullptr;
  CLI::App* merge = nullptr;
};
SweepCommands add_sweep_command(CLI::App& app, SweepCliOptions& options);

/// Runs the sweep, or merges shards: 0 when done, 130 when interrupted
/// (the summary of what finished written). Throws UsageError and
/// scenario::ScenarioError for bad input.
int sweep_command(const SweepCliOptions& options, const SweepCommands& which);

}  // namespace formation::app

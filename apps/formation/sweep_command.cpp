#include "formation/sweep_command.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <thread>

#include "formation/progress_settings.hpp"
#include "formation/stop_on_signal.hpp"
#include "formation/study/spec.hpp"
#include "formation/study/sweep.hpp"
#include "formation/usage_error.hpp"

namespace formation::app {

namespace fs = std::filesystem;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInterrupted = 130;

void print_written(const study::SweepResult& r, const fs::path& out) {
  fmt::print("  outputs in {}/: runs.jsonl, runs.csv, summary.csv, summary.json, summary.md, plots/ ({} files)\n",
             out.string(), r.written.size());
}

int merge(const SweepCliOptions& o) {
  std::vector<fs::path> dirs(o.merge_dirs.begin(), o.merge_dirs.end());
  const study::SweepResult r = study::merge_sweeps(dirs, o.merge_out);
  if (!o.quiet) {
    fmt::print("merged {} directories: {} runs, {} successful\n", dirs.size(), r.total, r.successes);
    print_written(r, o.merge_out);
  }
  return kExitOk;
}

}  // namespace

SweepCommands add_sweep_command(CLI::App& app, SweepCliOptions& o) {
  SweepCommands c;
  c.sweep = app.add_subcommand("sweep", "run a study: worlds x seeds x controllers x grid x draws (docs/sweeps.md)");
  c.sweep->add_option("spec", o.spec, "the sweep's spec file (YAML)");
  c.sweep->add_option("--out", o.out, "the sweep's directory; a rerun into it resumes (default out/sweep-<name>)");
  c.sweep->add_option("--jobs", o.jobs, "runs at once, each on a thread of its own (default: the number of cores)")
      ->check(CLI::Range(1, 1024))
      ->default_str("");
  c.sweep->add_option("--shard", o.shard,
                      "K/N: run only the K-th of N slices, runs K-1, K-1+N, ... (default: every run)");
  c.sweep->add_flag("--quiet", o.quiet, "print nothing on success, and no progress");
  c.merge = c.sweep->add_subcommand("merge", "join shard directories of one sweep and write its summary");
  c.merge->add_option("dirs", o.merge_dirs, "the shards' directories")->required();
  c.merge->add_option("--out", o.merge_out, "where to write the merged sweep")->required();
  c.merge->add_flag("--quiet", o.quiet, "print nothing on success");
  return c;
}

int sweep_command(const SweepCliOptions& o, const SweepCommands& which) {
  if (*which.merge) {
    try {
      return merge(o);
    } catch (const study::SweepError& e) {
      throw UsageError{e.what()};
    }
  }
  // Before any thread starts: the workers inherit the blocked signals, and
  // the first signal stops the sweep between steps.
  StopOnSignal interrupt;
  if (o.spec.empty()) throw UsageError{"sweep: expected a spec file (formation sweep SPEC.yaml), or merge"};
  study::SweepOptions opt;
  if (!o.shard.empty()) {
    opt.shard = study::parse_shard(o.shard);
    if (!opt.shard) throw UsageError{fmt::format("--shard '{}': expected K/N with 1 <= K <= N, e.g. 2/8", o.shard)};
  }
  const study::SweepSpec spec = study::load_spec(o.spec);
  opt.out = o.out.empty() ? fs::path("out") / ("sweep-" + spec.name) : fs::path(o.out);
  opt.jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  opt.stop = &interrupt.flag();
  run::Progress progress("formation sweep", progress_settings(o.quiet));
  bool staged = false;
  std::size_t resumed = 0;
  opt.progress = [&](const study::SweepProgress& p) {
    if (!staged) {
      // Rate and ETA count the runs of this call, not those resumed.
      progress.stage("running", "runs");
      staged = true;
      resumed = p.resumed;
    }
    progress.update([&] {
      const std::size_t now = p.done - resumed;
      return run::ProgressState{static_cast<double>(now), static_cast<double>(p.total - resumed),
                                static_cast<std::int64_t>(now),
                                fmt::format("runs {}/{}, success {}/{}{}", p.done, p.total, p.successes, p.done,
                                            resumed ? fmt::format(" ({} resumed)", resumed) : "")};
    });
  };
  study::SweepResult r;
  try {
    r = study::run_sweep(spec, opt);
  } catch (const study::SweepError& e) {
    throw UsageError{e.what()};
  }
  progress.clear();
  if (r.interrupted) {
    fmt::print(stderr, "formation: interrupted: {} of {} runs finished; the summary is of those\n", r.resumed + r.ran,
               r.total);
    return kExitInterrupted;
  }
  if (!o.quiet) {
    fmt::print("sweep {}: {} runs ({} resumed), {} successful, {:.1f} s wall for {:.1f} s of runs on {} jobs\n",
               spec.name, r.total, r.resumed, r.successes, r.wall_time_s, r.run_time_s, opt.jobs);
    print_written(r, opt.out);
  }
  return kExitOk;
}

}  // namespace formation::app

#pragma once

// Running a sweep into a directory, resuming it, and merging shards
// (docs/sweeps.md). Every run is in this process, on one of `jobs`
// threads, single-threaded itself, so its row is the same whatever `jobs`.

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "formation/io/file_error.hpp"
#include "formation/study/row.hpp"
#include "formation/study/spec.hpp"

namespace formation::study {

/// A sweep directory that does not fit the sweep: of another spec or shard,
/// holding something else, in use by another sweep. (A file that cannot be
/// read or written is an io::FileError.)
class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The K-th (1-based) of N slices: the runs whose index is K-1 modulo N,
/// so every slice has its share of every world and controller.
struct Shard {
  std::size_t k = 1;
  std::size_t n = 1;
};
/// "K/N" with 1 <= K <= N; nullopt otherwise.
std::optional<Shard> parse_shard(const std::string& text);

/// Where a sweep stands, for a progress line.
struct SweepProgress {
  std::size_t done = 0;       ///< runs finished, those of an earlier sweep into the directory included
  std::size_t total = 0;      ///< runs of this sweep (of its shard)
  std::size_t successes = 0;  ///< of those done
  std::size_t resumed = 0;    ///< of those done, found finished in the directory
};

struct SweepOptions {
  std::filesystem::path out;
  std::size_t jobs = 1;  ///< worker threads; >= 1
  std::optional<Shard> shard;
  /// Set (by a signal): no run is started, those running are abandoned.
  const std::atomic<bool>* stop = nullptr;
  /// Called on the calling thread whenever a run ends, and a few times a
  /// second in between.
  std::function<void(const SweepProgress&)> progress;
};

struct SweepResult {
  std::size_t total = 0;    ///< runs of the sweep (of its shard)
  std::size_t resumed = 0;  ///< found finished in the directory
  std::size_t ran = 0;      ///< finished now
  std::size_t successes = 0;
  bool interrupted = false;  ///< stopped by options.stop before the end
  double wall_time_s = 0.0;  ///< of this call
  double run_time_s = 0.0;   ///< the runs' own wall time, summed over those finished now
  std::vector<std::string> written;
};

/// Runs the spec's runs (the shard's) that the directory does not hold
/// yet, appending a row to runs.jsonl and runs.csv as each ends, then
/// writes the summary and plots of every finished run. Refuses (SweepError)
/// a directory of another spec or shard, or one that holds anything but a
/// sweep; throws scenario::ScenarioError for a run whose scenario cannot
/// be loaded (after writing what finished), io::FileError for a file that
/// cannot be written.
SweepResult run_sweep(const SweepSpec& spec, const SweepOptions& options);

/// Joins shard directories of one sweep into `out`: their rows, a summary
/// and plots. Refuses (SweepError) directories of different specs, a run
/// in two of them, and runs missing from all, saying which; throws
/// io::FileError for a file that cannot be read or written.
SweepResult merge_sweeps(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out);

}  // namespace formation::study

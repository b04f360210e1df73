#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>

#include "formation/io/atomic_file.hpp"
#include "formation/sim/simulation.hpp"

namespace formation::io {

/// The name trajectory.csv is streamed under until the run ends.
std::filesystem::path partial_path(const std::filesystem::path& path);

struct TrajectoryOptions {
  int record_every = 1;  ///< a row set every this many steps (and the last)
  /// Where rows go until finish(); empty: partial_path(path).
  std::filesystem::path partial;
  /// Rows reach the file at least this often [wall time]; also whenever
  /// 64 KiB have gathered. Always whole rows.
  std::chrono::steady_clock::duration flush_every = std::chrono::seconds(1);
};

/// Streams trajectory.csv (the header t,robot,x,y,theta,v,omega first): a row per robot at t = 0 and after every
/// recorded step, each row the pose at t and the twist carried out over the
/// step that starts at t. Rows go to PATH.partial, whole rows at a time,
/// about once a second of wall time, so a run that is killed leaves whole
/// rows there; finish() renames the file to PATH. Dropped unfinished (an
/// error, an exception), the partial file is removed.
class TrajectoryWriter {
 public:
  /// Opens the partial file for writing; throws FileError when it cannot.
  TrajectoryWriter(const std::filesystem::path& path, const TrajectoryOptions& opt);
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;

  /// Call after every step: writes the step's start (previous poses with the
  /// twists carried out) when its tick is a multiple of record_every.
  /// Throws FileError when the rows cannot be written (a full disk).
  void after_step(const sim::Simulation& sim);
  /// Call once at the end: the final poses with a zero twist; the file is
  /// flushed, closed and renamed to its path. Throws FileError on failure.
  void finish(const sim::Simulation& sim);
  /// What went into the file so far: its size and CRC-32, for metrics.json.
  std::uint64_t bytes() const { return bytes_; }
  std::uint32_t crc32() const { return crc_; }

 private:
  void write_rows(const sim::Simulation& sim, double t, bool final_rows);
  void flush();

  AtomicFile file_;
  std::string buffer_;
  int record_every_;
  std::chrono::steady_clock::duration flush_every_;
  std::chrono::steady_clock::time_point last_flush_;
  std::uint64_t bytes_ = 0;
  std::uint32_t crc_ = 0;
};

}  // namespace formation::io

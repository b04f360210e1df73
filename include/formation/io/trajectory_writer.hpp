#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "formation/sim/simulation.hpp"

namespace formation::io {

/// Streams trajectory.csv (header t,robot,x,y,theta,v,omega): a row per
/// robot at t = 0 and after every recorded step, each row the pose at t and
/// the twist carried out over the step that starts at t. Buffered; one
/// fwrite per block, never a flush per line.
class TrajectoryWriter {
 public:
  /// Opens path for writing; check ok() / error().
  TrajectoryWriter(const std::string& path, int record_every);
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;
  ~TrajectoryWriter();

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

  /// Call after every step: writes the step's start (previous poses with the
  /// twists carried out) when its tick is a multiple of record_every.
  void after_step(const sim::Simulation& sim);
  /// Call once at the end: the final poses with a zero twist. Closes the file.
  void finish(const sim::Simulation& sim);

 private:
  void write_rows(const sim::Simulation& sim, double t, bool final_rows);
  void flush();

  std::FILE* file_ = nullptr;
  std::string path_;
  std::string error_;
  std::string buffer_;
  int record_every_;
};

}  // namespace formation::io

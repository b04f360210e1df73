#pragma once

// Progress of long work on stderr: a line rewritten in place on a terminal,
// a plain line every so often elsewhere (a log, a pipe), nothing for work
// that ends within a couple of seconds, nothing at all when quiet.

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace formation::run {

/// How progress is shown.
struct ProgressSettings {
  bool enabled = true;       ///< false: nothing (--quiet)
  bool terminal = false;     ///< a terminal: one line rewritten in place; else plain lines
  double delay_s = 2.0;      ///< nothing is shown before this much time [s], so short work shows none
  double interval_s = 10.0;  ///< not a terminal: one line every this long [s]; > 0
  double refresh_s = 0.25;   ///< a terminal: the line is rewritten this often [s]; > 0
};

/// Where the work stands, asked for only when a line is due.
struct ProgressState {
  double done = 0.0;       ///< work done since the stage began, in any unit
  double total = 0.0;      ///< all of it in that unit; <= 0: unknown (no percentage, no ETA)
  std::int64_t count = 0;  ///< steps, frames, robots... since the stage began, for the rate
  std::string detail;      ///< what is done, e.g. "t 12.3/120.0 s, arrived 3/20"
  /// The work may end before `total` (a run stops when its robots
  /// arrive): the ETA is an upper bound.
  bool total_is_bound = false;
};

/// The progress of one command, in stages (simulating, drawing the GIF...).
/// update() is cheap enough for the innermost loop: it reads the clock only
/// every few calls, that many chosen so the clock is read some tens of times
/// a second, whatever a call costs; it builds the line only when one is due.
class Progress {
 public:
  /// `command` begins each line ("formation run").
  Progress(std::string command, const ProgressSettings& settings, std::FILE* out = stderr);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Begins a stage: rate and ETA count from now; `unit` names what
  /// ProgressState::count counts ("steps", "frames"; empty: no rate).
  void stage(std::string name, std::string unit);

  /// Call whenever work advances; describe() -> ProgressState is called
  /// only when a line is due.
  template <class Describe>
  void update(Describe&& describe) {
    if (!settings_.enabled || ++calls_ < check_every_) return;
    calls_ = 0;
    const Clock::time_point now = Clock::now();
    if (due(now)) show(describe(), now);
  }

  /// Takes a terminal's line away, so what is printed next starts clean.
  void clear();

 private:
  using Clock = std::chrono::steady_clock;
  bool due(Clock::time_point now);
  void show(const ProgressState& state, Clock::time_point now);

  std::string command_;
  ProgressSettings settings_;
  std::FILE* out_;
  std::string stage_;
  std::string unit_;
  Clock::time_point stage_start_;
  Clock::time_point last_check_;
  Clock::time_point next_line_;
  std::int64_t calls_ = 0;
  std::int64_t check_every_ = 1;
  bool line_shown_ = false;  // a terminal line is on screen
};

/// A duration as a person reads it: "42s", "3m05s", "2h07m".
std::string format_duration(double seconds);

}  // namespace formation::run

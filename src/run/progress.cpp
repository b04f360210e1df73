#include "formation/run/progress.hpp"

#include <fmt/format.h>
#include <sys/ioctl.h>

#include <algorithm>
#include <cmath>
#include <string_view>

namespace formation::run {

namespace {

// Clock reads are aimed at one every 10 to 100 ms: often enough for a line
// on time, rare enough to cost nothing next to a simulation step.
constexpr double kFastestCheck_s = 0.01;
constexpr double kSlowestCheck_s = 0.1;
constexpr std::int64_t kMostCallsPerCheck = std::int64_t{1} << 20;

double seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

// The terminal's width, so a rewritten line never wraps (a wrapped line
// cannot be taken back with a carriage return); 0 when unknown.
int terminal_width(std::FILE* out) {
  winsize w{};
  if (::ioctl(::fileno(out), TIOCGWINSZ, &w) != 0) return 0;
  return w.ws_col;
}

// A rate in its unit per second, with as many digits as it needs.
std::string format_rate(double per_s) {
  if (per_s >= 100.0) return fmt::format("{:.0f}", per_s);
  if (per_s >= 10.0) return fmt::format("{:.1f}", per_s);
  return fmt::format("{:.2f}", per_s);
}

}  // namespace

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0.0) return "?";
  const auto total = static_cast<long long>(std::llround(s));
  if (total < 60) return fmt::format("{}s", total);
  if (total < 3600) return fmt::format("{}m{:02}s", total / 60, total % 60);
  return fmt::format("{}h{:02}m", total / 3600, (total % 3600) / 60);
}

Progress::Progress(std::string command, const ProgressSettings& settings, std::FILE* out)
    : command_(std::move(command)), settings_(settings), out_(out) {
  const Clock::time_point now = Clock::now();
  stage_start_ = last_check_ = now;
  // The first line waits out the delay; off a terminal, a whole interval
  // too, so a log gets no line sooner than it asked for.
  const double first = settings_.terminal ? settings_.delay_s : std::max(settings_.delay_s, settings_.interval_s);
  next_line_ = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(first));
}

Progress::~Progress() { clear(); }

void Progress::stage(std::string name, std::string unit) {
  stage_ = std::move(name);
  unit_ = std::move(unit);
  stage_start_ = Clock::now();
  // A new stage's first calls may be much slower or faster than the last's.
  calls_ = 0;
  check_every_ = 1;
}

bool Progress::due(Clock::time_point now) {
  const double since = seconds(now - last_check_);
  last_check_ = now;
  if (since < kFastestCheck_s && check_every_ < kMostCallsPerCheck) {
    check_every_ *= 2;
  } else if (since > kSlowestCheck_s && check_every_ > 1) {
    check_every_ /= 2;
  }
  if (now < next_line_) return false;
  const double wait = settings_.terminal ? settings_.refresh_s : settings_.interval_s;
  next_line_ = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait));
  return true;
}

void Progress::show(const ProgressState& st, Clock::time_point now) {
  const double elapsed = seconds(now - stage_start_);
  std::string line = command_;
  if (!stage_.empty()) line += ": " + stage_;
  if (!st.detail.empty()) line += ": " + st.detail;
  if (!unit_.empty() && elapsed > 0.0) {
    line += fmt::format(", {} {}/s", format_rate(static_cast<double>(st.count) / elapsed), unit_);
  }
  if (st.total > 0.0) {
    const double fraction = std::clamp(st.done / st.total, 0.0, 1.0);
    line += fmt::format(", {:.0f}%", 100.0 * fraction);
    if (fraction > 0.0) {
      const double left = elapsed * (1.0 - fraction) / fraction;
      line += fmt::format(", ETA {}{}", format_duration(left), st.total_is_bound ? " at most" : "");
    }
  }
  line += fmt::format(" ({} elapsed)", format_duration(elapsed));
  if (settings_.terminal) {
    if (const int width = terminal_width(out_); width > 1 && line.size() >= static_cast<std::size_t>(width)) {
      line.resize(static_cast<std::size_t>(width - 1));
    }
    // Back to the line's start, the new text, the rest of the old one erased.
    line = "\r" + line + "\x1b[K";
    line_shown_ = true;
  } else {
    line += '\n';
  }
  // fputs, not fmt::print, which throws: a closed or full stderr must not end the work.
  std::fputs(line.c_str(), out_);
  std::fflush(out_);
}

void Progress::clear() {
  if (!line_shown_) return;
  std::fputs("\r\x1b[K", out_);
  std::fflush(out_);
  line_shown_ = false;
}

}  // namespace formation::run

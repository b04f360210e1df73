#include "formation/hardware/x80_plant.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>

#include "formation/hardware/x80_physics.hpp"

namespace formation::hardware {

using Clock = std::chrono::steady_clock;

X80Plant::X80Plant(const std::vector<PlantRobot>& robots, const X80RobotOptions& options,
                   std::chrono::milliseconds ready_timeout, const std::atomic<bool>* interrupt) {
  for (const PlantRobot& r : robots) {
    names_.push_back(r.name);
    robots_.push_back(std::make_unique<X80Robot>(open_link(r.address), r.start, options));
  }
  const auto deadline = Clock::now() + ready_timeout;
  auto all_ready = [this] {
    return std::all_of(robots_.begin(), robots_.end(), [](const auto& r) { return r->ready(); });
  };
  // The set-up goes out again every half second: on a lossy link one copy
  // may not arrive.
  auto next_setup = Clock::now();
  auto interrupted = [interrupt] { return interrupt && interrupt->load(); };
  while (!all_ready() && Clock::now() < deadline && !interrupted()) {
    if (Clock::now() >= next_setup) {
      for (auto& r : robots_)
        if (!r->ready()) r->start();
      next_setup = Clock::now() + std::chrono::milliseconds(500);
    }
    poll_all(Clock::now() + std::chrono::milliseconds(20));
  }
  if (interrupted()) {
    stop();
    throw Interrupted("interrupted while waiting for the robots to report; every robot stopped");
  }
  if (!all_ready()) {
    std::string silent;
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      if (robots_[i]->ready()) continue;
      silent += (silent.empty() ? "" : ", ") + names_[i] + " (" + robots_[i]->describe() + ")";
    }
    stop();
    throw LinkError(fmt::format("no feedback within {:.1f} s from {}",
                                std::chrono::duration<double>(ready_timeout).count(), silent));
  }
}

X80Plant::~X80Plant() {
  for (auto& r : robots_) r->shutdown();
}

void X80Plant::poll_all(Clock::time_point until) {
  do {
    for (auto& r : robots_) r->poll(std::chrono::milliseconds(robots_.size() > 1 ? 1 : 5));
  } while (Clock::now() < until);
}

void X80Plant::check_links() {
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const X80Robot& r = *robots_[i];
    if (!r.lost() && !r.fault()) continue;
    const std::string what =
        r.fault() ? "implausible feedback: " + *r.fault()
                  : fmt::format("no feedback for {:.2f} s on the {} stream", r.silence_s(), r.stalest_stream());
    stop();
    // With the feedback not to be believed, a stop may be sent but not seen.
    throw LinkError(
        fmt::format("robot {} ({}): {}; {}", names_[i], r.describe(), what,
                    unconfirmed_.empty() ? "every robot stopped" : "a stop sent to every robot, but " + unconfirmed_));
  }
}

std::function<void()> X80Plant::emergency_stop() const {
  std::vector<std::shared_ptr<Transport>> links;
  for (const auto& r : robots_) links.push_back(r->shared_link());
  return [links] {
    for (const auto& l : links) send_stop(*l);
  };
}

std::string stop_and_confirm(std::span<X80Robot* const> robots, std::span<const std::string> names) noexcept {
  assert(robots.size() == names.size());
  std::string unconfirmed;
  try {
    for (X80Robot* r : robots) r->stop();
    for (int attempt = 1;; ++attempt) {
      const auto until = Clock::now() + kStopRetry;
      do {
        for (X80Robot* r : robots) r->poll(std::chrono::milliseconds(robots.size() > 1 ? 1 : 5));
      } while (Clock::now() < until);
      const bool all = std::all_of(robots.begin(), robots.end(), [](X80Robot* r) { return r->stop_confirmed(); });
      if (all) return {};
      if (attempt == kStopTries) break;
      for (X80Robot* r : robots)
        if (!r->stop_confirmed()) r->stop();
    }
    for (std::size_t i = 0; i < robots.size(); ++i) {
      if (robots[i]->stop_confirmed()) continue;
      unconfirmed += fmt::format("{}{} did not report standing still after {} stops {:.1f} s apart",
                                 unconfirmed.empty() ? "" : "; ", names[i], kStopTries,
                                 std::chrono::duration<double>(kStopRetry).count());
    }
  } catch (const std::exception& e) {
    unconfirmed = std::string("the stop could not be confirmed: ") + e.what();
  }
  return unconfirmed;
}

void X80Plant::sense(std::size_t id, std::span<robot::RangeReading> out, int /*worker*/) {
  // Only the robot's last report is read, which nothing changes between acts.
  const auto r = robots_[id]->readings();
  assert(out.size() == model_.sensors.size() && r.size() >= out.size());
  for (std::size_t k = 0; k < out.size(); ++k) {
    // As simulated readings are: within the sensor's range, max range when nothing.
    const robot::RangeSensorSpec& spec = model_.sensors[k];
    out[k] = r[k].hit ? robot::RangeReading{std::clamp(r[k].range_m, spec.min_range_m, spec.max_range_m), true}
                      : robot::RangeReading{spec.max_range_m, false};
  }
}

void X80Plant::act(std::span<const robot::Twist> commands, double dt, const plant::Motion& motion) {
  assert(commands.size() == robots_.size() && motion.poses.size() == robots_.size() &&
         motion.executed.size() == robots_.size());
  const auto step = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt));
  const auto now = Clock::now();
  // Ticks on a fixed grid, so the steps' waits for a fresh sample do not
  // add up; a host a whole step behind restarts the grid rather than rush
  // to catch up.
  if (!started_ || now > next_tick_ + step) {
    if (started_) ++late_steps_;
    // A step ends at each robot's first sample after its tick, so the grid
    // is laid by the robots' last samples, not by now: from now, the first
    // step would last until up to a sample period past its tick, and its
    // arc would be longer than the command could drive in dt. Half a
    // period before the earliest last sample, the first step lasts no
    // longer than the later ones (dt, with a dt a multiple of the period),
    // and that robot's ticks fall between its samples, never on one, where
    // jitter would make a step end a period early or late. Not more than
    // a step back, so one stale robot cannot make the next step late.
    const auto half_period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(0.5 * x80::kFeedbackPeriodS));
    auto earliest = now;
    for (const auto& r : robots_) earliest = std::min(earliest, r->last_motor_sample_at());
    next_tick_ = std::max(earliest - half_period, now - step);
    started_ = true;
  }
  next_tick_ += step;
  for (std::size_t i = 0; i < robots_.size(); ++i) robots_[i]->drive(commands[i].v, commands[i].omega);
  poll_all(next_tick_);
  // The step ends at each robot's first odometry sample after the tick,
  // and the next command goes out right after it: between two reported
  // poses a robot then ran one command only (a single arc), not the end of
  // one and the start of the next.
  std::vector<std::uint64_t> seen(robots_.size());
  for (std::size_t i = 0; i < robots_.size(); ++i) seen[i] = robots_[i]->motor_samples();
  const auto give_up = next_tick_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt));
  auto fresh = [&] {
    for (std::size_t i = 0; i < robots_.size(); ++i)
      if (robots_[i]->motor_samples() == seen[i]) return false;
    return true;
  };
  while (!fresh() && Clock::now() < give_up) poll_all(Clock::now());
  check_links();
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    // What the robot did, not what it was told: the arc from its last pose
    // to this one (the loop wraps the heading).
    motion.executed[i] = robot::arc_between(motion.poses[i], robots_[i]->pose(), dt);
    motion.poses[i] = robots_[i]->pose();
  }
}

void X80Plant::stop() noexcept {
  std::vector<X80Robot*> robots;
  for (auto& r : robots_) robots.push_back(r.get());
  unconfirmed_ = stop_and_confirm(robots, names_);
}

}  // namespace formation::hardware

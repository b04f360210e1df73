#pragma once

#include <pthread.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

namespace formation::app {

// Every way a user or a session ends a program: Ctrl-C (SIGINT), kill
// (SIGTERM), a closed terminal or a dropped ssh session (SIGHUP), Ctrl-backslash
// (SIGQUIT). The first sets the flag, for the work to end its step, stop
// what it drives and write what it has. A second forces the exit at once
// (status 130), after the force action (stopping the robots) has run.
//
// The signals are blocked in every thread started after this object (so
// construct it before any thread is started) and taken by a thread that
// waits for them: no handler, no global. SIGPIPE is ignored while it
// lives, so a closed pipe on stdout is a write error, not the end of a
// program that drives robots.
class StopOnSignal {
 public:
  StopOnSignal() {
    sigemptyset(&set_);
    for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(&set_, s);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &ignore, &old_pipe_);
    waiter_ = std::thread([this] { wait(); });
  }
  ~StopOnSignal() {
    // Wake the waiter, whichever signal it is waiting for.
    closing_ = true;
    pthread_kill(waiter_.native_handle(), SIGTERM);
    waiter_.join();
    // A signal that came while the waiter was being woken is taken here,
    // not left pending to end the process once the mask is lifted.
    const timespec now{0, 0};
    while (sigtimedwait(&set_, nullptr, &now) > 0) {
    }
    sigaction(SIGPIPE, &old_pipe_, nullptr);
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

  const std::atomic<bool>& flag() const { return stop_; }

  /// What a second signal does before the process exits: it runs on the
  /// waiting thread, so it must be safe to call from another thread (it
  /// holds what it needs, not references into the work). Replaces any
  /// earlier one.
  void on_force(std::function<void()> action) {
    const std::lock_guard lock(mutex_);
    force_ = std::move(action);
  }

 private:
  void wait() {
    for (int signals = 0; signals < 2;) {
      int sig = 0;
      sigwait(&set_, &sig);
      if (closing_) return;
      ++signals;
      stop_ = true;
    }
    try {
      const std::lock_guard lock(mutex_);
      if (force_) force_();
    } catch (...) {
      // Exiting matters more than the action: the robots' watchdogs remain.
    }
    std::_Exit(130);
  }

  sigset_t set_{};
  sigset_t old_{};
  struct sigaction old_pipe_ {};
  std::atomic<bool> stop_{false};
  std::atomic<bool> closing_{false};
  std::mutex mutex_;
  std::function<void()> force_;
  std::thread waiter_;
};

}  // namespace formation::app

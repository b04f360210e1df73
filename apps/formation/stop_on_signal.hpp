#pragma once

#include <pthread.h>

#include <atomic>
#include <csignal>
#include <thread>

namespace formation::app {

// Blocks SIGINT and SIGTERM in every thread started after it, and sets the
// flag from a thread that waits for them: no handler, no global.
class StopOnSignal {
 public:
  StopOnSignal() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
    waiter_ = std::thread([this] {
      int sig = 0;
      sigwait(&set_, &sig);
      stop_ = true;
    });
  }
  ~StopOnSignal() {
    // Wake the waiter if no signal came (the work ended on its own).
    if (!stop_) pthread_kill(waiter_.native_handle(), SIGTERM);
    waiter_.join();
    // A signal that came while the waiter was being woken is taken here,
    // not left pending to end the process once the mask is lifted.
    const timespec now{0, 0};
    while (sigtimedwait(&set_, nullptr, &now) > 0) {
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  const std::atomic<bool>& flag() const { return stop_; }

 private:
  sigset_t set_{};
  sigset_t old_{};
  std::atomic<bool> stop_{false};
  std::thread waiter_;
};

}  // namespace formation::app

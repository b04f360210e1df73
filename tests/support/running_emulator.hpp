#pragma once

// An X80 emulator serving on its own thread while in scope, for the
// hardware tests.

#include <atomic>
#include <thread>

#include "formation/hardware/x80_emulator.hpp"

namespace formation::testing {

class RunningEmulator {
 public:
  explicit RunningEmulator(hardware::EmulatorConfig c)
      : emulator_(std::move(c)), thread_([this] { emulator_.serve(stop_); }) {}
  ~RunningEmulator() {
    stop_ = true;
    thread_.join();
  }
  RunningEmulator(const RunningEmulator&) = delete;
  RunningEmulator& operator=(const RunningEmulator&) = delete;
  hardware::Emulator& operator*() { return emulator_; }
  hardware::Emulator* operator->() { return &emulator_; }

 private:
  hardware::Emulator emulator_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace formation::testing

#pragma once

// An X80 emulator serving on its own thread while in scope, for the
// hardware tests.

#include <atomic>
#include <thread>

#include "formation/emulator/x80_emulator.hpp"

namespace formation::testing {

class RunningEmulator {
 public:
  explicit RunningEmulator(emulator::EmulatorConfig c)
      : emulator_(std::move(c)), thread_([this] { emulator_.serve(stop_); }) {}
  ~RunningEmulator() {
    stop_ = true;
    thread_.join();
  }
  RunningEmulator(const RunningEmulator&) = delete;
  RunningEmulator& operator=(const RunningEmulator&) = delete;
  emulator::Emulator& operator*() { return emulator_; }
  emulator::Emulator* operator->() { return &emulator_; }

 private:
  emulator::Emulator emulator_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace formation::testing

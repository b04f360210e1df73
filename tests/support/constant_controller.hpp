#pragma once

// A controller for tests that need robots moving at known twists.

#include <string_view>

#include "formation/control/controller.hpp"

namespace formation::testing {

/// Always asks for the same twist.
class Constant final : public control::Controller {
 public:
  Constant(double v, double omega) : cmd_{v, omega} {}
  control::Command decide(const control::Observation&) override { return cmd_; }
  std::string_view type() const override { return "constant"; }

 private:
  control::Command cmd_;
};

}  // namespace formation::testing

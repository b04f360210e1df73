#pragma once

#include <string>

namespace formation::app {

/// An error at the command line boundary: reported on stderr, exit 2.
struct UsageError {
  std::string message;
};

}  // namespace formation::app

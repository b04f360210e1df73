#pragma once

// What a call throws, for tests of the messages errors carry.

#include <gtest/gtest.h>

#include <string>
#include <utility>

namespace formation::testing {

/// The message of the E that f() throws; a test failure, and "", when it
/// throws nothing. Any other exception escapes (and fails the test).
template <class E, class F>
std::string thrown(F&& f) {
  try {
    std::forward<F>(f)();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception; none was thrown";
  return {};
}

}  // namespace formation::testing

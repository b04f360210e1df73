#include "formation/progress_settings.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <string_view>

#include "formation/io/text.hpp"
#include "formation/usage_error.hpp"

namespace formation::app {

run::ProgressSettings progress_settings(bool quiet) {
  run::ProgressSettings s;
  s.enabled = !quiet;
  s.terminal = ::isatty(STDERR_FILENO) == 1;
  if (const char* env = std::getenv(kProgressIntervalEnv); env && *env) {
    const std::string_view text(env);
    const auto v = io::parse_number(text);
    if (!v || !(*v > 0.0)) {
      throw UsageError{fmt::format("{}='{}': expected the seconds between progress lines, a number > 0",
                                   kProgressIntervalEnv, text)};
    }
    s.interval_s = *v;
  }
  return s;
}

}  // namespace formation::app

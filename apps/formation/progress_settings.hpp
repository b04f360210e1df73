#pragma once

// How the command line shows progress: on a terminal or not, how often.

#include "formation/run/progress.hpp"

namespace formation::app {

/// The name of the environment variable that sets ProgressSettings::interval_s.
inline constexpr const char* kProgressIntervalEnv = "FORMATION_PROGRESS_INTERVAL";

/// The settings for this process: a terminal when stderr is one, the
/// interval from $FORMATION_PROGRESS_INTERVAL (seconds) when set, nothing
/// when quiet. Throws UsageError when the variable is not a number > 0.
run::ProgressSettings progress_settings(bool quiet);

}  // namespace formation::app

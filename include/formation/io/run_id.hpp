#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace formation::io {

/// A run's identity: 16 hex digits drawn from the system's random source,
/// written into every file of the run (metrics.json's "run_id", the first
/// line of trajectory.csv and of the scenario.yaml copy), so files of two
/// runs in one directory are told apart.
std::string make_run_id();

/// The comment line that carries a run id in a CSV or YAML file:
/// "# run_id: 0123456789abcdef\n".
std::string run_id_line(std::string_view id);

/// The run id of a line as run_id_line() writes it (no newline), if it is one.
std::optional<std::string> parse_run_id_line(std::string_view line);

/// The run id in the first line of a file, if it has one there (nullopt too
/// when the file cannot be read).
std::optional<std::string> read_run_id(const std::filesystem::path& file);

/// Checks that dir holds one run, complete: metrics.json says "complete":
/// true and gives a run id, trajectory.csv carries the same, and so does the
/// scenario.yaml copy if it carries one (a scenario file run with --out its
/// own folder carries none). Returns what is wrong, naming the files, empty
/// when all holds.
std::string check_one_complete_run(const std::filesystem::path& dir);

}  // namespace formation::io

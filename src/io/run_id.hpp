#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "formation/io/file_error.hpp"

namespace formation::io {

/// A run's identity: 16 hex digits drawn from the system's random source,
/// in metrics.json ("run_id") and the first line of the scenario.yaml copy.
/// trajectory.csv keeps the format the contract gives it (its header
/// first); metrics.json names it by its size and CRC-32 instead
/// ("trajectory_bytes", "trajectory_crc32"). So files of two runs in one
/// directory are told apart.
std::string make_run_id();

/// CRC-32 (IEEE 802.3, as zlib's crc32 and Python's zlib.crc32), continued
/// from crc over the bytes.
std::uint32_t crc32(std::string_view bytes, std::uint32_t crc = 0);
/// "0x" and eight hex digits, as metrics.json writes a CRC.
std::string crc32_text(std::uint32_t crc);

/// The comment line that carries a run id in a CSV or YAML file:
/// "# run_id: 0123456789abcdef\n".
std::string run_id_line(std::string_view id);

/// The run id of a line as run_id_line() writes it (no newline), if it is one.
std::optional<std::string> parse_run_id_line(std::string_view line);

/// The run id in the first line of a file, if it has one there (nullopt too
/// when the file cannot be read).
std::optional<std::string> read_run_id(const std::filesystem::path& file);

/// Checks that dir holds one run, complete: metrics.json says "complete":
/// true and gives a run id, trajectory.csv is the one it names (its size and
/// CRC-32; a run with --no-trajectory names none and has none), and the
/// scenario.yaml copy carries the same run id if it carries one (a scenario
/// file run with --out its own folder carries none). Throws FileError saying
/// what is wrong, naming the files, unless all holds.
void check_one_complete_run(const std::filesystem::path& dir);

}  // namespace formation::io

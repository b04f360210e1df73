#include "io/run_id.hpp"

#include <fmt/format.h>

#include <array>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

namespace formation::io {

namespace fs = std::filesystem;

namespace {
constexpr std::string_view kPrefix = "# run_id: ";

// The reflected CRC-32 table (polynomial 0xEDB88320), built once at
// compile time; zlib is not a dependency of this layer, and these lines
// are all it would give.
constexpr std::array<std::uint32_t, 256> kCrcTable = [] {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}();
}  // namespace

std::uint32_t crc32(std::string_view bytes, std::uint32_t crc) {
  crc = ~crc;
  for (const char ch : bytes) crc = kCrcTable[(crc ^ static_cast<std::uint8_t>(ch)) & 0xffu] ^ (crc >> 8);
  return ~crc;
}

std::string crc32_text(std::uint32_t crc) { return fmt::format("0x{:08x}", crc); }

std::string make_run_id() {
  std::random_device rd;
  const std::uint64_t high = rd(), low = rd();
  return fmt::format("{:016x}", (high << 32) ^ low);
}

std::string run_id_line(std::string_view id) { return fmt::format("{}{}\n", kPrefix, id); }

std::optional<std::string> parse_run_id_line(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (!line.starts_with(kPrefix) || line.size() == kPrefix.size()) return std::nullopt;
  return std::string(line.substr(kPrefix.size()));
}

std::optional<std::string> read_run_id(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  if (!in || !std::getline(in, line)) return std::nullopt;
  return parse_run_id_line(line);
}

void check_one_complete_run(const fs::path& dir) {
  const fs::path metrics = dir / "metrics.json";
  const auto incomplete = [&](std::string_view why) {
    return fmt::format(
        "'{}' does not hold a complete run: {} (a run writes metrics.json last, when every other file is written; "
        "was it stopped, or is it still running?)",
        dir.string(), why);
  };
  std::ifstream in(metrics);
  if (!in) throw FileError(incomplete(fmt::format("there is no {}", metrics.string())));
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    throw FileError(incomplete(fmt::format("{} is not a JSON object", metrics.string())));
  const auto complete = j.find("complete");
  if (complete == j.end() || *complete != true) {
    throw FileError(incomplete(fmt::format("{} does not say \"complete\": true", metrics.string())));
  }
  const auto id = j.find("run_id");
  if (id == j.end() || !id->is_string()) throw FileError(incomplete(fmt::format("{} has no run_id", metrics.string())));
  const std::string run = id->get<std::string>();
  const auto mixed = [&](const fs::path& file, const std::optional<std::string>& other) {
    return fmt::format(
        "'{}' mixes runs: {} is of run {} but {} {}; run again into an empty directory (or the same one: a run "
        "removes an earlier run's files)",
        dir.string(), metrics.string(), run, file.string(),
        other ? fmt::format("of run {}", *other) : std::string("carries no run id"));
  };
  const fs::path trajectory = dir / "trajectory.csv";
  std::error_code ec;
  const bool has_trajectory = fs::exists(trajectory, ec);
  const auto named_crc = j.find("trajectory_crc32");
  const bool names_one = named_crc != j.end() && named_crc->is_string();
  if (has_trajectory != names_one) {
    throw FileError(fmt::format(
        "'{}' mixes runs: {}", dir.string(),
        has_trajectory
            ? fmt::format("{} names no trajectory (a run with --no-trajectory) but {} is there", metrics.string(),
                          trajectory.string())
            : fmt::format("{} names a trajectory but {} is not there", metrics.string(), trajectory.string())));
  }
  if (has_trajectory) {
    std::ifstream t(trajectory, std::ios::binary);
    std::uint32_t crc = 0;
    std::uint64_t bytes = 0;
    std::array<char, 1 << 16> block{};
    while (t) {
      t.read(block.data(), block.size());
      const auto n = static_cast<std::size_t>(t.gcount());
      crc = crc32(std::string_view(block.data(), n), crc);
      bytes += n;
    }
    const auto named_bytes = j.find("trajectory_bytes");
    if (crc32_text(crc) != named_crc->get<std::string>() || named_bytes == j.end() || *named_bytes != bytes) {
      throw FileError(fmt::format(
          "'{}' mixes runs: {} is not the trajectory {} of run {} was written with ({} bytes, CRC-32 {}; it names {}, "
          "{}); run again into an empty directory (or the same one: a run removes an earlier run's files)",
          dir.string(), trajectory.string(), metrics.string(), run, bytes, crc32_text(crc),
          named_bytes == j.end() ? std::string("no size") : named_bytes->dump() + " bytes",
          named_crc->get<std::string>()));
    }
  }
  const fs::path scenario = dir / "scenario.yaml";
  if (const auto other = read_run_id(scenario); other && other != run) throw FileError(mixed(scenario, other));
}

}  // namespace formation::io

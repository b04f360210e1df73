#include "formation/io/run_id.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

namespace formation::io {

namespace fs = std::filesystem;

namespace {
constexpr std::string_view kPrefix = "# run_id: ";
}  // namespace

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

std::string check_one_complete_run(const fs::path& dir) {
  const fs::path metrics = dir / "metrics.json";
  const auto incomplete = [&](std::string_view why) {
    return fmt::format(
        "'{}' does not hold a complete run: {} (a run writes metrics.json last, when every other file is written; "
        "was it stopped, or is it still running?)",
        dir.string(), why);
  };
  std::ifstream in(metrics);
  if (!in) return incomplete(fmt::format("there is no {}", metrics.string()));
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return incomplete(fmt::format("{} is not a JSON object", metrics.string()));
  const auto complete = j.find("complete");
  if (complete == j.end() || *complete != true) {
    return incomplete(fmt::format("{} does not say \"complete\": true", metrics.string()));
  }
  const auto id = j.find("run_id");
  if (id == j.end() || !id->is_string()) return incomplete(fmt::format("{} has no run_id", metrics.string()));
  const std::string run = id->get<std::string>();
  const auto mixed = [&](const fs::path& file, const std::optional<std::string>& other) {
    return fmt::format(
        "'{}' mixes runs: {} is of run {} but {} {}; run again into an empty directory (or the same one: a run "
        "removes an earlier run's files)",
        dir.string(), metrics.string(), run, file.string(),
        other ? fmt::format("of run {}", *other) : std::string("carries no run id"));
  };
  const fs::path trajectory = dir / "trajectory.csv";
  // A run with --no-trajectory has none; whoever needs it says so.
  std::error_code ec;
  if (const auto other = read_run_id(trajectory); fs::exists(trajectory, ec) && other != run) {
    return mixed(trajectory, other);
  }
  const fs::path scenario = dir / "scenario.yaml";
  if (const auto other = read_run_id(scenario); other && other != run) return mixed(scenario, other);
  return {};
}

}  // namespace formation::io

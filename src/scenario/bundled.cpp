// The scenarios that come with formation: where they are, and finding one by
// name.

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "formation/scenario/scenario.hpp"

namespace formation::scenario {

namespace fs = std::filesystem;

fs::path bundled_dir() {
  if (const char* env = std::getenv("FORMATION_SCENARIOS"); env && *env) return env;
  // Beside the executable: a build in the source tree (build/bin/formation
  // -> scenarios/) or an installed one (PREFIX/bin -> PREFIX/share/formation/).
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const fs::path& rel : {fs::path("../../scenarios"), fs::path("../share/formation/scenarios")}) {
      fs::path dir = (exe.parent_path() / rel).lexically_normal();
      if (fs::is_directory(dir, ec)) return dir;
    }
  }
  return "scenarios";
}

std::optional<fs::path> resolve(const std::string& arg) { return resolve(arg, bundled_dir()); }

std::optional<fs::path> resolve(const std::string& arg, const fs::path& dir) {
  std::error_code ec;
  if (fs::is_regular_file(arg, ec)) return fs::path(arg);
  fs::path bundled = dir / (arg + ".yaml");
  if (fs::is_regular_file(bundled, ec)) return bundled;
  bundled = dir / arg;
  if (fs::is_regular_file(bundled, ec)) return bundled;
  // Something that is there but no regular file (a directory, a FIFO): as
  // it is, so that load says what it is rather than that nothing is there.
  if (fs::exists(fs::symlink_status(arg, ec)) && !arg.empty()) return fs::path(arg);
  return std::nullopt;
}

std::vector<BundledScenario> list_bundled() { return list_bundled(bundled_dir()); }

std::vector<BundledScenario> list_bundled(const fs::path& dir) {
  std::vector<BundledScenario> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (!it->is_regular_file() || it->path().extension() != ".yaml") continue;
    fs::path rel = fs::relative(it->path(), dir, ec);
    rel.replace_extension();
    BundledScenario b{rel.generic_string(), "", it->path()};
    try {
      const YAML::Node n = YAML::LoadFile(it->path().string());
      if (n.IsMap() && n["description"] && n["description"].IsScalar()) b.description = n["description"].Scalar();
    } catch (const YAML::Exception&) {
      b.description = "(unreadable)";
    }
    out.push_back(std::move(b));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return out;
}

}  // namespace formation::scenario

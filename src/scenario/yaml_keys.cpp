#include "scenario/yaml_keys.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <set>

namespace formation::scenario {

std::string join_key(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

bool check_mapping_keys(const YAML::Node& n, const std::string& path, const std::vector<std::string>& allowed,
                        const std::string& top_level, const KeyProblem& report) {
  if (!n.IsMap()) {
    report(n, path, path.empty() ? top_level : "expected a mapping");
    return false;
  }
  std::set<std::string> seen;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string();
    if (!seen.insert(key).second) {
      report(it->first, join_key(path, key), fmt::format("duplicate key '{}'", key));
    } else if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      report(it->first, join_key(path, key), fmt::format("unknown key '{}' (expected one of: {})", key, list));
    }
  }
  return true;
}

}  // namespace formation::scenario

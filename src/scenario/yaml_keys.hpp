#pragma once

#include <functional>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace formation::scenario {

/// The dotted path of `key` under `path` ("" is the document's top).
std::string join_key(const std::string& path, const std::string& key);

/// Told of one problem with a YAML node: where it is, its key path, what.
using KeyProblem = std::function<void(const YAML::Node& at, const std::string& path, const std::string& message)>;

/// Checks that `n` is a mapping whose keys are distinct (yaml-cpp keeps
/// both of a repeated key, and a lookup would silently use one) and each
/// one of `allowed`, reporting every problem; `top_level` is what to say
/// when the document itself (path "") is not a mapping. Returns whether n
/// is a mapping, so the caller can go on reading it.
bool check_mapping_keys(const YAML::Node& n, const std::string& path, const std::vector<std::string>& allowed,
                        const std::string& top_level, const KeyProblem& report);

}  // namespace formation::scenario

#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace formation::scenario {

/// One key a scenario file may hold. The loader accepts exactly these
/// keys (it asks keys_of for each mapping it reads), `formation params`
/// prints them, and docs/scenario-format.md documents each (a test checks).
struct KeyInfo {
  /// Dotted path; `[]` stands for any item of a list: robots[].pose.
  std::string path;
  std::string type;           ///< number, true | false, a | b, [x, y], mapping, list of ..., text
  std::string unit;           ///< as typed in the file; empty for none
  std::string default_value;  ///< empty: required or none (see doc)
  std::string range;          ///< allowed numbers in words; empty: any
  std::string doc;
};

/// Every key the loader accepts, in the order of a file's sections.
/// `controller.params.*` lists the keys of every controller type; the doc
/// says which type reads each.
const std::vector<KeyInfo>& scenario_keys();

/// The names of the keys directly under `section`: "" for the top level,
/// "sim", "world.map", "robots[]", "world.obstacles[].circle", ...
std::vector<std::string> keys_of(std::string_view section);

}  // namespace formation::scenario

#pragma once

// What was built: the project's version and the commit of the tree built
// (generated at build time by build_info.cmake).

#include <string_view>

namespace formation::app {

/// The version of `project(formation VERSION ...)` in CMakeLists.txt, e.g. "0.1.0".
std::string_view version();
/// `git describe --always --dirty` of the source tree when it was built
/// (a "-dirty" suffix: with uncommitted changes), or "unknown" without git.
std::string_view commit();

}  // namespace formation::app

# Writes OUTPUT, the C++ source of formation::app::version() and commit(),
# at build time (cmake -P), so the commit is the one built, not the one
# configured. The file is rewritten only when its text changes, so an
# unchanged commit recompiles nothing.
#
# -DSOURCE_DIR=... -DOUTPUT=... -DVERSION=... [-DGIT=path/to/git]
set(commit "unknown")
if(GIT)
  execute_process(COMMAND "${GIT}" -C "${SOURCE_DIR}" describe --always --dirty --abbrev=12
                  OUTPUT_VARIABLE described RESULT_VARIABLE status ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  # Outside a git tree (a source tarball), or git failing: "unknown".
  if(status EQUAL 0 AND NOT described STREQUAL "")
    set(commit "${described}")
  endif()
endif()
set(text "// Generated at build time by apps/formation/build_info.cmake; do not edit.
#include \"formation/build_info.hpp\"

namespace formation::app {

std::string_view version() { return \"${VERSION}\"; }
std::string_view commit() { return \"${commit}\"; }

}  // namespace formation::app
")
set(old "")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUTPUT}" "${text}")
endif()

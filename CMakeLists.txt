cmake_minimum_required(VERSION 3.25)
project(formation VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(FORMATION_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# Off by default when formation is a subproject (add_subdirectory).
option(FORMATION_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(FORMATION_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(FORMATION_BUILD_PYTHON "Build the Python module (pybind11)" ${PROJECT_IS_TOP_LEVEL})
if(FORMATION_BUILD_PYTHON)
  # The library's static archives go into the Python module, a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  # ... without the cost of calls that a shared object could interpose.
  add_compile_options(-fno-semantic-interposition)
endif()

# Determinism: no fused multiply-add contraction, so results do not depend
# on which instructions the compiler picks.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wno-missing-field-initializers -Werror -ffp-contract=off)
# GCC 12 reports -Wrestrict on std::string appends at -O3 that cannot
# overlap (GCC bug 105329); keep the warning off rather than the build red.
# It also reports -Wfree-nonheap-object on a std::vector freed after
# std::sort at -O3 (the polygon sweep's events), a pointer it cannot follow
# (a false positive of GCC 12); the sanitized build runs that code clean.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict -Wno-free-nonheap-object)
endif()
if(FORMATION_SANITIZE)
  # float-cast-overflow: a double out of an integer's range cast to it (a
  # pixel count, a tick count) is undefined, and not in -fsanitize=undefined.
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

find_package(PkgConfig REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(GIF REQUIRED)
find_package(TBB REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

include(GNUInstallDirs)

# One target per layer; each links only the layers above it (DESIGN.md),
# so a forbidden include fails to link. A layer's target is formation::NAME,
# but the formation layer's (shapes, slots, the team), which is
# formation::team: formation::formation is the whole library.
set(formation_layers)
function(formation_layer name)
  cmake_parse_arguments(L "" "" "DEPS" ${ARGN})
  set(target ${name})
  if(name STREQUAL "formation")
    set(target team)
  endif()
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(formation_${target} STATIC ${srcs})
  target_include_directories(formation_${target}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(formation_${target} PUBLIC ${L_DEPS})
  set_target_properties(formation_${target} PROPERTIES EXPORT_NAME ${target})
  add_library(formation::${target} ALIAS formation_${target})
  set(formation_layers ${formation_layers} formation_${target} PARENT_SCOPE)
endfunction()

formation_layer(geometry)
formation_layer(random)
formation_layer(world DEPS formation::geometry formation::random PkgConfig::CAIRO fmt::fmt)
formation_layer(robot DEPS formation::geometry)
formation_layer(sensing DEPS formation::world formation::robot formation::random)
formation_layer(control DEPS formation::geometry fmt::fmt)
formation_layer(formation DEPS formation::control fmt::fmt)
formation_layer(plant DEPS formation::robot)
formation_layer(sim DEPS formation::sensing formation::control formation::team formation::plant)
target_link_libraries(formation_sim PRIVATE TBB::tbb)
formation_layer(scenario DEPS formation::sim yaml-cpp fmt::fmt)
formation_layer(io DEPS formation::sim nlohmann_json::nlohmann_json fmt::fmt)
formation_layer(render DEPS formation::sim formation::io PkgConfig::CAIRO GIF::GIF)
formation_layer(hardware DEPS formation::plant fmt::fmt)
formation_layer(emulator DEPS formation::hardware formation::sensing)
formation_layer(run DEPS formation::scenario formation::io formation::render fmt::fmt)
formation_layer(study DEPS formation::run formation::scenario formation::io formation::render yaml-cpp nlohmann_json::nlohmann_json fmt::fmt)
# A layer that includes one it may not use fails the build, not only a
# test: tools/check_layers.py runs before any layer is compiled, again
# whenever a header or source changes.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  file(GLOB_RECURSE layer_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/formation/*.hpp
       ${PROJECT_SOURCE_DIR}/src/*.hpp ${PROJECT_SOURCE_DIR}/src/*.cpp)
  set(layers_ok ${PROJECT_BINARY_DIR}/layers.ok)
  add_custom_command(OUTPUT ${layers_ok}
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_layers.py --quiet ${PROJECT_SOURCE_DIR}
    COMMAND ${CMAKE_COMMAND} -E touch ${layers_ok}
    DEPENDS ${PROJECT_SOURCE_DIR}/tools/check_layers.py ${layer_sources}
    COMMENT "Checking that every layer includes only the layers it may use")
  add_custom_target(formation_layers_check DEPENDS ${layers_ok})
  foreach(t ${formation_layers})
    add_dependencies(${t} formation_layers_check)
  endforeach()
else()
  message(STATUS "No Python 3: the layers' includes are checked by the tests only")
endif()

# The replay player (src/render/replay/) embedded in the render library as
# string literals, regenerated whenever one of its files changes.
set(replay_player ${PROJECT_SOURCE_DIR}/src/render/replay)
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/generated/replay_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${replay_player} -DOUTPUT=${PROJECT_BINARY_DIR}/generated/replay_assets.cpp
          -P ${replay_player}/embed.cmake
  DEPENDS ${replay_player}/embed.cmake ${replay_player}/replay.html ${replay_player}/replay.css ${replay_player}/replay.js
  COMMENT "Embedding the replay player")
target_sources(formation_render PRIVATE ${PROJECT_BINARY_DIR}/generated/replay_assets.cpp)

# The whole library, for programs built on it (docs/library.md).
add_library(formation_library INTERFACE)
target_link_libraries(formation_library INTERFACE ${formation_layers})
set_target_properties(formation_library PROPERTIES EXPORT_NAME formation)
if(FORMATION_SANITIZE)
  # An instrumented library needs the sanitizers' runtime in what links it.
  target_link_options(formation_library INTERFACE -fsanitize=address,undefined,float-cast-overflow)
endif()
add_library(formation::formation ALIAS formation_library)

# The version and the commit the CLI reports (--version, metrics.json). The
# commit is read at every build, not at configure time, so it is the one
# built; the source is rewritten only when it changes.
find_package(Git QUIET)
set(build_info ${PROJECT_BINARY_DIR}/generated/build_info.cpp)
add_custom_target(formation_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${build_info} -DVERSION=${PROJECT_VERSION}
          -DGIT=${GIT_EXECUTABLE} -P ${PROJECT_SOURCE_DIR}/apps/formation/build_info.cmake
  BYPRODUCTS ${build_info}
  COMMENT "Reading the commit being built")

add_executable(formation apps/formation/main.cpp apps/formation/progress_settings.cpp
               apps/formation/x80_commands.cpp apps/formation/sweep_command.cpp ${build_info})
add_dependencies(formation formation_build_info)
target_link_libraries(formation PRIVATE formation::run formation::scenario formation::io formation::render formation::hardware formation::emulator formation::study CLI11::CLI11 fmt::fmt)
target_include_directories(formation PRIVATE ${PROJECT_SOURCE_DIR}/apps)

# An installed CLI finds its bundled scenarios in PREFIX/share/formation/scenarios.
install(TARGETS formation RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/formation/scenarios)
# The library as a CMake package: find_package(formation) and
# target_link_libraries(app formation::formation).
install(TARGETS ${formation_layers} formation_library EXPORT formationTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/formation DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(formation_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/formation)
install(EXPORT formationTargets NAMESPACE formation:: DESTINATION ${formation_cmake_dir})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/formationConfig.cmake.in ${PROJECT_BINARY_DIR}/formationConfig.cmake
  INSTALL_DESTINATION ${formation_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/formationConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/formationConfig.cmake ${PROJECT_BINARY_DIR}/formationConfigVersion.cmake
  DESTINATION ${formation_cmake_dir})

if(FORMATION_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(FORMATION_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FORMATION_BUILD_BENCH)
  add_subdirectory(bench)
endif()

find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per layer, from tests/<layer>/test_*.cpp.
foreach(layer geometry random world robot sensing control formation plant sim scenario io render hardware emulator study run)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/test_*.cpp)
  if(srcs)
    add_executable(test_${layer} ${srcs})
    target_link_libraries(test_${layer} PRIVATE formation::${layer} GTest::gtest_main)
    # The tests see a layer's private headers (src/<layer>/*.hpp) too.
    target_include_directories(test_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
    target_compile_definitions(test_${layer} PRIVATE
      FORMATION_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    gtest_discover_tests(test_${layer} TEST_PREFIX ${layer}. DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  endif()
endforeach()
# Closed-loop follower tests move robots with the robot layer's exact arcs.
target_link_libraries(test_control PRIVATE formation::robot)
# The driver is tested against emulated robots.
target_link_libraries(test_hardware PRIVATE formation::emulator)

# The X80 stream decoder under libFuzzer (clang, from scripts/install-deps.sh),
# built apart from the rest with clang's own sanitizers, run for a bounded time.
find_program(FORMATION_CLANGXX clang++ REQUIRED)
set(fuzz_decoder ${CMAKE_CURRENT_BINARY_DIR}/fuzz/fuzz_x80_decoder)
add_custom_command(OUTPUT ${fuzz_decoder}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/fuzz
  COMMAND ${FORMATION_CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
          -I${CMAKE_SOURCE_DIR}/include
          ${CMAKE_SOURCE_DIR}/src/hardware/x80_protocol.cpp ${CMAKE_CURRENT_SOURCE_DIR}/hardware/fuzz_x80_decoder.cpp
          -o ${fuzz_decoder}
  DEPENDS ${CMAKE_SOURCE_DIR}/src/hardware/x80_protocol.cpp ${CMAKE_SOURCE_DIR}/include/formation/hardware/x80_protocol.hpp
          ${CMAKE_CURRENT_SOURCE_DIR}/hardware/fuzz_x80_decoder.cpp
  COMMENT "Building the X80 decoder fuzzer with clang")
add_custom_target(fuzz_x80_decoder_build ALL DEPENDS ${fuzz_decoder})
add_test(NAME hardware.fuzz_stream_decoder
  COMMAND ${fuzz_decoder} -max_total_time=30 -seed=1 -print_final_stats=1 -dict=${CMAKE_CURRENT_SOURCE_DIR}/hardware/x80.dict)
set_tests_properties(hardware.fuzz_stream_decoder PROPERTIES TIMEOUT 120)

# The joystick's byte stream under libFuzzer, from the seeds in
# hardware/corpus/joystick; what it finds goes to the build tree, never
# into the sources.
set(fuzz_joystick ${CMAKE_CURRENT_BINARY_DIR}/fuzz/fuzz_joystick)
add_custom_command(OUTPUT ${fuzz_joystick}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/fuzz/joystick_found
  COMMAND ${FORMATION_CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined,float-cast-overflow
          -fno-sanitize-recover=undefined,float-cast-overflow -I${CMAKE_SOURCE_DIR}/include
          ${CMAKE_SOURCE_DIR}/src/hardware/teleop.cpp ${CMAKE_CURRENT_SOURCE_DIR}/hardware/fuzz_joystick.cpp
          -o ${fuzz_joystick}
  DEPENDS ${CMAKE_SOURCE_DIR}/src/hardware/teleop.cpp ${CMAKE_SOURCE_DIR}/include/formation/hardware/teleop.hpp
          ${CMAKE_CURRENT_SOURCE_DIR}/hardware/fuzz_joystick.cpp
  COMMENT "Building the joystick stream fuzzer with clang")
add_custom_target(fuzz_joystick_build ALL DEPENDS ${fuzz_joystick})
add_test(NAME hardware.fuzz_joystick
  COMMAND ${fuzz_joystick} -max_total_time=10 -seed=1 -print_final_stats=1
          ${CMAKE_CURRENT_BINARY_DIR}/fuzz/joystick_found ${CMAKE_CURRENT_SOURCE_DIR}/hardware/corpus/joystick)
set_tests_properties(hardware.fuzz_joystick PROPERTIES TIMEOUT 120)

# ---- Input fuzzers: the scenario loader and the PNG map reader ----------
# libFuzzer targets under clang's ASan and UBSan (float-cast-overflow too),
# as the decoder's above, but over several layers: each source is compiled
# by clang into an object of its own (in parallel, rebuilt when a header it
# includes changes), and each fuzzer linked from those with Debian's
# libraries. Each runs for a bounded time from a seed corpus committed in
# tests/fuzz/corpus/<target>/ (tests/fuzz/run_fuzzer.cmake); what it finds
# new goes to the build tree, emptied before each run.
set(fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
set(fuzz_out ${CMAKE_CURRENT_BINARY_DIR}/fuzz)
set(fuzz_flags -std=c++20 -O1 -g -ffp-contract=off -fno-omit-frame-pointer
    -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=undefined,float-cast-overflow)
set(fuzz_includes -I${CMAKE_SOURCE_DIR}/include -I${CMAKE_SOURCE_DIR}/src)
foreach(dir ${CAIRO_INCLUDE_DIRS})
  list(APPEND fuzz_includes -I${dir})
endforeach()
# The objects of the layers the loader needs, by layer.
set(fuzz_objects_by_layer)
foreach(layer geometry random world robot sensing control formation plant sim scenario)
  file(GLOB layer_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${layer}/*.cpp)
  set(fuzz_${layer}_objects)
  foreach(src ${layer_srcs})
    get_filename_component(stem ${src} NAME_WE)
    set(obj ${fuzz_out}/obj/${layer}_${stem}.o)
    add_custom_command(OUTPUT ${obj}
      COMMAND ${FORMATION_CLANGXX} ${fuzz_flags} -fsanitize=fuzzer-no-link ${fuzz_includes}
              -MD -MF ${obj}.d -c ${src} -o ${obj}
      DEPENDS ${src} DEPFILE ${obj}.d
      COMMENT "Compiling src/${layer}/${stem}.cpp for the fuzzers (clang)" VERBATIM)
    list(APPEND fuzz_${layer}_objects ${obj})
  endforeach()
endforeach()
set(fuzz_libs $<TARGET_LINKER_FILE:yaml-cpp> $<TARGET_LINKER_FILE:fmt::fmt> $<TARGET_LINKER_FILE:TBB::tbb>
    ${CAIRO_LINK_LIBRARIES} -lpthread)
# formation_fuzzer(NAME TEST_NAME SECONDS LAYERS...): builds fuzz/NAME.cpp
# against the layers' objects, and runs it as ctest TEST_NAME.
function(formation_fuzzer name test seconds)
  set(objs)
  foreach(layer ${ARGN})
    list(APPEND objs ${fuzz_${layer}_objects})
  endforeach()
  set(exe ${fuzz_out}/fuzz_${name})
  add_custom_command(OUTPUT ${exe}
    COMMAND ${FORMATION_CLANGXX} ${fuzz_flags} -fsanitize=fuzzer ${fuzz_includes}
            "-DFORMATION_FUZZ_FILE=\"${fuzz_dir}/scenario.yaml\""
            ${fuzz_dir}/fuzz_${name}.cpp ${objs} ${fuzz_libs} -o ${exe}
    DEPENDS ${fuzz_dir}/fuzz_${name}.cpp ${objs}
    COMMENT "Linking the ${name} fuzzer (clang)" VERBATIM)
  add_custom_target(fuzz_${name}_build ALL DEPENDS ${exe})
  add_test(NAME ${test}
    COMMAND ${CMAKE_COMMAND} -DFUZZER=${exe} -DFOUND=${fuzz_out}/found_${name} -DSEEDS=${fuzz_dir}/corpus/${name}
            -DDICT=${fuzz_dir}/${name}.dict -DSECONDS=${seconds} -P ${fuzz_dir}/run_fuzzer.cmake)
  set_tests_properties(${test} PROPERTIES TIMEOUT 300
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp" WORKING_DIRECTORY ${fuzz_out})
endfunction()
formation_fuzzer(scenario_loader scenario.fuzz_loader 10 geometry random world robot sensing control formation plant sim scenario)
formation_fuzzer(png_map world.fuzz_png_map 10 geometry random world)
# ---- end of the input fuzzers ---------------------------------------------

# End-to-end tests through the CLI, in Python (Debian's python3, with the
# PyYAML that tools/check_run.py, the independent re-check of a run, needs).
if(EXISTS /usr/bin/python3)
  set(FORMATION_PYTHON /usr/bin/python3)
else()
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(FORMATION_PYTHON ${Python3_EXECUTABLE})
endif()
set(lsan_env "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
add_test(NAME golden.bundled_scenarios
  COMMAND ${FORMATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/golden/test_bundled.py $<TARGET_FILE:formation> ${CMAKE_SOURCE_DIR})
# Hard instances of the world families, generated afresh and run as recorded.
add_test(NAME golden.family_instances
  COMMAND ${FORMATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/golden/test_families.py $<TARGET_FILE:formation> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.commands
  COMMAND ${FORMATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.py $<TARGET_FILE:formation> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.bad_input
  COMMAND ${FORMATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_bad_input.py $<TARGET_FILE:formation> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.pictures
  COMMAND ${FORMATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_pictures.py $<TARGET_FILE:formation> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.x80_emulator
  COMMAND ${FORMATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_x80_emulator.py $<TARGET_FILE:formation> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.x80_backend
  COMMAND ${FORMATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_x80_backend.py $<TARGET_FILE:formation> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.install
  COMMAND ${FORMATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_install.py $<TARGET_FILE:formation> ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR})

add_test(NAME cli.x80_teleop
  COMMAND ${FORMATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_x80_teleop.py $<TARGET_FILE:formation> ${CMAKE_SOURCE_DIR})
# Outputs never lost or mixed: a full disk, signals, kill -9, used directories, render's refusals.
add_test(NAME cli.outputs_safety
  COMMAND ${FORMATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_outputs_safety.py $<TARGET_FILE:formation> ${CMAKE_SOURCE_DIR})
# tools/check_run.py catches faults planted into copies of real runs.
add_test(NAME checker.planted_faults
  COMMAND ${FORMATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/checker/test_check_run.py $<TARGET_FILE:formation> ${CMAKE_SOURCE_DIR})
set_tests_properties(golden.bundled_scenarios golden.family_instances cli.commands cli.bad_input cli.pictures cli.x80_emulator cli.x80_backend
  cli.x80_teleop cli.outputs_safety checker.planted_faults PROPERTIES ENVIRONMENT "${lsan_env}" TIMEOUT 1200)
add_test(NAME layers.includes COMMAND ${FORMATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layers/test_check_layers.py ${CMAKE_SOURCE_DIR})
add_test(NAME style.clang_format COMMAND ${FORMATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/style/check_format.py ${CMAKE_SOURCE_DIR})
# .clang-tidy's checks over every source, as this build compiles it.
add_test(NAME style.clang_tidy
  COMMAND ${FORMATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/style/check_tidy.py ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} 2)
set_tests_properties(style.clang_tidy PROPERTIES TIMEOUT 1800)

# The replay player in headless Chromium (Debian's /usr/bin/chromium through
# playwright-core, installed into tests/browser/ by scripts/install-deps.sh):
# the canvas draws, the slider and play move the robots, no page errors.
add_executable(write_test_replay render/write_test_replay.cpp)
target_link_libraries(write_test_replay PRIVATE formation::render)
find_program(FORMATION_NODE node REQUIRED)
add_test(NAME browser.replay
  COMMAND ${FORMATION_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/test_replay.mjs
          $<TARGET_FILE:formation> ${CMAKE_SOURCE_DIR} $<TARGET_FILE:write_test_replay>)
set_tests_properties(browser.replay PROPERTIES ENVIRONMENT "${lsan_env}" TIMEOUT 600)
# formation sweep: rows, summary and plots; --jobs, resume after kill -9 and Ctrl-C, shards and merge, bad specs.
add_test(NAME cli.sweep
  COMMAND ${FORMATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sweep.py $<TARGET_FILE:formation> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.sweep PROPERTIES ENVIRONMENT "${lsan_env}" TIMEOUT 1200)

# The Python module (python/), with Python's unittest: from the build tree.
# In the sanitized build the interpreter is not instrumented, so the
# sanitizer's runtime is preloaded, and the interpreter's own leaks on exit
# (it frees nothing it need not) are not reported.
if(FORMATION_BUILD_PYTHON)
  set(python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
  if(FORMATION_SANITIZE)
    # libstdc++ too: the sanitizer finds the C++ runtime's __cxa_throw when
    # it starts, or the first exception thrown from the module aborts.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE asan_so OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                    OUTPUT_VARIABLE stdcxx_so OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(asan_runtime "${asan_so}:${stdcxx_so}")
    list(APPEND python_env "LD_PRELOAD=${asan_runtime}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  add_test(NAME python.module
    COMMAND ${FORMATION_PYTHON_INTERPRETER} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_formation.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.module PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 900)
endif()
# The installed package, the module in it and the example built on it; the
# interpreter that imports the module is given the same preload as above
# (by the test, so that cmake and the compiler are not).
set(install_env "${lsan_env}")
if(FORMATION_BUILD_PYTHON AND FORMATION_SANITIZE)
  list(APPEND install_env "FORMATION_TEST_PRELOAD=${asan_runtime}")
endif()
set_tests_properties(cli.install PROPERTIES ENVIRONMENT "${install_env}" TIMEOUT 1800)

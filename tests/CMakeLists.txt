find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per layer, from tests/<layer>/test_*.cpp.
foreach(layer geometry world robot sensing control sim scenario io render)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/test_*.cpp)
  if(srcs)
    add_executable(test_${layer} ${srcs})
    target_link_libraries(test_${layer} PRIVATE formation::${layer} GTest::gtest_main)
    target_include_directories(test_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(test_${layer} PRIVATE
      FORMATION_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    gtest_discover_tests(test_${layer} TEST_PREFIX ${layer}. DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  endif()
endforeach()

# End-to-end tests through the CLI, in Python (Debian's python3 has PyYAML
# for ../shared/tools/check_run.py).
if(EXISTS /usr/bin/python3)
  set(FORMATION_PYTHON /usr/bin/python3)
else()
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(FORMATION_PYTHON ${Python3_EXECUTABLE})
endif()
set(lsan_env "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
add_test(NAME golden.bundled_scenarios
  COMMAND ${FORMATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/golden/test_bundled.py $<TARGET_FILE:formation> ${CMAKE_SOURCE_DIR})
add_test(NAME cli.commands
  COMMAND ${FORMATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.py $<TARGET_FILE:formation> ${CMAKE_SOURCE_DIR})
set_tests_properties(golden.bundled_scenarios cli.commands PROPERTIES ENVIRONMENT "${lsan_env}" TIMEOUT 1200)
add_test(NAME layers.includes COMMAND ${FORMATION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py ${CMAKE_SOURCE_DIR})

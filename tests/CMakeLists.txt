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

find_package(GTest 1.12 REQUIRED)
include(GoogleTest)

set(SMC_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# Scheduling hints for the first `ctest -j` of a fresh build folder: CTest starts the tests it
# remembers as longest first (Testing/Temporary/CTestCostData.txt, which it rewrites after each
# run), and a clean build remembers none, so a long test drawn last ran alone at the end.
# ctest_costs.txt holds the tests of 1 s or more in either suite, the slower suite's seconds
# (docs/contributing.md: how to refresh it).
set(smc_ctest_costs ${PROJECT_BINARY_DIR}/Testing/Temporary/CTestCostData.txt)
if(NOT EXISTS ${smc_ctest_costs})
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/ctest_costs.txt ${smc_ctest_costs} COPYONLY)
endif()

# Eigen's eigen- and singular-value solvers and factorizations as independent references,
# compiled once for all tests (support/reference.h).
add_library(smc_test_reference STATIC support/reference.cc)
target_include_directories(smc_test_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smc_test_reference PUBLIC Eigen3::Eigen PRIVATE smc_warnings)
# They are Eigen's algorithms, not smc's: -O1 is fast enough for the tests' sizes (a third less
# compile time than -O3), and in a sanitizer build they are not instrumented, which would check
# Eigen rather than smc (half of this file's instrumented compile time).
target_compile_options(smc_test_reference PRIVATE $<$<CONFIG:Release>:-O1>)
if(SMC_SANITIZE)
  target_compile_options(smc_test_reference PRIVATE -fno-sanitize=all)
else()
  # Eigen's kernels from smc_base, as in the tests (framework/base/src/eigen_kernels.h); not in a
  # sanitizer build, where the references keep their own, uninstrumented.
  target_compile_options(smc_test_reference PRIVATE -include ${SMC_PCH_KERNELS})
  target_link_libraries(smc_test_reference PUBLIC smc::base)
endif()

# The test code itself need not be fast: -O1 in Release compiles it a quarter faster than the
# libraries' flags, and -O0 in the sanitizer (Debug) build a third faster than -O1; the
# libraries under test keep the build type's flags.
set(SMC_TEST_OPTIONS $<$<CONFIG:Release>:-O1> $<$<CONFIG:Debug>:-O0>)

# One precompiled header for every test executable (they share their compile options, which a
# precompiled header must match).
add_library(smc_test_pch STATIC support/pch.cc)
target_compile_options(smc_test_pch PRIVATE ${SMC_TEST_OPTIONS})
target_link_libraries(smc_test_pch PRIVATE Eigen3::Eigen GTest::gtest nlohmann_json::nlohmann_json
                      smc_warnings)
if(SMC_PCH)
  target_precompile_headers(smc_test_pch PRIVATE ${SMC_PCH_HEADERS} ${SMC_PCH_KERNELS} <gtest/gtest.h>
                            <gmock/gmock.h> <nlohmann/json.hpp>)
endif()

# smc_add_test(<name> SOURCES <src>... LIBS <lib>...)
# One GoogleTest executable; every TEST becomes a CTest test.
function(smc_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  # One translation unit per batch of test files: they instantiate the same Eigen and GoogleTest
  # templates, which a unity build compiles once per batch instead of once per file.
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 12)
  if(SMC_PCH)
    target_precompile_headers(${name} REUSE_FROM smc_test_pch)
  endif()
  target_compile_options(${name} PRIVATE ${SMC_TEST_OPTIONS})
  # smc::base: the Eigen kernels the precompiled header declares (framework/base/src/eigen_kernels.h).
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} smc::base smc_test_reference GTest::gtest
                        GTest::gtest_main nlohmann_json::nlohmann_json smc_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE SMC_TEST_DATA_DIR="${SMC_TEST_DATA_DIR}")
  if(SMC_SANITIZE)
    target_compile_definitions(${name} PRIVATE SMC_TEST_SANITIZED)  # support/sanitized.h
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300)
endfunction()

add_subdirectory(framework)
add_subdirectory(designers)
add_subdirectory(estimation)
add_subdirectory(plugins)
add_subdirectory(cli)
add_subdirectory(cluster)
add_subdirectory(simulation)
add_subdirectory(sdk)
add_subdirectory(fuzz)
add_subdirectory(components)
add_subdirectory(study)
add_subdirectory(output)
add_subdirectory(compose)
add_subdirectory(codegen)
add_subdirectory(report)
add_subdirectory(python)
add_subdirectory(siconos)
add_subdirectory(docs)

find_package(GTest 1.12 REQUIRED)
include(GoogleTest)

set(SMC_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# Eigen's eigen- and singular-value solvers as independent references, compiled once for all
# tests (support/reference.h).
add_library(smc_test_reference STATIC support/reference.cc)
target_include_directories(smc_test_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smc_test_reference PUBLIC Eigen3::Eigen PRIVATE smc_warnings)

# smc_add_test(<name> SOURCES <src>... LIBS <lib>...)
# One GoogleTest executable; every TEST becomes a CTest test.
function(smc_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} smc_test_reference GTest::gtest GTest::gtest_main
                        nlohmann_json::nlohmann_json smc_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE SMC_TEST_DATA_DIR="${SMC_TEST_DATA_DIR}")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300)
endfunction()

add_subdirectory(framework)
add_subdirectory(designers)
add_subdirectory(plugins)
add_subdirectory(cli)
add_subdirectory(simulation)
add_subdirectory(sdk)
add_subdirectory(fuzz)
add_subdirectory(components)
add_subdirectory(study)

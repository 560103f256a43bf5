cmake_minimum_required(VERSION 3.25)
project(mass_spring_damper LANGUAGES CXX)
find_package(smc 0.1 REQUIRED)
smc_add_plant_plugin(mass_spring_damper mass_spring_damper.cc)

# Optional: the plant's own GoogleTest test, with the consistency check smc installs.
option(MASS_SPRING_DAMPER_TESTS "Build the plant's tests" ON)
if(MASS_SPRING_DAMPER_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_executable(mass_spring_damper_test test/mass_spring_damper_test.cc)
  target_link_libraries(mass_spring_damper_test PRIVATE smc::plugins GTest::gtest_main)
  target_compile_definitions(mass_spring_damper_test PRIVATE
    PLUGIN_FILE="$<TARGET_FILE:mass_spring_damper>")
  add_dependencies(mass_spring_damper_test mass_spring_damper)
  include(GoogleTest)
  gtest_discover_tests(mass_spring_damper_test)
endif()

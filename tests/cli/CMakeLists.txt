smc_add_test(smc_cli_tests
  SOURCES
    design_command_test.cc
    plugins_command_test.cc
    simulate_command_test.cc
  LIBS Eigen3::Eigen)
add_dependencies(smc_cli_tests smc aircraft_longitudinal linear inverted_pendulum)
target_compile_definitions(smc_cli_tests PRIVATE
  SMC_EXE="$<TARGET_FILE:smc>"
  SMC_PROJECT_VERSION="${PROJECT_VERSION}"
  SMC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/plants/aircraft_longitudinal/examples")

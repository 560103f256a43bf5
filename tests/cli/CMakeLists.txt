smc_add_test(smc_cli_tests
  SOURCES
    design_command_test.cc
    hostile_input_test.cc
    plot_command_test.cc
    plugins_command_test.cc
    sdk_command_test.cc
    compare_command_test.cc
    montecarlo_command_test.cc
    simulate_command_test.cc
    trim_command_test.cc
    manual_test.cc
    tune_command_test.cc
  LIBS Eigen3::Eigen)
add_dependencies(smc_cli_tests smc aircraft_longitudinal linear inverted_pendulum maglev flexible_joint
  smc_fixture_good_plant smc_fixture_hostile_names smc_fixture_truncated smc_fixture_aborting_initializer smc_fixture_throwing_derivatives smc_fixture_inconsistent_model)
target_compile_definitions(smc_cli_tests PRIVATE
  SMC_EXE="$<TARGET_FILE:smc>"
  SMC_PROJECT_VERSION="${PROJECT_VERSION}"
  SMC_FIXTURE_PLUGIN_DIR="${PROJECT_BINARY_DIR}/tests/plugins/fixtures"
  SMC_CRASHING_PLUGIN_DIR="${PROJECT_BINARY_DIR}/tests/plugins/crashing"
  SMC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/plants/aircraft_longitudinal/examples"
  SMC_PLANTS_DIR="${PROJECT_SOURCE_DIR}/plants"
  SMC_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")

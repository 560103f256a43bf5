# Every *_test.cc here is part of the CLI tests: a new command adds its test file and nothing
# else.
file(GLOB SMC_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
smc_add_test(smc_cli_tests
  SOURCES ${SMC_CLI_TESTS}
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

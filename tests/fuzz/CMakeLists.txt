# Seeded, time-bounded mutation fuzzing of the configuration path (see config_fuzz_test.cc).
smc_add_test(smc_fuzz_tests
  SOURCES config_fuzz_test.cc
  LIBS smc::report)
add_dependencies(smc_fuzz_tests aircraft_longitudinal linear inverted_pendulum)
target_compile_definitions(smc_fuzz_tests PRIVATE
  SMC_REAL_PLUGIN_DIR="${SMC_PLUGIN_OUTPUT_DIR}"
  SMC_PROJECT_DIR="${PROJECT_SOURCE_DIR}")

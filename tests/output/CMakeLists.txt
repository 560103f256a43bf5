# Every *_test.cc here tests one source file of framework/output (its header's contract): a new
# source adds its test file beside the others and nothing else.
file(GLOB SMC_OUTPUT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
smc_add_test(smc_output_tests
  SOURCES ${SMC_OUTPUT_TESTS}
  LIBS smc::report)
add_dependencies(smc_output_tests aircraft_longitudinal linear maglev flexible_joint)
target_compile_definitions(smc_output_tests PRIVATE
  SMC_REAL_PLUGIN_DIR="${SMC_PLUGIN_OUTPUT_DIR}"
  SMC_PROJECT_DIR="${PROJECT_SOURCE_DIR}")

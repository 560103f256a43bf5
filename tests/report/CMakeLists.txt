# Every *_test.cc here tests one source file of framework/report (its header's contract): a new
# source adds its test file beside the others and nothing else.
file(GLOB SMC_REPORT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
smc_add_test(smc_report_tests
  SOURCES ${SMC_REPORT_TESTS}
  LIBS smc::report)
add_dependencies(smc_report_tests aircraft_longitudinal linear maglev flexible_joint)
target_compile_definitions(smc_report_tests PRIVATE
  SMC_REAL_PLUGIN_DIR="${SMC_PLUGIN_OUTPUT_DIR}"
  SMC_PROJECT_DIR="${PROJECT_SOURCE_DIR}")

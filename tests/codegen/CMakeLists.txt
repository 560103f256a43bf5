# The code generator (framework/codegen) and its route through compose: the generated C as
# compilers, analyzers, an embedded target and an emulated ARM see it, and flown back to back
# against the library controller on every reproduction case and every law and smoothing.
file(GLOB SMC_CODEGEN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
smc_add_test(smc_codegen_tests
  SOURCES ${SMC_CODEGEN_TESTS}
  LIBS smc::report smc::paper)
add_dependencies(smc_codegen_tests aircraft_longitudinal linear maglev flexible_joint)
target_compile_definitions(smc_codegen_tests PRIVATE
  SMC_REAL_PLUGIN_DIR="${SMC_PLUGIN_OUTPUT_DIR}"
  SMC_PLANTS_DIR="${PROJECT_SOURCE_DIR}/plants")

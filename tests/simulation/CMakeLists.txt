# Closed-loop tests on the real plant plugins, through the configuration layer.
smc_add_test(smc_simulation_tests
  SOURCES
    aircraft_cases_test.cc
    chatter_metrics_test.cc
    composition_test.cc
    figures_test.cc
    gnuplot_test.cc
    offset_hint_test.cc
    operating_point_test.cc
    pendulum_test.cc
    perturbation_test.cc
    trim_report_test.cc
    verdict_test.cc
  LIBS smc::report)
add_dependencies(smc_simulation_tests aircraft_longitudinal linear inverted_pendulum maglev
  flexible_joint)
target_compile_definitions(smc_simulation_tests PRIVATE
  SMC_REAL_PLUGIN_DIR="${SMC_PLUGIN_OUTPUT_DIR}"
  SMC_PROJECT_DIR="${PROJECT_SOURCE_DIR}")

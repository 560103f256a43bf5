# The study API on the real aircraft plugin, against the configuration route.
smc_add_test(smc_study_tests SOURCES compare_test.cc integral_action_test.cc integral_sliding_test.cc config_edit_test.cc distributed_test.cc config_messages_test.cc toml_edit_test.cc montecarlo_test.cc study_test.cc metric_paths_test.cc optimize_test.cc tune_test.cc tune_checks_test.cc tune_noise_test.cc sampling_test.cc schedule_test.cc score_codec_test.cc special_functions_test.cc statistics_test.cc truth_test.cc trim_config_test.cc tuned_toml_test.cc LIBS smc::report)
add_dependencies(smc_study_tests aircraft_longitudinal linear maglev flexible_joint)
target_compile_definitions(smc_study_tests PRIVATE
  SMC_REAL_PLUGIN_DIR="${SMC_PLUGIN_OUTPUT_DIR}"
  SMC_PROJECT_DIR="${PROJECT_SOURCE_DIR}")

# Floor 4, compose: TOML configurations into study problems, and every output (reports,
# summaries, trajectories, figures).
add_library(smc_compose STATIC
  src/atomic_write.cc
  src/batch.cc
  src/compare_config.cc
  src/compare_files.cc
  src/compare_report.cc
  src/compare_run.cc
  src/component_config.cc
  src/components_report.cc
  src/config.cc
  src/config_edit.cc
  src/config_locations.cc
  src/config_flights.cc
  src/design_config.cc
  src/design_fingerprint.cc
  src/operating_config.cc
  src/offset_hint.cc
  src/operating_report.cc
  src/design_report.cc
  src/figure_scripts.cc
  src/gnuplot.cc
  src/json_values.cc
  src/montecarlo_config.cc
  src/montecarlo_files.cc
  src/montecarlo_report.cc
  src/montecarlo_run.cc
  src/new_plant.cc
  src/output_dir.cc
  src/palette.cc
  src/plot_data.cc
  src/plots.cc
  src/plugins_report.cc
  src/plugin_card.cc
  src/progress.cc
  src/run_files.cc
  src/run_plot.cc
  src/run_options.cc
  src/run_report.cc
  src/simulate_config.cc
  src/toml_edit.cc
  src/toml_text.cc
  src/truth_config.cc
  src/value_text.cc
  src/tune_checks.cc
  src/tune_config.cc
  src/tune_files.cc
  src/tune_pareto.cc
  src/tune_report.cc
  src/tune_run.cc
  src/tune_scenarios.cc
  src/tuned_toml.cc
  src/tune_worst.cc)
add_library(smc::compose ALIAS smc_compose)
smc_precompile(smc_compose <nlohmann/json.hpp> <toml++/toml.h>)
smc_unity(smc_compose 8)
target_include_directories(smc_compose PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(smc_compose PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(smc_compose
  PUBLIC smc::study smc::core smc::designers smc::plugins tomlplusplus::tomlplusplus
         nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:smc_warnings>)

# The embedded default configuration is the shipped example 2, compiled in.
set(SMC_DEFAULT_CONFIG_FILE ${PROJECT_SOURCE_DIR}/plants/aircraft_longitudinal/examples/example2.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SMC_DEFAULT_CONFIG_FILE})
file(READ ${SMC_DEFAULT_CONFIG_FILE} SMC_DEFAULT_CONFIG)
configure_file(default_config.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/compose/default_config.h
               @ONLY)
target_include_directories(smc_compose PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# The plant-plugin template, compiled in for `smc new-plant`.
set(SMC_TEMPLATE_DIR ${PROJECT_SOURCE_DIR}/plugins/template)
set(SMC_TEMPLATE_ENTRIES "")
foreach(file CMakeLists.txt mass_spring_damper.cc test/mass_spring_damper_test.cc example.toml study.toml
             README.md)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SMC_TEMPLATE_DIR}/${file})
  file(READ ${SMC_TEMPLATE_DIR}/${file} text)
  string(APPEND SMC_TEMPLATE_ENTRIES "    {\"${file}\", R\"smc_tpl(${text})smc_tpl\"},\n")
endforeach()
configure_file(plant_template.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/compose/plant_template.h
               @ONLY)

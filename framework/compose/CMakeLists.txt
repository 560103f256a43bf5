# The only room that knows every other: configuration -> objects.
add_library(smc_compose STATIC
  atomic_write.cc
  component_config.cc
  components_report.cc
  config.cc
  design_config.cc
  gnuplot.cc
  new_plant.cc
  simulate_config.cc
  plots.cc
  report.cc
  reproduce.cc
  run_options.cc
  run_output.cc)
add_library(smc::compose ALIAS smc_compose)
smc_precompile(smc_compose)
target_include_directories(smc_compose PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(smc_compose
  PUBLIC smc::study smc::framework smc::designers smc::plugins tomlplusplus::tomlplusplus
         nlohmann_json::nlohmann_json
  PRIVATE smc_warnings)

# The embedded default configuration is the shipped example 2, compiled in.
set(SMC_DEFAULT_CONFIG_FILE ${PROJECT_SOURCE_DIR}/plants/aircraft_longitudinal/examples/example2.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SMC_DEFAULT_CONFIG_FILE})
file(READ ${SMC_DEFAULT_CONFIG_FILE} SMC_DEFAULT_CONFIG)
configure_file(default_config.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/compose/default_config.h
               @ONLY)
target_include_directories(smc_compose PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# Every shipped aircraft example, compiled in for `smc reproduce` (no files needed at run time).
file(GLOB SMC_PAPER_EXAMPLES ${PROJECT_SOURCE_DIR}/plants/aircraft_longitudinal/examples/*.toml)
list(SORT SMC_PAPER_EXAMPLES)
set(SMC_EXAMPLE_ENTRIES "")
foreach(example ${SMC_PAPER_EXAMPLES})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${example})
  get_filename_component(stem ${example} NAME_WE)
  file(READ ${example} text)
  string(APPEND SMC_EXAMPLE_ENTRIES "    {\"${stem}\", R\"smc(${text})smc\"},\n")
endforeach()
configure_file(paper_examples.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/compose/paper_examples.h
               @ONLY)

# The plant-plugin template, compiled in for `smc new-plant`.
set(SMC_TEMPLATE_DIR ${PROJECT_SOURCE_DIR}/plugins/template)
set(SMC_TEMPLATE_ENTRIES "")
foreach(file CMakeLists.txt mass_spring_damper.cc test/mass_spring_damper_test.cc example.toml
             README.md)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SMC_TEMPLATE_DIR}/${file})
  file(READ ${SMC_TEMPLATE_DIR}/${file} text)
  string(APPEND SMC_TEMPLATE_ENTRIES "    {\"${file}\", R\"smc_tpl(${text})smc_tpl\"},\n")
endforeach()
configure_file(plant_template.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/compose/plant_template.h
               @ONLY)

# Floor 6, report: what each command writes of what it found, on the jobs that compose prepares:
# the console reports, summary.json, the tables of a tuning, a comparison and a Monte Carlo run,
# their figures and output folders, the cards of plugins and components, a new plant's files.
file(GLOB SMC_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(smc_report STATIC ${SMC_REPORT_SOURCES})
add_library(smc::report ALIAS smc_report)
smc_precompile(smc_report CONFIG)
smc_unity(smc_report 8)
target_include_directories(smc_report PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(smc_report PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(smc_report
  PUBLIC smc::compose smc::output
  PRIVATE $<BUILD_INTERFACE:smc_warnings>)

# The plant-plugin template, compiled in for `smc new-plant`.
set(SMC_TEMPLATE_DIR ${PROJECT_SOURCE_DIR}/plugins/template)
set(SMC_TEMPLATE_ENTRIES "")
foreach(file CMakeLists.txt mass_spring_damper.cc test/mass_spring_damper_test.cc example.toml study.toml
             README.md)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SMC_TEMPLATE_DIR}/${file})
  file(READ ${SMC_TEMPLATE_DIR}/${file} text)
  string(APPEND SMC_TEMPLATE_ENTRIES "    {\"${file}\", R\"smc_tpl(${text})smc_tpl\"},\n")
endforeach()
configure_file(plant_template.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/report/plant_template.h
               @ONLY)
target_include_directories(smc_report PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

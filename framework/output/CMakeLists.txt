# Floor 4, output: how smc writes what it found, whatever the study: files written atomically,
# output folders, JSON values, gnuplot figures, the palette, progress lines.
file(GLOB SMC_OUTPUT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(smc_output STATIC ${SMC_OUTPUT_SOURCES})
add_library(smc::output ALIAS smc_output)
smc_precompile(smc_output CONFIG)
smc_unity(smc_output 8)
target_include_directories(smc_output PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(smc_output PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(smc_output
  PUBLIC smc::study smc::core tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:smc_warnings>)

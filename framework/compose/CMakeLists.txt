# The only room that knows every other: configuration -> objects.
add_library(smc_compose STATIC
  config.cc
  design_config.cc
  registry.cc
  report.cc)
add_library(smc::compose ALIAS smc_compose)
target_include_directories(smc_compose PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(smc_compose
  PUBLIC smc::framework smc::designers smc::plugins tomlplusplus::tomlplusplus
         nlohmann_json::nlohmann_json
  PRIVATE smc_warnings)

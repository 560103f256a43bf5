# Floor 5, compose: TOML configurations into study problems and prepared jobs.
file(GLOB SMC_COMPOSE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(smc_compose STATIC ${SMC_COMPOSE_SOURCES})
add_library(smc::compose ALIAS smc_compose)
smc_precompile(smc_compose CONFIG)
smc_unity(smc_compose 8)
target_include_directories(smc_compose PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(smc_compose PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(smc_compose
  PUBLIC smc::output smc::study smc::core smc::codegen smc::designers smc::plugins tomlplusplus::tomlplusplus
         nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:smc_warnings>)

# The embedded default configuration is the shipped example 2, compiled in.
set(SMC_DEFAULT_CONFIG_FILE ${PROJECT_SOURCE_DIR}/plants/aircraft_longitudinal/examples/example2.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SMC_DEFAULT_CONFIG_FILE})
file(READ ${SMC_DEFAULT_CONFIG_FILE} SMC_DEFAULT_CONFIG)
configure_file(default_config.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/compose/default_config.h
               @ONLY)
target_include_directories(smc_compose PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

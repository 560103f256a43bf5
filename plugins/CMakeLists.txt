# The SDK a plant author sees: plant.h (via smc::plant) and plugin_api.h.
add_library(smc_plugin_api INTERFACE)
add_library(smc::plugin_api ALIAS smc_plugin_api)
target_include_directories(smc_plugin_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(smc_plugin_api INTERFACE smc::plant Boost::headers)

# One precompiled header (Eigen, the plugin API) for the in-tree plant plugins and test
# fixtures, built with their flags (smc_add_plant_plugin reuses it when it exists).
if(SMC_PCH)
  add_library(smc_plugin_pch STATIC src/plugin_pch.cc)
  target_link_libraries(smc_plugin_pch PRIVATE smc::plugin_api smc_warnings)
  set_target_properties(smc_plugin_pch PROPERTIES
    POSITION_INDEPENDENT_CODE ON
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_precompile_headers(smc_plugin_pch PRIVATE ${SMC_PCH_HEADERS} <smc/plugin_api.h>)
endif()

# The loader (host side).
add_library(smc_plugins STATIC src/elf_check.cc src/isolated.cc src/plugin_listing.cc src/plugin_loader.cc src/plugin_search_path.cc src/shared_load.cc
            src/plant_check.cc src/plant_setup.cc src/process_plants.cc)
add_library(smc::plugins ALIAS smc_plugins)
smc_precompile(smc_plugins)
smc_unity(smc_plugins 10)
target_link_libraries(smc_plugins PUBLIC smc::plugin_api PRIVATE Boost::filesystem ${CMAKE_DL_LIBS} $<BUILD_INTERFACE:smc_warnings>)
target_compile_definitions(smc_plugins PRIVATE
  SMC_INSTALLED_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${SMC_INSTALL_PLUGIN_DIR}")
set_target_properties(smc_plugins PROPERTIES POSITION_INDEPENDENT_CODE ON)

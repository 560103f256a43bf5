# smc_add_plant_plugin(<name> <source>...)
# Builds a plant plugin: a MODULE library named <name>.so (the plant's name) with hidden
# visibility, C++20, and the plugin API (which carries the ABI record) linked in.
function(smc_add_plant_plugin name)
  if(NOT ARGN)
    message(FATAL_ERROR "smc_add_plant_plugin(${name}) needs at least one source file")
  endif()
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE smc::plugin_api)
  if(TARGET smc_warnings)
    target_link_libraries(${name} PRIVATE smc_warnings)
  endif()
  set_target_properties(${name} PROPERTIES
    PREFIX ""
    CXX_STANDARD 20
    CXX_STANDARD_REQUIRED ON
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(TARGET smc_plugin_pch)  # In smc's own tree only.
    target_precompile_headers(${name} REUSE_FROM smc_plugin_pch)
  endif()
  if(DEFINED SMC_PLUGIN_OUTPUT_DIR)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SMC_PLUGIN_OUTPUT_DIR})
  endif()
endfunction()

# One folder per designer; each defines smc::designer::<folder>_component().
add_library(smc_designers STATIC)
smc_component_family(smc_designers NAMESPACE designer TYPE DesignerComponent
  ACCESSOR surface_designers HEADER smc/designers/designers.h
  GLOB ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cc NAME_FROM_DIRECTORY)
# What the designers share lives beside their folders, outside the glob above (a .cc in a folder
# would be taken for a designer).
target_sources(smc_designers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/sliding_poles.cc
                                     ${CMAKE_CURRENT_SOURCE_DIR}/output_feedback_surface.cc
                                     ${CMAKE_CURRENT_SOURCE_DIR}/output_feedback_poles.cc)
add_library(smc::designers ALIAS smc_designers)
smc_precompile(smc_designers)
target_include_directories(smc_designers PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(smc_designers PUBLIC smc::core PRIVATE $<BUILD_INTERFACE:smc_warnings>)
set_target_properties(smc_designers PROPERTIES POSITION_INDEPENDENT_CODE ON)

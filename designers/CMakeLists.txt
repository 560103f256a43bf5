add_library(smc_designers STATIC
  lqr/lqr_designer.cc
  pole_placement/pole_placement_designer.cc)
add_library(smc::designers ALIAS smc_designers)
target_include_directories(smc_designers PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(smc_designers PUBLIC smc::framework PRIVATE $<BUILD_INTERFACE:smc_warnings>)
set_target_properties(smc_designers PROPERTIES POSITION_INDEPENDENT_CODE ON)

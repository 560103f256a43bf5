# Floor 2, the core: plants, the design chain, the component families, the simulator and its
# metrics.

# The plant runtime every plugin links against (shared, so host and plugins agree on one Plant
# vtable and typeinfo).
add_library(smc_plant SHARED
  src/linear_model.cc
  src/linearize.cc
  src/parameters.cc
  src/plant.cc)
add_library(smc::plant ALIAS smc_plant)
smc_precompile(smc_plant)
target_include_directories(smc_plant PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(smc_plant PUBLIC smc::base Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:smc_warnings>)
set_target_properties(smc_plant PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)

add_library(smc_core STATIC
  src/code_model.cc
  src/component.cc
  src/design.cc
  src/integral_action.cc
  src/gain_schedule.cc
  src/operating_model.cc
  src/feedforward.cc
  src/law_design.cc
  src/reaching_law.cc
  src/surface_designer.cc
  src/terminal_surface.cc
  src/uncertainty.cc
  src/trim.cc
  src/trim_path.cc
  src/trim_solve.cc
  src/unit_vector_law.cc
  # Closed-loop simulation: controllers, the simulator and its metrics.
  src/sim/controller.cc
  src/sim/sliding_mode_controller.cc
  src/sim/integral_action_controller.cc
  src/sim/integral_sliding_controller.cc
  src/sim/terminal_controller.cc
  src/sim/sampled_controller.cc
  src/sim/metric_paths.cc
  src/sim/metric_unit.cc
  src/sim/metrics.cc
  src/sim/power_spectrum.cc
  src/sim/chatter_window.cc
  src/sim/simulation.cc
  src/sim/simulation_finish.cc
  src/sim/perturbation.cc
  src/sim/measurement.cc
  src/sim/simulation_options.cc
  # The verdict on a run: settled, and the user's requirements.
  src/verdict/verdict.cc
  src/verdict/settling.cc
  src/verdict/unmodelled_term.cc
  # Bitwise encoding of results and verdicts, to send them between processes.
  src/result_codec.cc)
add_library(smc::core ALIAS smc_core)
smc_precompile(smc_core)
smc_unity(smc_core 12)
# The component families: one file per member, each listed by a generated registry.
smc_component_family(smc_core NAMESPACE reaching_law TYPE ReachingLawComponent
  ACCESSOR reaching_laws HEADER smc/core/reaching_law.h
  GLOB ${CMAKE_CURRENT_SOURCE_DIR}/src/laws/*.cc)
smc_component_family(smc_core NAMESPACE smoothing TYPE SmoothingComponent
  ACCESSOR smoothings HEADER smc/core/smoothing.h
  GLOB ${CMAKE_CURRENT_SOURCE_DIR}/src/smoothings/*.cc)
smc_component_family(smc_core NAMESPACE reference TYPE ReferenceComponent
  ACCESSOR references HEADER smc/core/reference.h
  GLOB ${CMAKE_CURRENT_SOURCE_DIR}/src/references/*.cc)
smc_component_family(smc_core NAMESPACE integrator TYPE IntegratorComponent
  ACCESSOR integrators HEADER smc/core/integrator.h
  GLOB ${CMAKE_CURRENT_SOURCE_DIR}/src/integrators/*.cc)
# Each member names itself kName in its own file: members are compiled one by one.
file(GLOB SMC_MEMBER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/laws/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/src/smoothings/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/src/references/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/src/integrators/*.cc)
set_source_files_properties(${SMC_MEMBER_SOURCES} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# The controllers and the laws stay out of the unity batches (each law names itself kName).
file(GLOB SMC_LAW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/laws/*.cc)
set_source_files_properties(src/sim/controller.cc src/sim/sliding_mode_controller.cc
                            ${SMC_LAW_SOURCES} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(smc_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(smc_core PUBLIC smc::linalg smc::plant
                      PRIVATE Boost::boost $<BUILD_INTERFACE:smc_warnings>)
set_target_properties(smc_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Fixture plugins: deliberately broken (and one good) plants, built next to the tests so that they
# never land in the real plugin folder ${SMC_PLUGIN_OUTPUT_DIR}.
set(SMC_FIXTURE_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
set(SMC_SHADOW_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/shadow)

set(smc_fixture_plugins
  bad_abi_version
  bad_eigen
  bad_param_spec
  duplicate_names
  good_plant
  hostile_names
  inconsistent_model
  missing_symbol
  nan_derivatives
  nan_model
  no_factory
  no_states
  stateful_derivatives
  throwing_derivatives
  throwing_factory
  wrong_dims
  wrong_name
  wrong_rk4_step)

set(smc_fixture_targets)
foreach(fixture IN LISTS smc_fixture_plugins)
  smc_add_plant_plugin(smc_fixture_${fixture} fixtures/${fixture}.cc)
  set_target_properties(smc_fixture_${fixture} PROPERTIES
    OUTPUT_NAME ${fixture}
    LIBRARY_OUTPUT_DIRECTORY ${SMC_FIXTURE_PLUGIN_DIR})
  list(APPEND smc_fixture_targets smc_fixture_${fixture})
endforeach()

# The first 3000 bytes of a good library: dlopen() of it dies of SIGBUS without the ELF check.
add_custom_command(OUTPUT ${SMC_FIXTURE_PLUGIN_DIR}/truncated.so
  COMMAND sh -c "head -c 3000 \"$1\" > \"$2\"" sh $<TARGET_FILE:smc_fixture_good_plant>
          ${SMC_FIXTURE_PLUGIN_DIR}/truncated.so
  DEPENDS smc_fixture_good_plant VERBATIM)
add_custom_target(smc_fixture_truncated DEPENDS ${SMC_FIXTURE_PLUGIN_DIR}/truncated.so)
list(APPEND smc_fixture_targets smc_fixture_truncated)

# A library that aborts while it is loaded, in its own folder: only the isolated listing and
# check may touch it.
set(SMC_CRASHING_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/crashing)
smc_add_plant_plugin(smc_fixture_aborting_initializer fixtures/aborting_initializer.cc)
set_target_properties(smc_fixture_aborting_initializer PROPERTIES
  OUTPUT_NAME aborting_initializer
  LIBRARY_OUTPUT_DIRECTORY ${SMC_CRASHING_PLUGIN_DIR})
list(APPEND smc_fixture_targets smc_fixture_aborting_initializer)

# A plant named "linear" in its own folder, to test that SMC_PLUGIN_PATH comes first.
smc_add_plant_plugin(smc_fixture_shadow_linear fixtures/shadow_linear.cc)
set_target_properties(smc_fixture_shadow_linear PROPERTIES
  OUTPUT_NAME linear
  LIBRARY_OUTPUT_DIRECTORY ${SMC_SHADOW_PLUGIN_DIR})
list(APPEND smc_fixture_targets smc_fixture_shadow_linear)

smc_add_test(smc_plugin_tests
  SOURCES
    elf_check_test.cc
    isolated_test.cc
    plugin_loader_test.cc
    aircraft_longitudinal_test.cc
    linear_test.cc
    inverted_pendulum_test.cc
    maglev_test.cc
    plant_check_test.cc
  LIBS smc::plugins ${CMAKE_DL_LIBS})
add_dependencies(smc_plugin_tests ${smc_fixture_targets} aircraft_longitudinal linear
  inverted_pendulum maglev flexible_joint)
target_compile_definitions(smc_plugin_tests PRIVATE
  SMC_FIXTURE_PLUGIN_DIR="${SMC_FIXTURE_PLUGIN_DIR}"
  SMC_SHADOW_PLUGIN_DIR="${SMC_SHADOW_PLUGIN_DIR}"
  SMC_CRASHING_PLUGIN_DIR="${SMC_CRASHING_PLUGIN_DIR}"
  SMC_REAL_PLUGIN_DIR="${SMC_PLUGIN_OUTPUT_DIR}")

smc_add_test(smc_linalg_tests
  SOURCES
    linalg/balance_test.cc
    linalg/c2d_test.cc
    linalg/care_carex_test.cc
    linalg/care_test.cc
    linalg/ctrb_test.cc
    linalg/dare_test.cc
    linalg/expm_test.cc
    linalg/factor_test.cc
    linalg/lyap_test.cc
    linalg/pinv_test.cc
    linalg/place_test.cc
    linalg/real_schur_test.cc
    linalg/regular_form_test.cc
    linalg/schur_reorder_test.cc
    linalg/schur_test.cc
    linalg/svd_test.cc
  LIBS smc::linalg)
# factor_test.cc tests linalg's internal factorizations (framework/linalg/src/factor.h).
target_include_directories(smc_linalg_tests PRIVATE ${PROJECT_SOURCE_DIR}/framework/linalg/src)

smc_add_test(smc_framework_tests
  SOURCES
    aircraft_reference_test.cc
    bytes_test.cc
    error_fields_test.cc
    runner_test.cc
    feedforward_test.cc
    linearize_test.cc
    parameters_test.cc
    result_codec_test.cc
    surface_designer_test.cc
    switching_peak_test.cc
    trim_test.cc
    uncertainty_test.cc
    unit_vector_law_test.cc
    sim/band_crossings_test.cc
    sim/chatter_spectrum_test.cc
    sim/gain_schedule_test.cc
    sim/metric_unit_test.cc
    sim/sampled_law_test.cc
    sim/siconos_match_test.cc
    sim/simulation_test.cc
  LIBS smc::core smc::designers)
# siconos_match_test.cc reads Siconos' trajectories from tests/siconos (its generator and the
# study live there, next to the data).
target_compile_definitions(smc_framework_tests PRIVATE
  SMC_SICONOS_REFERENCE="${PROJECT_SOURCE_DIR}/tests/siconos/siconos_reference.json")

# Its own executable: it replaces the global operator new/delete (and interposes malloc).
smc_add_test(smc_simulation_allocation_tests
  SOURCES simulation_allocation_test.cc
  LIBS smc::core smc::estimation)

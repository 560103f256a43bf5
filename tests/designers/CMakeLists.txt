smc_add_test(smc_designer_tests
  SOURCES
    lqr_designer_test.cc
    pole_placement_designer_test.cc
  LIBS smc::designers)

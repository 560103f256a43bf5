# One executable for the component families; every *_test.cc below this folder is part of it,
# so a new reaching law, smoothing or designer adds its test file and nothing else.
file(GLOB_RECURSE SMC_COMPONENT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
smc_add_test(smc_component_tests SOURCES ${SMC_COMPONENT_TESTS} LIBS smc::study)

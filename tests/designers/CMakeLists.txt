# Every *_test.cc here is part of the designer tests: a new designer adds its test file and
# nothing else.
file(GLOB SMC_DESIGNER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
smc_add_test(smc_designer_tests SOURCES ${SMC_DESIGNER_TESTS} LIBS smc::designers)

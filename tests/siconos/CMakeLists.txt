# Siconos' reference of the implicit laws' test (tests/framework/sim/siconos_match_test.cc).
# Debian's python3-siconos is a module of the system interpreter, hence /usr/bin/python3.
find_program(SMC_SICONOS_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SMC_SICONOS_PYTHON)
  message(STATUS "smc: the Siconos reference is not checked (needs /usr/bin/python3)")
  return()
endif()
# siconos_reference.json is what siconos_reference.py writes with the installed Siconos; skipped
# (exit 77) without python3-siconos, which scripts/setup.sh installs.
add_test(NAME Siconos.ReferenceIsWhatSiconosWrites
         COMMAND ${SMC_SICONOS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_reference.py)
set_tests_properties(Siconos.ReferenceIsWhatSiconosWrites PROPERTIES SKIP_RETURN_CODE 77
                     TIMEOUT 120)
# The study's independent NumPy/SciPy version of Siconos' laws agrees with the reference.
execute_process(COMMAND ${SMC_SICONOS_PYTHON} -c "import numpy, scipy.linalg"
                RESULT_VARIABLE smc_no_scipy OUTPUT_QUIET ERROR_QUIET)
if(NOT smc_no_scipy)
  add_test(NAME Siconos.NumpyLawsReproduceTheReference
           COMMAND ${SMC_SICONOS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/implicit_law_numpy.py)
  set_tests_properties(Siconos.NumpyLawsReproduceTheReference PROPERTIES TIMEOUT 120)
endif()

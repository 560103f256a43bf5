# The Python suite (pytest), when the module is built and pytest is installed: one CTest test
# per file, with the build tree's package on PYTHONPATH. The plugin template is built as a
# plugin here, for the Python plant to fly against.
if(NOT TARGET smc_python)
  return()
endif()
execute_process(COMMAND ${SMC_PYTHON_EXECUTABLE} -c "import pytest" RESULT_VARIABLE smc_no_pytest
                OUTPUT_QUIET ERROR_QUIET)
if(smc_no_pytest)
  message(STATUS "smc: Python tests not run (needs python3-pytest; scripts/setup.sh installs it)")
  return()
endif()

set(SMC_TEMPLATE_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins)
smc_add_plant_plugin(smc_python_test_template ${PROJECT_SOURCE_DIR}/plugins/template/mass_spring_damper.cc)
set_target_properties(smc_python_test_template PROPERTIES
  OUTPUT_NAME mass_spring_damper LIBRARY_OUTPUT_DIRECTORY ${SMC_TEMPLATE_PLUGIN_DIR})

set(smc_python_env
  PYTHONPATH=${PROJECT_BINARY_DIR}/python
  SMC_BIN=$<TARGET_FILE:smc>
  SMC_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  SMC_TEMPLATE_PLUGIN_DIR=${SMC_TEMPLATE_PLUGIN_DIR}
  SMC_PLUGIN_PATH=
  PYTHONDONTWRITEBYTECODE=1)
if(SMC_PYTHON_SANITIZER_RUNTIME)
  # The instrumented module in the uninstrumented interpreter: the runtime preloaded, CPython's
  # own allocations at exit not reported as leaks. SMC_SANITIZER_PRELOAD tells the suite to drop
  # the preload for the smc tool it starts, which carries its own runtime.
  list(APPEND smc_python_env
       LD_PRELOAD=${SMC_PYTHON_SANITIZER_RUNTIME}
       SMC_SANITIZER_PRELOAD=1
       ASAN_OPTIONS=detect_leaks=0:abort_on_error=1
       UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1)
endif()
file(GLOB smc_python_tests ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file ${smc_python_tests})
  get_filename_component(stem ${file} NAME_WE)
  add_test(NAME Python.${stem}
           COMMAND ${SMC_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(Python.${stem} PROPERTIES ENVIRONMENT "${smc_python_env}" TIMEOUT 600)
endforeach()

# The example of docs/python.md, run as a user runs it (the figure only with matplotlib). Its last
# line, printed only once everything before has succeeded, is the pass condition.
# Under the sanitizers, where a flight costs 15 times more, the tuning gets a smaller budget.
set(smc_example_budget)
if(SMC_PYTHON_SANITIZER_RUNTIME)
  set(smc_example_budget --budget 12)
endif()
add_test(NAME Python.PaperExample2
         COMMAND ${SMC_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/paper_example2.py
                 -o ${CMAKE_CURRENT_BINARY_DIR}/paper_example2.png --quick ${smc_example_budget})
set_tests_properties(Python.PaperExample2 PROPERTIES ENVIRONMENT "${smc_python_env}"
                     PASS_REGULAR_EXPRESSION "figure written to|: no figure" TIMEOUT 600)

# The install test: cmake --install into a fresh prefix, then `import smc` from a clean
# interpreter with only that prefix's site-packages on PYTHONPATH.
add_test(NAME Python.InstallAndImportFromAPrefix
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR}
                 ${SMC_PYTHON_EXECUTABLE} ${SMC_PYTHON_INSTALL_DIR}
                 "${SMC_PYTHON_SANITIZER_RUNTIME}")
set_tests_properties(Python.InstallAndImportFromAPrefix PROPERTIES TIMEOUT 600)

# `pip install .` into a fresh virtual environment (pyproject.toml, scripts/wheel_backend.py),
# packing this build folder's module and plugins (nothing is built again), then `import smc`
# from it outside the trees: design and fly the default aircraft case. Not in the sanitizer
# pass (the wheel would carry an instrumented module).
if(NOT SMC_PYTHON_SANITIZER_RUNTIME)
  execute_process(COMMAND ${SMC_PYTHON_EXECUTABLE} -c "import venv, ensurepip"
                  RESULT_VARIABLE smc_no_venv OUTPUT_QUIET ERROR_QUIET)
  execute_process(COMMAND ${SMC_PYTHON_EXECUTABLE} -m pip --version
                  RESULT_VARIABLE smc_no_pip OUTPUT_QUIET ERROR_QUIET)
  if(smc_no_venv OR smc_no_pip)
    message(STATUS "smc: pip install test not run (needs python3-venv and python3-pip; "
                   "scripts/setup.sh installs them)")
  else()
    add_test(NAME Python.PipInstallIntoAVenv
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pip_install_test.sh ${PROJECT_SOURCE_DIR}
                     ${PROJECT_BINARY_DIR} ${SMC_PYTHON_EXECUTABLE})
    set_tests_properties(Python.PipInstallIntoAVenv PROPERTIES TIMEOUT 600 COST 400)
  endif()
endif()

# The notebooks of examples/python, executed with nbclient: a failing cell fails the test. Not in
# the sanitizer pass (the kernel is a second interpreter behind ZeroMQ; the API they call runs
# there in the pytest files above).
execute_process(COMMAND ${SMC_PYTHON_EXECUTABLE} -c "import nbclient, nbformat, ipykernel, matplotlib"
                RESULT_VARIABLE smc_no_nbclient OUTPUT_QUIET ERROR_QUIET)
if(smc_no_nbclient)
  message(STATUS "smc: notebooks not run (needs python3-nbclient, python3-ipykernel, "
                 "python3-matplotlib; scripts/setup.sh installs them)")
elseif(NOT SMC_PYTHON_SANITIZER_RUNTIME)
  file(GLOB smc_notebooks ${PROJECT_SOURCE_DIR}/examples/python/*.ipynb)
  add_test(NAME Python.Notebooks
           COMMAND ${SMC_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_notebooks.py
                   ${smc_notebooks})
  set_tests_properties(Python.Notebooks PROPERTIES ENVIRONMENT "${smc_python_env}" TIMEOUT 900
                       COST 500)  # among the longest: started early
endif()

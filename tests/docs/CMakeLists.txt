# The manual's generated pages are up to date with what they are generated from (the component
# reference is checked in tests/cli/manual_test.cc, against the smc tool):
# docs/notebooks/ must be what scripts/notebooks_to_markdown.py renders from the stored
# notebooks of examples/python (their code, text and outputs; nothing is executed).
find_program(SMC_DOCS_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SMC_PYTHON_EXECUTABLE)
  set(SMC_DOCS_PYTHON ${SMC_PYTHON_EXECUTABLE})
endif()
if(SMC_DOCS_PYTHON)
  execute_process(COMMAND ${SMC_DOCS_PYTHON} -c "import nbformat" RESULT_VARIABLE smc_no_nbformat
                  OUTPUT_QUIET ERROR_QUIET)
endif()
if(NOT SMC_DOCS_PYTHON OR smc_no_nbformat)
  message(STATUS "smc: the notebook pages are not checked (needs python3-nbformat; "
                 "scripts/setup.sh installs it)")
  return()
endif()
add_test(NAME Docs.NotebookPagesUpToDate
         COMMAND ${SMC_DOCS_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/notebooks_to_markdown.py --check
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Docs.NotebookPagesUpToDate PROPERTIES TIMEOUT 60)

# Floor 5b, python: the `smc` Python module (pybind11) over the study and compose floors, beside
# the CLI. Built when CMake finds Python 3 with its headers, NumPy and pybind11
# (-DSMC_PYTHON=AUTO|ON|OFF).
set(SMC_PYTHON AUTO CACHE STRING "Build the Python module: AUTO (when found), ON or OFF")
set_property(CACHE SMC_PYTHON PROPERTY STRINGS AUTO ON OFF)
if(SMC_PYTHON STREQUAL "OFF")
  return()
endif()
# In a sanitizer build the instrumented extension needs the sanitizer runtime preloaded into the
# (uninstrumented) interpreter: clang's shared ASan runtime, which carries UBSan's handlers too.
# The Python tests preload it (SMC_PYTHON_SANITIZER_RUNTIME); without it, no module.
set(SMC_PYTHON_SANITIZER_RUNTIME "" CACHE INTERNAL "The runtime the Python tests preload")
if(SMC_SANITIZE)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND SMC_SANITIZE MATCHES "address")
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libclang_rt.asan-x86_64.so
                    OUTPUT_VARIABLE smc_asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  endif()
  if(smc_asan_runtime AND EXISTS "${smc_asan_runtime}")
    set(SMC_PYTHON_SANITIZER_RUNTIME "${smc_asan_runtime}" CACHE INTERNAL
        "The runtime the Python tests preload")
  elseif(SMC_PYTHON STREQUAL "AUTO")
    message(STATUS "smc: Python module not built in this sanitizer build (it needs clang's "
                   "shared ASan runtime to preload; -DSMC_PYTHON=ON forces it)")
    return()
  endif()
endif()

# Debian's interpreter is the one apt's NumPy, pytest and pybind11 serve; another (a pyenv or
# a virtual environment first on PATH) is taken only when named: -DPython_EXECUTABLE=...
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(smc_python_required)
if(SMC_PYTHON STREQUAL "ON")
  set(smc_python_required REQUIRED)
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module ${smc_python_required})
set(PYBIND11_FINDPYTHON ON)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET ${smc_python_required})
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy"
                  RESULT_VARIABLE smc_numpy_missing OUTPUT_QUIET ERROR_QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND OR smc_numpy_missing)
  if(SMC_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "SMC_PYTHON=ON, but NumPy is missing for ${Python_EXECUTABLE}: "
                        "apt-get install python3-numpy (or scripts/setup.sh)")
  endif()
  message(STATUS "smc: Python module not built (needs python3-dev, python3-numpy and "
                 "pybind11-dev; scripts/setup.sh installs them)")
  return()
endif()
message(STATUS "smc: Python module for ${Python_EXECUTABLE} (${Python_VERSION})")
# For the tests and the examples, which live in other folders.
set(SMC_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "The interpreter of the module")

# The package as Python sees it, in the build tree: PYTHONPATH=build/python.
set(SMC_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/smc)
set(SMC_PYTHON_INSTALL_DIR
    ${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages
    CACHE STRING "Where cmake --install puts the smc Python package (relative to the prefix)")

pybind11_add_module(smc_python MODULE NO_EXTRAS
  src/module.cc
  src/convert.cc
  src/config_input.cc
  src/config_overrides.cc
  src/errors.cc
  src/linalg_bindings.cc
  src/plant_bindings.cc
  src/python_plant.cc
  src/problem_input.cc
  src/problem_prepare.cc
  src/study_api.cc
  src/study_bindings.cc
  src/sweep_bindings.cc)
# Python.h comes before the standard headers (it sets feature macros they read).
if(SMC_PCH)
  target_precompile_headers(smc_python PRIVATE <pybind11/pybind11.h> <pybind11/eigen.h>
                            <pybind11/numpy.h> <pybind11/stl.h> ${SMC_PCH_HEADERS}
                            <nlohmann/json.hpp> <toml++/toml.h>)
endif()
target_link_libraries(smc_python PRIVATE smc::report smc_warnings)
# Two translation units (one per core) instead of nine: each instantiates the same pybind11,
# Eigen and NumPy casters.
set_target_properties(smc_python PROPERTIES
  UNITY_BUILD ON
  UNITY_BUILD_BATCH_SIZE 5
  OUTPUT_NAME _smc
  LIBRARY_OUTPUT_DIRECTORY ${SMC_PYTHON_PACKAGE_DIR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

# The pure-Python part, copied beside the module (a changed file re-runs CMake).
set(SMC_PYTHON_SOURCES __init__.py _config.py _keywords.py _plant.py _results.py linalg.py)
foreach(file ${SMC_PYTHON_SOURCES})
  configure_file(smc/${file} ${SMC_PYTHON_PACKAGE_DIR}/${file} COPYONLY)
endforeach()
# Where the package finds the shipped plugins: the build tree's folder here, the prefix's once
# installed (relative to the package, so that the prefix may move).
set(SMC_PYTHON_PLUGIN_DIR "${SMC_PLUGIN_OUTPUT_DIR}")
set(SMC_PYTHON_PLUGIN_DIR_IS_RELATIVE False)
configure_file(smc/_location.py.in ${SMC_PYTHON_PACKAGE_DIR}/_location.py @ONLY)
file(RELATIVE_PATH smc_relative_plugins
     ${CMAKE_INSTALL_PREFIX}/${SMC_PYTHON_INSTALL_DIR}/smc
     ${CMAKE_INSTALL_PREFIX}/${SMC_INSTALL_PLUGIN_DIR})
set(SMC_PYTHON_PLUGIN_DIR "${smc_relative_plugins}")
set(SMC_PYTHON_PLUGIN_DIR_IS_RELATIVE True)
configure_file(smc/_location.py.in ${CMAKE_CURRENT_BINARY_DIR}/install/_location.py @ONLY)

file(RELATIVE_PATH smc_relative_libdir
     ${CMAKE_INSTALL_PREFIX}/${SMC_PYTHON_INSTALL_DIR}/smc
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
# The second entry is the wheel's layout (below): the libraries beside the module.
set_target_properties(smc_python PROPERTIES INSTALL_RPATH "$ORIGIN/${smc_relative_libdir};$ORIGIN")
install(TARGETS smc_python LIBRARY DESTINATION ${SMC_PYTHON_INSTALL_DIR}/smc)
list(TRANSFORM SMC_PYTHON_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/smc/)
install(FILES ${SMC_PYTHON_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/install/_location.py
        DESTINATION ${SMC_PYTHON_INSTALL_DIR}/smc)

# The wheel of `pip install .` (pyproject.toml, scripts/wheel_backend.py): `cmake --install
# BUILD --component smc_wheel --prefix STAGE` lays out one self-contained package, STAGE/smc:
# the module and its Python files, the shared libraries it links beside it, and the shipped
# plants in smc/plugins (plants/CMakeLists.txt), where this _location.py points the loader.
# Not part of a plain `cmake --install`.
set(SMC_PYTHON_PLUGIN_DIR plugins)
set(SMC_PYTHON_PLUGIN_DIR_IS_RELATIVE True)
configure_file(smc/_location.py.in ${CMAKE_CURRENT_BINARY_DIR}/wheel/_location.py @ONLY)
install(TARGETS smc_python LIBRARY DESTINATION smc COMPONENT smc_wheel EXCLUDE_FROM_ALL)
install(TARGETS smc_base smc_plant LIBRARY DESTINATION smc NAMELINK_SKIP
        COMPONENT smc_wheel EXCLUDE_FROM_ALL)
install(FILES ${SMC_PYTHON_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/wheel/_location.py
        DESTINATION smc COMPONENT smc_wheel EXCLUDE_FROM_ALL)

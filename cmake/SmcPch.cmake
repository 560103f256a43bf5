# Precompiled headers. Nearly all of smc's compile time is the front end on Eigen's templates;
# parsing Eigen, the standard library and (for the tests) GoogleTest and nlohmann-json once per
# library, and once for all test executables, instead of once per file saves about 2.5 s a file.
option(SMC_PCH "Precompile the common headers" ON)

set(SMC_PCH_HEADERS
  <Eigen/Dense> <algorithm> <cmath> <complex> <functional> <map> <memory> <optional> <string>
  <vector>)

# Eigen's dense kernels (products, triangular solves, blocked LU) declared extern: compiled once
# in smc_base instead of in every file that multiplies or factors dynamic matrices
# (framework/base/src/eigen_kernels.h). For smc's libraries and tests, which link smc_base; not
# for the plant plugins nor the Python module, whose symbols are hidden.
set(SMC_PCH_KERNELS "${PROJECT_SOURCE_DIR}/framework/base/src/eigen_kernels.h")

# The libraries share two precompiled headers instead of compiling one each (6-10 s apiece): the
# numerical one (SMC_PCH_HEADERS and the kernels: base, plant, linalg, core, designers, plugins,
# study) and the configuration one (the same with nlohmann-json and toml++: output, compose,
# report). Each is carried by an empty library with the libraries' flags (-fPIC, the build
# type's, smc_warnings) and no definitions of its own: a library that adds one (its _EXPORTS,
# BOOST_ALL_NO_LIB) still matches, as none of these headers reads it. GCC checks that the flags
# agree (-Winvalid-pch, an error with -Werror).
if(SMC_PCH)
  add_library(smc_pch_numeric STATIC ${CMAKE_CURRENT_LIST_DIR}/pch.cc)
  target_link_libraries(smc_pch_numeric PRIVATE Eigen3::Eigen smc_warnings)
  target_precompile_headers(smc_pch_numeric PRIVATE ${SMC_PCH_HEADERS} ${SMC_PCH_KERNELS})
  add_library(smc_pch_config STATIC ${CMAKE_CURRENT_LIST_DIR}/pch.cc)
  target_link_libraries(smc_pch_config PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json
                        tomlplusplus::tomlplusplus smc_warnings)
  target_precompile_headers(smc_pch_config PRIVATE ${SMC_PCH_HEADERS} ${SMC_PCH_KERNELS}
                            <nlohmann/json.hpp> <toml++/toml.h>)
  set_target_properties(smc_pch_numeric smc_pch_config PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

# smc_precompile(<target> [CONFIG | <header>...]): the numerical precompiled header, the
# configuration one (CONFIG), or the target's own of SMC_PCH_HEADERS, the kernels and the heavy
# headers it names (e.g. Google Benchmark's).
function(smc_precompile target)
  if(NOT SMC_PCH)
    return()
  endif()
  if(NOT ARGN)
    target_precompile_headers(${target} REUSE_FROM smc_pch_numeric)
  elseif(ARGN STREQUAL "CONFIG")
    target_precompile_headers(${target} REUSE_FROM smc_pch_config)
  else()
    target_precompile_headers(${target} PRIVATE ${SMC_PCH_HEADERS} ${SMC_PCH_KERNELS} ${ARGN})
  endif()
endfunction()

# Unity builds of the libraries made of many light files (configuration, reports, the loader,
# the core's small components): each of their files parses and instantiates the same Eigen,
# toml++ and nlohmann-json code, which a batch compiles once.
option(SMC_UNITY "Compile the many-file libraries in batches" ON)

# smc_unity(<target> <batch size>)
function(smc_unity target batch)
  if(SMC_UNITY)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch})
  endif()
endfunction()

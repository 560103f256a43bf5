# Precompiled headers. Nearly all of smc's compile time is the front end on Eigen's templates;
# parsing Eigen, the standard library and (for the tests) GoogleTest and nlohmann-json once per
# library, and once for all test executables, instead of once per file saves about 2.5 s a file.
option(SMC_PCH "Precompile the common headers" ON)

set(SMC_PCH_HEADERS
  <Eigen/Dense> <algorithm> <cmath> <complex> <functional> <map> <memory> <optional> <string>
  <vector>)

# smc_precompile(<target> [<header>...]): the target's own precompiled header of
# SMC_PCH_HEADERS and the heavy headers it adds (toml++, nlohmann-json, CLI11).
function(smc_precompile target)
  if(SMC_PCH)
    target_precompile_headers(${target} PRIVATE ${SMC_PCH_HEADERS} ${ARGN})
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

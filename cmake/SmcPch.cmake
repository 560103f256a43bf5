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

# MPI: the runner and the three studies under mpirun on this machine (oversubscribed), when
# smc is built with MPI.
if(NOT TARGET smc_cluster OR NOT MPIEXEC_EXECUTABLE)
  return()
endif()
add_executable(smc_runner_probe runner_probe.cc)
target_link_libraries(smc_runner_probe PRIVATE smc::cluster smc_warnings)
smc_add_test(smc_mpi_tests
  SOURCES
    mpi_command_test.cc
    mpi_runner_test.cc
  LIBS Eigen3::Eigen)
add_dependencies(smc_mpi_tests smc smc_runner_probe aircraft_longitudinal)
target_compile_definitions(smc_mpi_tests PRIVATE
  SMC_EXE="$<TARGET_FILE:smc>"
  SMC_MPIEXEC="${MPIEXEC_EXECUTABLE}"
  SMC_RUNNER_PROBE="$<TARGET_FILE:smc_runner_probe>"
  SMC_PLUGIN_DIR="${SMC_PLUGIN_OUTPUT_DIR}"
  SMC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/plants/aircraft_longitudinal/examples")

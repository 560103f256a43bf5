# The cluster floor: MPI for the studies (a Runner over ranks), above base and beside the
# others. Built when MPI is found (Debian: libopenmpi-dev); without it `smc` runs in one process.
set(SMC_MPI "AUTO" CACHE STRING "Build MPI support: AUTO (when found), ON (required) or OFF")
set_property(CACHE SMC_MPI PROPERTY STRINGS AUTO ON OFF)
if(SMC_MPI STREQUAL "OFF")
  return()
endif()
# The C API from C++: not the deprecated C++ bindings.
set(MPI_CXX_SKIP_MPICXX ON)
if(SMC_MPI STREQUAL "ON")
  find_package(MPI REQUIRED COMPONENTS CXX)
else()
  find_package(MPI COMPONENTS CXX)
endif()
if(NOT MPI_CXX_FOUND)
  message(STATUS "smc: MPI not found; `smc` runs its studies in one process")
  return()
endif()
add_library(smc_cluster STATIC
  src/messages.cc
  src/mpi_cluster.cc
  src/mpi_runner.cc
  src/mpi_serve.cc
  src/same_files.cc
  src/session.cc)
add_library(smc::cluster ALIAS smc_cluster)
target_include_directories(smc_cluster PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smc_cluster PUBLIC smc::base PRIVATE MPI::MPI_CXX smc_warnings)
set_target_properties(smc_cluster PROPERTIES POSITION_INDEPENDENT_CODE ON)

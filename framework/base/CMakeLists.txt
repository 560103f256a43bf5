# Floor 0, the ground: errors, number formatting and nearest-name suggestions, used by every
# floor above (linalg included). Shared, so that the host and every plant plugin share one copy.
add_library(smc_base SHARED
  src/bytes.cc
  src/cluster.cc
  src/eigen_kernels.cc
  src/format.cc
  src/nearest.cc
  src/parallel.cc
  src/runner.cc)
add_library(smc::base ALIAS smc_base)
smc_precompile(smc_base)
smc_unity(smc_base 6)
# Eigen's kernels for every floor above (src/eigen_kernels.h): on their own, and without the
# precompiled header, which declares them extern.
set_source_files_properties(src/eigen_kernels.cc PROPERTIES SKIP_PRECOMPILE_HEADERS ON
                            SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(smc_base PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Threads REQUIRED)
target_link_libraries(smc_base PUBLIC Eigen3::Eigen PRIVATE Threads::Threads $<BUILD_INTERFACE:smc_warnings>)
set_target_properties(smc_base PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)

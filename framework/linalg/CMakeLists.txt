# Floor 1: pure numerical linear algebra (regular form, CARE, DARE, Lyapunov, placement,
# Schur, SVD, matrix exponential and ZOH discretization).
add_library(smc_linalg STATIC
  src/balance.cc
  src/c2d.cc
  src/care.cc
  src/care_sda.cc
  src/ctrb.cc
  src/dare.cc
  src/expm.cc
  src/factor.cc
  src/lyap.cc
  src/pinv.cc
  src/place.cc
  src/real_schur.cc
  src/regular_form.cc
  src/schur.cc
  src/schur_reorder.cc
  src/small_dense.cc
  src/svd.cc)
add_library(smc::linalg ALIAS smc_linalg)
smc_precompile(smc_linalg)
target_include_directories(smc_linalg PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(smc_linalg PUBLIC smc::base PRIVATE $<BUILD_INTERFACE:smc_warnings>)
set_target_properties(smc_linalg PROPERTIES POSITION_INDEPENDENT_CODE ON)

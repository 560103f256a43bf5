#pragma once
// Eigen's dense kernels, compiled once. Every translation unit that multiplies dynamic-size
// matrices, solves a triangular system or LU-factors a matrix otherwise compiles its own copy
// of Eigen's matrix-matrix and matrix-vector products, packing routines, triangular solves and
// blocked LU, which the linker then folds into one: before this header, 28 of smc's objects
// carried the double GEMM kernel, 31 the GEMV kernel. Declared here as explicit instantiations
// (extern template), they are compiled once, in smc_base (eigen_kernels.cc), with the same
// flags; every caller gets the same code as before, through one call.
//
// Internal to smc's own build: precompiled into the libraries' and the tests' headers
// (cmake/SmcPch.cmake), never installed, not seen by plant plugins (hidden visibility) nor by
// the Python module. A translation unit that does not include it instantiates the kernels as
// usual. Only the specializations smc's code uses (nm over the objects) are listed; one that
// is not listed is simply instantiated where it is used, as before.
//
// The arguments are those Eigen 3.4's products pass (GeneralMatrixMatrix.h,
// GeneralMatrixVector.h, TriangularSolverMatrix.h, TriangularMatrixMatrix.h, PartialPivLU.h),
// with the block sizes of Eigen's own traits for the target's SIMD. Another Eigen keeps the
// usual implicit instantiation.

#include <Eigen/Core>
#include <Eigen/LU>
#include <complex>

#if EIGEN_VERSION_AT_LEAST(3, 4, 0) && !EIGEN_VERSION_AT_LEAST(3, 4, 1) && \
    !defined(SMC_NO_EIGEN_KERNELS)
#define SMC_EIGEN_KERNELS 1

#ifndef SMC_EIGEN_KERNEL_EXTERN
#define SMC_EIGEN_KERNEL_EXTERN extern
#endif

// Packet types as template arguments lose their alignment attributes (-Wignored-attributes);
// Eigen passes them the same way.
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wignored-attributes"
#endif

namespace Eigen::internal {

// Prefixed, so that they meet no name of Eigen's.
using smc_cd = std::complex<double>;
using smc_dtraits = gebp_traits<double, double>;
using smc_cdtraits = gebp_traits<smc_cd, smc_cd>;
// The mappers of the operands (const) and of the result.
template <typename Scalar, int Order>
using smc_in = const_blas_data_mapper<Scalar, Index, Order>;
template <typename Scalar>
using smc_out = blas_data_mapper<Scalar, Index, ColMajor, Unaligned, 1>;

// Matrix-matrix products into a column-major result: C += op(A) op(B).
SMC_EIGEN_KERNEL_EXTERN template struct general_matrix_matrix_product<
    Index, double, ColMajor, false, double, ColMajor, false, ColMajor, 1>;
SMC_EIGEN_KERNEL_EXTERN template struct general_matrix_matrix_product<
    Index, double, ColMajor, false, double, RowMajor, false, ColMajor, 1>;
SMC_EIGEN_KERNEL_EXTERN template struct general_matrix_matrix_product<
    Index, double, RowMajor, false, double, ColMajor, false, ColMajor, 1>;
SMC_EIGEN_KERNEL_EXTERN template struct general_matrix_matrix_product<
    Index, smc_cd, ColMajor, false, smc_cd, ColMajor, false, ColMajor, 1>;
SMC_EIGEN_KERNEL_EXTERN template struct general_matrix_matrix_product<
    Index, smc_cd, RowMajor, true, smc_cd, ColMajor, false, ColMajor, 1>;
SMC_EIGEN_KERNEL_EXTERN template struct general_matrix_matrix_product<
    Index, smc_cd, ColMajor, true, smc_cd, RowMajor, false, ColMajor, 1>;

// Their block-panel kernels and packing routines (also those of the triangular solves).
SMC_EIGEN_KERNEL_EXTERN template struct gebp_kernel<double, double, Index, smc_out<double>,
                                                    smc_dtraits::mr, smc_dtraits::nr, false, false>;
SMC_EIGEN_KERNEL_EXTERN template struct gebp_kernel<
    smc_cd, smc_cd, Index, smc_out<smc_cd>, smc_cdtraits::mr, smc_cdtraits::nr, false, false>;
SMC_EIGEN_KERNEL_EXTERN template struct gebp_kernel<
    smc_cd, smc_cd, Index, smc_out<smc_cd>, smc_cdtraits::mr, smc_cdtraits::nr, true, false>;
SMC_EIGEN_KERNEL_EXTERN template struct gemm_pack_lhs<double, Index, smc_in<double, ColMajor>,
                                                      smc_dtraits::mr, smc_dtraits::LhsProgress,
                                                      smc_dtraits::LhsPacket4Packing, ColMajor>;
SMC_EIGEN_KERNEL_EXTERN template struct gemm_pack_lhs<double, Index, smc_in<double, RowMajor>,
                                                      smc_dtraits::mr, smc_dtraits::LhsProgress,
                                                      smc_dtraits::LhsPacket4Packing, RowMajor>;
SMC_EIGEN_KERNEL_EXTERN template struct gemm_pack_rhs<double, Index, smc_in<double, ColMajor>,
                                                      smc_dtraits::nr, ColMajor>;
SMC_EIGEN_KERNEL_EXTERN template struct gemm_pack_rhs<double, Index, smc_in<double, RowMajor>,
                                                      smc_dtraits::nr, RowMajor>;
SMC_EIGEN_KERNEL_EXTERN template struct gemm_pack_rhs<double, Index, smc_out<double>,
                                                      smc_dtraits::nr, ColMajor, false, true>;
SMC_EIGEN_KERNEL_EXTERN template struct gemm_pack_rhs<smc_cd, Index, smc_in<smc_cd, ColMajor>,
                                                      smc_cdtraits::nr, ColMajor>;

// Matrix-vector products y += op(A) x, A column- or row-major (x strided when A is).
SMC_EIGEN_KERNEL_EXTERN template struct general_matrix_vector_product<
    Index, double, smc_in<double, ColMajor>, ColMajor, false, double, smc_in<double, RowMajor>,
    false, 0>;
SMC_EIGEN_KERNEL_EXTERN template struct general_matrix_vector_product<
    Index, double, smc_in<double, RowMajor>, RowMajor, false, double, smc_in<double, ColMajor>,
    false, 0>;
SMC_EIGEN_KERNEL_EXTERN template struct general_matrix_vector_product<
    Index, double, smc_in<double, RowMajor>, RowMajor, false, double, smc_in<double, RowMajor>,
    false, 1>;
SMC_EIGEN_KERNEL_EXTERN template struct general_matrix_vector_product<
    Index, double, smc_in<double, ColMajor>, ColMajor, false, double, smc_in<double, ColMajor>,
    false, 0>;
SMC_EIGEN_KERNEL_EXTERN template struct general_matrix_vector_product<
    Index, double, smc_in<double, ColMajor>, ColMajor, false, double, smc_in<double, RowMajor>,
    false, 1>;
SMC_EIGEN_KERNEL_EXTERN template struct general_matrix_vector_product<
    Index, smc_cd, smc_in<smc_cd, ColMajor>, ColMajor, false, smc_cd, smc_in<smc_cd, RowMajor>,
    false, 0>;
SMC_EIGEN_KERNEL_EXTERN template struct general_matrix_vector_product<
    Index, smc_cd, smc_in<smc_cd, RowMajor>, RowMajor, true, smc_cd, smc_in<smc_cd, ColMajor>,
    false, 0>;
SMC_EIGEN_KERNEL_EXTERN template struct general_matrix_vector_product<
    Index, smc_cd, smc_in<smc_cd, RowMajor>, RowMajor, false, smc_cd, smc_in<smc_cd, ColMajor>,
    false, 0>;
SMC_EIGEN_KERNEL_EXTERN template struct general_matrix_vector_product<
    Index, smc_cd, smc_in<smc_cd, RowMajor>, RowMajor, false, smc_cd, smc_in<smc_cd, RowMajor>,
    true, 1>;
SMC_EIGEN_KERNEL_EXTERN template struct general_matrix_vector_product<
    Index, smc_cd, smc_in<smc_cd, RowMajor>, RowMajor, false, smc_cd, smc_in<smc_cd, ColMajor>,
    true, 0>;
SMC_EIGEN_KERNEL_EXTERN template struct general_matrix_vector_product<
    Index, smc_cd, smc_in<smc_cd, ColMajor>, ColMajor, true, smc_cd, smc_in<smc_cd, RowMajor>,
    false, 0>;

// Triangular solves with several right-hand sides: A X = B for an upper and a unit lower A (the
// LU solve), X A = B for a row-major upper A.
SMC_EIGEN_KERNEL_EXTERN template struct triangular_solve_matrix<double, Index, OnTheLeft, Upper,
                                                                false, ColMajor, ColMajor, 1>;
SMC_EIGEN_KERNEL_EXTERN template struct triangular_solve_matrix<double, Index, OnTheLeft, UnitLower,
                                                                false, ColMajor, ColMajor, 1>;
SMC_EIGEN_KERNEL_EXTERN template struct triangular_solve_matrix<double, Index, OnTheRight, Upper,
                                                                false, RowMajor, ColMajor, 1>;
SMC_EIGEN_KERNEL_EXTERN template struct triangular_solve_matrix<smc_cd, Index, OnTheLeft, Upper,
                                                                false, ColMajor, ColMajor, 1>;

// Triangular matrix times matrix (Householder block reflectors).
SMC_EIGEN_KERNEL_EXTERN template struct product_triangular_matrix_matrix<
    double, Index, Upper, true, RowMajor, false, ColMajor, false, ColMajor, 1, 0>;
SMC_EIGEN_KERNEL_EXTERN template struct product_triangular_matrix_matrix<
    double, Index, UnitUpper, true, RowMajor, false, ColMajor, false, ColMajor, 1, 0>;
SMC_EIGEN_KERNEL_EXTERN template struct product_triangular_matrix_matrix<
    double, Index, Lower, true, ColMajor, false, ColMajor, false, ColMajor, 1, 0>;
SMC_EIGEN_KERNEL_EXTERN template struct product_triangular_matrix_matrix<
    double, Index, UnitLower, true, ColMajor, false, ColMajor, false, ColMajor, 1, 0>;

// Triangular solves with one right-hand side, and triangular matrix times vector.
SMC_EIGEN_KERNEL_EXTERN template struct triangular_solve_vector<double, double, Index, OnTheLeft,
                                                                Upper, false, ColMajor>;
SMC_EIGEN_KERNEL_EXTERN template struct triangular_solve_vector<double, double, Index, OnTheLeft,
                                                                UnitLower, false, ColMajor>;
SMC_EIGEN_KERNEL_EXTERN template struct triangular_matrix_vector_product<
    Index, UnitUpper, double, false, double, false, RowMajor, 0>;

// The blocked LU of PartialPivLU<MatrixXd> (inverse(), solve(), determinant()).
SMC_EIGEN_KERNEL_EXTERN template struct partial_lu_impl<double, ColMajor, int, Dynamic>;

}  // namespace Eigen::internal

namespace Eigen {

// PartialPivLU<MatrixXd>'s own steps (compute(), rcond(), ...): inverse(), solve() and
// determinant() of eleven objects. (HouseholderQR, ColPivHouseholderQR and FullPivLU cost more
// here than they save in their two or three users.)
SMC_EIGEN_KERNEL_EXTERN template class PartialPivLU<MatrixXd>;

}  // namespace Eigen

namespace Eigen::internal {

// The cache-blocking heuristic of the products.
SMC_EIGEN_KERNEL_EXTERN template void
evaluateProductBlockingSizesHeuristic<double, double, 1, Index>(Index&, Index&, Index&, Index);
SMC_EIGEN_KERNEL_EXTERN template void
evaluateProductBlockingSizesHeuristic<double, double, 4, Index>(Index&, Index&, Index&, Index);

}  // namespace Eigen::internal

#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#endif

// The one definition of Eigen's dense kernels that eigen_kernels.h declares for the rest of smc:
// compiled without the precompiled header (which declares them extern), with smc_base's flags.
#define SMC_EIGEN_KERNEL_EXTERN
#include "eigen_kernels.h"

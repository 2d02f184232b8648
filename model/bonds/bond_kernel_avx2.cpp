// The bond kernel for avx2 (compiled with its instruction-set flags and -ffp-contract=off: model/CMakeLists.txt).
#include "bonds/bond_kernel_batch.hpp"

namespace dem::bond_simd {
extern constinit const BondKernel avx2_kernel{"avx2", xsimd::batch<double, xsimd::avx2>::size, &run<xsimd::avx2>};
}  // namespace dem::bond_simd

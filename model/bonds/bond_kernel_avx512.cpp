// The bond kernel for avx512 (compiled with its instruction-set flags and -ffp-contract=off: model/CMakeLists.txt).
#include "bonds/bond_kernel_batch.hpp"

namespace dem::bond_simd {
extern constinit const BondKernel avx512_kernel{"avx512", xsimd::batch<double, xsimd::avx512f>::size, &run<xsimd::avx512f>};
}  // namespace dem::bond_simd

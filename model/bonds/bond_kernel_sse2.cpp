// The bond kernel for sse2 (compiled with its instruction-set flags and -ffp-contract=off: model/CMakeLists.txt).
#include "bonds/bond_kernel_batch.hpp"

namespace dem::bond_simd {
extern constinit const BondKernel sse2_kernel{"sse2", xsimd::batch<double, xsimd::sse2>::size, &run<xsimd::sse2>};
}  // namespace dem::bond_simd

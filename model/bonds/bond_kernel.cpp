#include "bonds/bond_kernel.hpp"

#include <vector>

namespace dem {
namespace bond_simd {
extern const BondKernel sse2_kernel, avx2_kernel, avx512_kernel;
}  // namespace bond_simd

std::span<const BondKernel> bond_kernels() {
  static const std::vector<BondKernel> kernels = [] {
    std::vector<BondKernel> k{bond_simd::sse2_kernel};  // x86-64's baseline
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2")) k.push_back(bond_simd::avx2_kernel);
    if (__builtin_cpu_supports("avx512f")) k.push_back(bond_simd::avx512_kernel);
    return k;
  }();
  return kernels;
}

const BondKernel& default_bond_kernel() { return bond_kernels().back(); }

}  // namespace dem

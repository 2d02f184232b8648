#include "contact/contact_kernel.hpp"

#include <vector>

namespace dem {
namespace contact_simd {
// [0]: total displacement (HertzMindlinEDEM), [1]: incremental force (HertzMindlinIncremental).
extern const ContactKernel sse2_kernels[2], avx2_kernels[2], avx512_kernels[2];
}  // namespace contact_simd

namespace {
std::vector<ContactKernel> available(int law) {
  std::vector<ContactKernel> k{contact_simd::sse2_kernels[law]};  // x86-64's baseline
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) k.push_back(contact_simd::avx2_kernels[law]);
  if (__builtin_cpu_supports("avx512f")) k.push_back(contact_simd::avx512_kernels[law]);
  return k;
}
}  // namespace

std::span<const ContactKernel> contact_kernels(TangentialSpring spring) {
  static const std::vector<ContactKernel> total = available(0), incremental = available(1);
  return spring == TangentialSpring::total_displacement ? total : incremental;
}

const ContactKernel& default_contact_kernel(TangentialSpring spring) { return contact_kernels(spring).back(); }

}  // namespace dem

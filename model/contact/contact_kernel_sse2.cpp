// The contact kernels for sse2 (compiled with its instruction-set flags and -ffp-contract=off: model/CMakeLists.txt).
#include "contact/contact_kernel_batch.hpp"

namespace dem::contact_simd {
using A = xsimd::sse2;
extern constinit const ContactKernel sse2_kernels[2]{
    {"sse2", xsimd::batch<double, A>::size, &run<A, TangentialSpring::total_displacement>,
     &run_walls<A, TangentialSpring::total_displacement>},
    {"sse2", xsimd::batch<double, A>::size, &run<A, TangentialSpring::incremental_force>,
     &run_walls<A, TangentialSpring::incremental_force>}};
}  // namespace dem::contact_simd

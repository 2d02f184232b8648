// The contact kernels for avx2 (compiled with its instruction-set flags and -ffp-contract=off: model/CMakeLists.txt).
#include "contact/contact_kernel_batch.hpp"

namespace dem::contact_simd {
using A = xsimd::avx2;
extern constinit const ContactKernel avx2_kernels[2]{
    {"avx2", xsimd::batch<double, A>::size, &run<A, TangentialSpring::total_displacement>,
     &run_walls<A, TangentialSpring::total_displacement>},
    {"avx2", xsimd::batch<double, A>::size, &run<A, TangentialSpring::incremental_force>,
     &run_walls<A, TangentialSpring::incremental_force>}};
}  // namespace dem::contact_simd

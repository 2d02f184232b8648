#pragma once
// The cosine and sine of a bond's turn in one step, shared by the scalar bond law (core/vec.hpp) and the
// SIMD bond kernels (bonds/bond_kernel_batch.hpp); free of Eigen so that every kernel's source can use it.
#include <cmath>

namespace dem {

// cos a and sin a of the small turn a bond makes in one step (a = |w| dt, far below 0.01 rad in a shear
// test). Up to small_turn_max the Taylor series, cos to a^6 and sin to a^7 by Horner's rule: the first
// terms left out, a^8/8! and a^9/9!, are below 2.5e-21 of the value, far below the double's 1.1e-16, so
// the result is within one ulp of the C library's (verification/tests/test_vec.cpp) at a fraction of
// its cost. Beyond it, and for a NaN, the C library's. The SIMD bond kernel evaluates the same
// expressions lane by lane (bonds/bond_kernel_batch.hpp), so both give the same bits.
inline constexpr double small_turn_max = 0.01;
struct CosSin {
  double c, s;
};
inline CosSin turn_cos_sin(double a) {
  if (!(std::abs(a) <= small_turn_max)) return {std::cos(a), std::sin(a)};
  const double a2 = a * a;
  return {1.0 + a2 * (-1.0 / 2.0 + a2 * (1.0 / 24.0 + a2 * (-1.0 / 720.0))),
          a * (1.0 + a2 * (-1.0 / 6.0 + a2 * (1.0 / 120.0 + a2 * (-1.0 / 5040.0))))};
}

}  // namespace dem

#pragma once
// The arithmetic of the bond update (docs/theory.md, the bond model) on SIMD batches of bonds, one
// kernel per instruction set (xsimd). Every kernel performs, lane by lane, exactly the IEEE operations
// of the scalar law in the same order (no fused multiply-add, the rotation's sine and cosine from the
// C library), so all of them give the same bits as each other and as the scalar law; the verification
// test "every bond kernel gives the scalar law's bits" holds them to it (docs/benchmarks.md, kernels).
#include <cstddef>
#include <cstdint>
#include <span>

namespace dem {

// Raw views of the bond store, the particles and the update's output (a Vec3 is three doubles), so
// that the kernels, compiled with their own instruction-set flags, share no inline code with the rest.
struct BondArrays {
  const std::uint32_t* pair;  // i, j of bond k at 2k, 2k + 1
  const std::uint8_t* intact;
  const double *x, *v, *w, *radius;  // particles
  const double *bond_radius, *area, *polar, *kn, *kt, *sigma_c, *tau_c;
  double *tension, *shear, *twist, *bending;  // bond state, advanced in place
  double *f_i, *t_i, *t_j;                    // per-bond loads (left untouched for bonds that break)
  std::uint8_t* broke;                        // set to 1 for the bonds that break in this update
  double dt;
};

struct BondKernel {
  const char* name;   // "sse2", "avx2" or "avx512"
  std::size_t lanes;  // bonds per batch
  // Advances the intact bonds among [begin, end) by one step.
  void (*run)(const BondArrays&, std::size_t begin, std::size_t end);
};

// The kernels this build has and this processor runs, narrowest first (sse2 is always there).
std::span<const BondKernel> bond_kernels();
// The widest of them: the one update_bonds uses unless told otherwise.
const BondKernel& default_bond_kernel();

}  // namespace dem

#pragma once
// Vectors of three SIMD batches (xsimd) for the kernels that evaluate one law on a batch of contacts or
// bonds at a time (docs/benchmarks.md, kernels). Included only by the per-instruction-set kernel sources,
// each compiled with its own flags and with -ffp-contract=off. Each operation rounds, lane by lane,
// exactly as the scalar Eigen expression of the same name: a dot product sums its three terms left to
// right, a cross product is (a_y b_z - a_z b_y, a_z b_x - a_x b_z, a_x b_y - a_y b_x).
#include <xsimd/xsimd.hpp>

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

namespace dem::simd {

template <class Arch>
struct Lanes {
  using B = xsimd::batch<double, Arch>;
  using Mask = typename B::batch_bool_type;
  static constexpr std::size_t W = B::size;
  struct V3 {
    B x, y, z;
  };
  static V3 add(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  static V3 sub(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  static V3 scale(const V3& a, const B& s) { return {a.x * s, a.y * s, a.z * s}; }
  static V3 divide(const V3& a, const B& s) { return {a.x / s, a.y / s, a.z / s}; }
  static B dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
  static V3 cross(const V3& a, const V3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
  }
  static V3 select(const Mask& m, const V3& a, const V3& b) {
    return {xsimd::select(m, a.x, b.x), xsimd::select(m, a.y, b.y), xsimd::select(m, a.z, b.z)};
  }
  // -x by flipping the sign bit, as the scalar negation does (xsimd's AVX-512 minus is 0 - x, which
  // turns -(+0) into +0 instead of -0).
  static B negate(const B& x) { return x ^ B(-0.0); }
  static V3 negate(const V3& a) { return {negate(a.x), negate(a.y), negate(a.z)}; }
  // base[index[l]] in lane l, built from scalar loads (on the processors measured, faster than the
  // gather instructions: docs/benchmarks.md, SIMD contact kernels).
  static B gather(const double* base, const std::int64_t* index) {
    return gather(base, index, std::make_index_sequence<W>());
  }
  static V3 gather3(const double* base, const std::int64_t* index) {
    return {gather(base, index), gather(base + 1, index), gather(base + 2, index)};
  }
  template <std::size_t... l>
  static B gather(const double* base, const std::int64_t* index, std::index_sequence<l...>) {
    // _mm*_set_pd takes the highest lane first.
    if constexpr (std::is_same_v<Arch, xsimd::avx512f>)
      return _mm512_set_pd(base[index[W - 1 - l]]...);
    else if constexpr (std::is_same_v<Arch, xsimd::avx2>)
      return _mm256_set_pd(base[index[W - 1 - l]]...);
    else
      return _mm_set_pd(base[index[W - 1 - l]]...);
  }
  // v into rows row, row + 1, row + 2 of a block of W-lane rows (aligned).
  template <std::size_t Rows>
  static void store3(const V3& v, double (&out)[Rows][W], std::size_t row) {
    v.x.store_aligned(out[row]);
    v.y.store_aligned(out[row + 1]);
    v.z.store_aligned(out[row + 2]);
  }
  // into_tangent_plane (core/vec.hpp): v projected on the plane normal to n, its length kept.
  static V3 into_tangent_plane(const V3& v, const V3& n) {
    const B len2 = dot(v, v);
    const V3 p = sub(v, scale(n, dot(n, v)));
    const B plen2 = dot(p, p);
    const V3 kept = scale(p, xsimd::sqrt(len2 / plen2));
    const V3 zero{B(0.0), B(0.0), B(0.0)};
    return select(len2 == B(0.0), v, select(plen2 == B(0.0), zero, kept));
  }
};

}  // namespace dem::simd

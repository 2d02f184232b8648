#pragma once
// The bond update on one SIMD batch of bonds at a time, for the instruction set Arch; included only by
// the per-instruction-set sources bond_kernel_<arch>.cpp, each compiled with its own flags and with
// -ffp-contract=off. Each line is the scalar law's expression (docs/theory.md, the bond model) with its
// operations in the order the scalar law performs them, so that every lane rounds exactly as the scalar
// law does (core/simd_lanes.hpp); a scalar chain k A dt v multiplies the scalars first.
#include "core/simd_lanes.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "bonds/bond_kernel.hpp"
#include "core/small_turn.hpp"

namespace dem::bond_simd {

// Rodrigues' turn about the unit axis k: v c + (k x v) s + k (k . v)(1 - c).
template <class L>
typename L::V3 turn(const typename L::V3& v, const typename L::V3& k, const typename L::B& c, const typename L::B& s) {
  return L::add(L::add(L::scale(v, c), L::scale(L::cross(k, v), s)), L::scale(k, L::dot(k, v) * (typename L::B(1.0) - c)));
}

// The lanes whose |a| is beyond small_turn_max get the C library's cosine and sine (rare: kept out of line).
template <class L>
[[gnu::noinline, gnu::cold]] void library_cos_sin_beyond(const typename L::B& a, typename L::B& c, typename L::B& s) {
  using B = typename L::B;
  alignas(64) double angle[L::W], cos_lane[L::W], sin_lane[L::W];
  a.store_aligned(angle);
  c.store_aligned(cos_lane);
  s.store_aligned(sin_lane);
  for (std::size_t l = 0; l < L::W; ++l)
    if (!(std::abs(angle[l]) <= small_turn_max)) {
      cos_lane[l] = std::cos(angle[l]);
      sin_lane[l] = std::sin(angle[l]);
    }
  c = B::load_aligned(cos_lane);
  s = B::load_aligned(sin_lane);
}

// core/small_turn.hpp's turn_cos_sin on every lane: the same Taylor series where |a| <= small_turn_max.
template <class L>
[[gnu::always_inline]] inline std::pair<typename L::B, typename L::B> turn_cos_sin(const typename L::B& a) {
  using B = typename L::B;
  const B a2 = a * a;
  B c = B(1.0) + a2 * (B(-1.0 / 2.0) + a2 * (B(1.0 / 24.0) + a2 * B(-1.0 / 720.0)));
  B s = a * (B(1.0) + a2 * (B(-1.0 / 6.0) + a2 * (B(1.0 / 120.0) + a2 * B(-1.0 / 5040.0))));
  if (xsimd::any(!(xsimd::abs(a) <= B(small_turn_max)))) library_cos_sin_beyond<L>(a, c, s);
  return {c, s};
}

template <class Arch>
void run(const BondArrays& a, std::size_t begin, std::size_t end) {
  using L = simd::Lanes<Arch>;
  using B = typename L::B;
  using V3 = typename L::V3;
  constexpr std::size_t W = L::W;
  alignas(64) std::int64_t lane_i3[W], lane_j3[W], lane_i[W], lane_j[W], lane_b[W], lane_b3[W];
  alignas(64) double out[18][W];
  std::size_t bond[W];

  std::size_t k = begin;
  while (k < end) {
    // Up to W intact bonds; a partial batch repeats its first bond in the spare lanes (discarded).
    std::size_t m = 0;
    for (; k < end && m < W; ++k)
      if (a.intact[k]) bond[m++] = k;
    if (m == 0) break;
    for (std::size_t l = m; l < W; ++l) bond[l] = bond[0];
    for (std::size_t l = 0; l < W; ++l) {
      const std::size_t b = bond[l], i = a.pair[2 * b], j = a.pair[2 * b + 1];
      lane_i[l] = static_cast<std::int64_t>(i);
      lane_j[l] = static_cast<std::int64_t>(j);
      lane_b[l] = static_cast<std::int64_t>(b);
      lane_i3[l] = 3 * lane_i[l];
      lane_j3[l] = 3 * lane_j[l];
      lane_b3[l] = 3 * lane_b[l];
    }
    auto bond_value = [&](const double* field) { return L::gather(field, lane_b); };
    const B dt(a.dt);

    const V3 d = L::sub(L::gather3(a.x, lane_j3), L::gather3(a.x, lane_i3));
    const B dist = xsimd::sqrt(L::dot(d, d));
    const V3 n = L::divide(d, dist);
    // Common contact point: lever arms r_i = R_i - overlap/2, r_j = R_j - overlap/2.
    const B Rib = L::gather(a.radius, lane_i), Rjb = L::gather(a.radius, lane_j);
    const B half_overlap = B(0.5) * (Rib + Rjb - dist);
    const B ri = Rib - half_overlap, rj = Rjb - half_overlap;

    // Turn the stored shear force and moments by the mean spin over dt, then back into the tangent plane
    // (this keeps a rigidly rotating bond free of spurious load).
    const V3 wi = L::gather3(a.w, lane_i3), wj = L::gather3(a.w, lane_j3);
    const V3 wmean = L::scale(L::add(wi, wj), B(0.5));
    const B wm = xsimd::sqrt(L::dot(wmean, wmean));
    const auto turns = wm > B(0.0);
    const V3 axis = L::divide(wmean, wm);
    const auto [c, s] = turn_cos_sin<L>(wm * dt);
    V3 shear = L::gather3(a.shear, lane_b3), bending = L::gather3(a.bending, lane_b3);
    shear = L::select(turns, turn<L>(shear, axis, c, s), shear);
    bending = L::select(turns, turn<L>(bending, axis, c, s), bending);
    shear = L::into_tangent_plane(shear, n);
    bending = L::into_tangent_plane(bending, n);

    const V3 rin = L::scale(n, ri), rjn = L::scale(n, rj);
    const V3 vrel = L::sub(L::add(L::gather3(a.v, lane_i3), L::cross(wi, rin)), L::sub(L::gather3(a.v, lane_j3), L::cross(wj, rjn)));
    const B vn = L::dot(vrel, n);
    const V3 vt = L::sub(vrel, L::scale(n, vn));
    const V3 wrel = L::sub(wi, wj);
    const B wn = L::dot(wrel, n);
    const V3 wt = L::sub(wrel, L::scale(n, wn));

    const B Ab = bond_value(a.area), Jb = bond_value(a.polar), knb = bond_value(a.kn), ktb = bond_value(a.kt);
    const B tension = bond_value(a.tension) - knb * Ab * vn * dt;
    shear = L::sub(shear, L::scale(vt, ktb * Ab * dt));
    const B twist = bond_value(a.twist) - ktb * Jb * wn * dt;
    bending = L::sub(bending, L::scale(wt, knb * B(0.5) * Jb * dt));

    // Breakage: sigma = Fn/A + 2|Mt| R_B/J, tau = |Ft|/A + |Mn| R_B/J.
    const B RBb = bond_value(a.bond_radius);
    const B sigma = tension / Ab + B(2.0) * xsimd::sqrt(L::dot(bending, bending)) * RBb / Jb;
    const B tau = xsimd::sqrt(L::dot(shear, shear)) / Ab + xsimd::abs(twist) * RBb / Jb;
    const auto breaks = (sigma >= bond_value(a.sigma_c)) | (tau >= bond_value(a.tau_c));

    const V3 f = L::add(L::scale(n, tension), shear);
    const V3 ti = L::add(L::add(L::scale(n, twist), bending), L::cross(rin, shear));
    const B minus_twist = L::negate(twist);
    const V3 tj = L::add(L::sub(L::scale(n, minus_twist), bending), L::cross(rjn, shear));

    // Rows of out: Fn, S (3), Mn, M_t (3), f_i (3), t_i (3), t_j (3), broke.
    tension.store_aligned(out[0]);
    L::store3(shear, out, 1);
    twist.store_aligned(out[4]);
    L::store3(bending, out, 5);
    L::store3(f, out, 8);
    L::store3(ti, out, 11);
    L::store3(tj, out, 14);
    xsimd::select(breaks, B(1.0), B(0.0)).store_aligned(out[17]);
    for (std::size_t l = 0; l < m; ++l) {
      const std::size_t b = bond[l];
      a.tension[b] = out[0][l];
      a.twist[b] = out[4][l];
      for (std::size_t q = 0; q < 3; ++q) {
        a.shear[3 * b + q] = out[1 + q][l];
        a.bending[3 * b + q] = out[5 + q][l];
      }
      if (out[17][l] != 0.0) {
        a.broke[b] = 1;
        continue;
      }
      for (std::size_t q = 0; q < 3; ++q) {
        a.f_i[3 * b + q] = out[8 + q][l];
        a.t_i[3 * b + q] = out[11 + q][l];
        a.t_j[3 * b + q] = out[14 + q][l];
      }
    }
  }
}

}  // namespace dem::bond_simd

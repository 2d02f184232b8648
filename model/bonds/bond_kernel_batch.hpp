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

#include "bonds/bond_kernel.hpp"

namespace dem::bond_simd {

// Rodrigues' turn about the unit axis k: v c + (k x v) s + k (k . v)(1 - c).
template <class L>
typename L::V3 turn(const typename L::V3& v, const typename L::V3& k, const typename L::B& c, const typename L::B& s) {
  return L::add(L::add(L::scale(v, c), L::scale(L::cross(k, v), s)), L::scale(k, L::dot(k, v) * (typename L::B(1.0) - c)));
}

// Gathered inputs of one batch, one row of W lanes per scalar.
enum Field : std::size_t {
  xi, yi, zi, xj, yj, zj, vxi, vyi, vzi, vxj, vyj, vzj, wxi, wyi, wzi, wxj, wyj, wzj, Ri, Rj,
  Fn, Sx, Sy, Sz, Mn, Bx, By, Bz, A, J, kn, kt, RB, sig_c, tau_c, field_count
};

template <class Arch>
void run(const BondArrays& a, std::size_t begin, std::size_t end) {
  using L = simd::Lanes<Arch>;
  using B = typename L::B;
  using V3 = typename L::V3;
  constexpr std::size_t W = L::W;
  alignas(64) double in[field_count][W];
  alignas(64) double out[18][W];
  alignas(64) double angle[W], cos_lane[W], sin_lane[W];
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
      for (std::size_t c = 0; c < 3; ++c) {
        in[xi + c][l] = a.x[3 * i + c];
        in[xj + c][l] = a.x[3 * j + c];
        in[vxi + c][l] = a.v[3 * i + c];
        in[vxj + c][l] = a.v[3 * j + c];
        in[wxi + c][l] = a.w[3 * i + c];
        in[wxj + c][l] = a.w[3 * j + c];
        in[Sx + c][l] = a.shear[3 * b + c];
        in[Bx + c][l] = a.bending[3 * b + c];
      }
      in[Ri][l] = a.radius[i];
      in[Rj][l] = a.radius[j];
      in[Fn][l] = a.tension[b];
      in[Mn][l] = a.twist[b];
      in[A][l] = a.area[b];
      in[J][l] = a.polar[b];
      in[kn][l] = a.kn[b];
      in[kt][l] = a.kt[b];
      in[RB][l] = a.bond_radius[b];
      in[sig_c][l] = a.sigma_c[b];
      in[tau_c][l] = a.tau_c[b];
    }
    auto load = [&](Field f) { return B::load_aligned(in[f]); };
    auto load3 = [&](Field f) { return V3{load(f), B::load_aligned(in[f + 1]), B::load_aligned(in[f + 2])}; };
    const B dt(a.dt);

    const V3 d = L::sub(load3(xj), load3(xi));
    const B dist = xsimd::sqrt(L::dot(d, d));
    const V3 n = L::divide(d, dist);
    // Common contact point: lever arms r_i = R_i - overlap/2, r_j = R_j - overlap/2.
    const B Rib = load(Ri), Rjb = load(Rj);
    const B half_overlap = B(0.5) * (Rib + Rjb - dist);
    const B ri = Rib - half_overlap, rj = Rjb - half_overlap;

    // Turn the stored shear force and moments by the mean spin over dt, then back into the tangent plane
    // (this keeps a rigidly rotating bond free of spurious load).
    const V3 wi = load3(wxi), wj = load3(wxj);
    const V3 wmean = L::scale(L::add(wi, wj), B(0.5));
    const B wm = xsimd::sqrt(L::dot(wmean, wmean));
    (wm * dt).store_aligned(angle);
    for (std::size_t l = 0; l < W; ++l) {  // the C library's sine and cosine (one sincos), as the scalar law
      cos_lane[l] = std::cos(angle[l]);
      sin_lane[l] = std::sin(angle[l]);
    }
    const auto turns = wm > B(0.0);
    const V3 axis = L::divide(wmean, wm);
    const B c = B::load_aligned(cos_lane), s = B::load_aligned(sin_lane);
    V3 shear = load3(Sx), bending = load3(Bx);
    shear = L::select(turns, turn<L>(shear, axis, c, s), shear);
    bending = L::select(turns, turn<L>(bending, axis, c, s), bending);
    shear = L::into_tangent_plane(shear, n);
    bending = L::into_tangent_plane(bending, n);

    const V3 rin = L::scale(n, ri), rjn = L::scale(n, rj);
    const V3 vrel = L::sub(L::add(load3(vxi), L::cross(wi, rin)), L::sub(load3(vxj), L::cross(wj, rjn)));
    const B vn = L::dot(vrel, n);
    const V3 vt = L::sub(vrel, L::scale(n, vn));
    const V3 wrel = L::sub(wi, wj);
    const B wn = L::dot(wrel, n);
    const V3 wt = L::sub(wrel, L::scale(n, wn));

    const B Ab = load(A), Jb = load(J), knb = load(kn), ktb = load(kt);
    const B tension = load(Fn) - knb * Ab * vn * dt;
    shear = L::sub(shear, L::scale(vt, ktb * Ab * dt));
    const B twist = load(Mn) - ktb * Jb * wn * dt;
    bending = L::sub(bending, L::scale(wt, knb * B(0.5) * Jb * dt));

    // Breakage: sigma = Fn/A + 2|Mt| R_B/J, tau = |Ft|/A + |Mn| R_B/J.
    const B RBb = load(RB);
    const B sigma = tension / Ab + B(2.0) * xsimd::sqrt(L::dot(bending, bending)) * RBb / Jb;
    const B tau = xsimd::sqrt(L::dot(shear, shear)) / Ab + xsimd::abs(twist) * RBb / Jb;
    const auto breaks = (sigma >= load(sig_c)) | (tau >= load(tau_c));

    const V3 f = L::add(L::scale(n, tension), shear);
    const V3 ti = L::add(L::add(L::scale(n, twist), bending), L::cross(rin, shear));
    const B minus_twist = L::negate(twist);
    const V3 tj = L::add(L::sub(L::scale(n, minus_twist), bending), L::cross(rjn, shear));

    // Rows of out: Fn, S (3), Mn, M_t (3), f_i (3), t_i (3), t_j (3), broke.
    auto store3 = [&](const V3& v, std::size_t row) {
      v.x.store_aligned(out[row]);
      v.y.store_aligned(out[row + 1]);
      v.z.store_aligned(out[row + 2]);
    };
    tension.store_aligned(out[0]);
    store3(shear, 1);
    twist.store_aligned(out[4]);
    store3(bending, 5);
    store3(f, 8);
    store3(ti, 11);
    store3(tj, 14);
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

#pragma once
// The sphere-sphere contact pass of the Hertz-Mindlin laws on one SIMD batch of touching pairs at a
// time, for the instruction set Arch; included only by the per-instruction-set sources
// contact_kernel_<arch>.cpp, each compiled with its own flags and with -ffp-contract=off. Each line is
// the scalar expression it stands for, with its operations in the same order, so that every lane rounds
// exactly as the scalar pass does (core/simd_lanes.hpp):
//   the contact state       integrate/contact_pass.hpp
//   Hertz normal            contact/parts/hertz_normal.hpp        a = sqrt(R* dn), Fn = 4/3 E* a dn
//   EDEM damping            contact/parts/edem_damping.hpp        d = -2 sqrt(5/6) beta sqrt(a m*)
//   Mindlin tangential      contact/parts/mindlin_tangential.hpp  St = 8 G* a, Coulomb cap mu Fn_elastic
//   constant-torque rolling contact/parts/rolling.hpp             M = -mu_r R* Fn w_r/|w_r|
//   torques                 integrate/contact_pass.hpp
// A branch of the scalar law is a select of both sides here; the side not taken may divide by zero in
// its lane and is discarded.
#include <cstddef>
#include <cstdint>

#include "contact/contact_kernel.hpp"
#include "core/simd_lanes.hpp"

namespace dem::contact_simd {

// Gathered inputs of one batch, one row of W lanes per scalar.
enum Field : std::size_t {
  xi, yi, zi, xj, yj, zj, vxi, vyi, vzi, vxj, vyj, vzj, wxi, wyi, wzi, wxj, wyj, wzj,
  pvxi, pvyi, pvzi, pvxj, pvyj, pvzj, pwxi, pwyi, pwzi, pwxj, pwyj, pwzj, Ri, Rj, imi, imj,
  Estar, Gstar, beta, mu, mu_r, sqrt_2E, sqrt_8G, hx, hy, hz, field_count
};
// Rows of the output block: history (3), force on i (3), torque on i (3), torque on j (3).
enum Out : std::size_t { oh = 0, of = 3, oti = 6, otj = 9, out_count = 12 };

template <class Arch, TangentialSpring Spring>
void run(const PairArrays& a, std::size_t begin, std::size_t end) {
  using L = simd::Lanes<Arch>;
  using B = typename L::B;
  using V3 = typename L::V3;
  constexpr std::size_t W = L::W;
  alignas(64) double in[field_count][W];
  alignas(64) double out[out_count][W];
  std::size_t pair[W];

  std::size_t k = begin;
  while (k < end) {
    // Up to W touching pairs; a partial batch repeats its first pair in the spare lanes (discarded).
    std::size_t m = 0;
    for (; k < end && m < W; ++k) {
      const std::uint32_t i = a.pair[2 * k], j = a.pair[2 * k + 1];
      const double dx = a.x[3 * j] - a.x[3 * i], dy = a.x[3 * j + 1] - a.x[3 * i + 1], dz = a.x[3 * j + 2] - a.x[3 * i + 2];
      const double reach = a.radius[i] + a.radius[j];
      if (dx * dx + dy * dy + dz * dz >= reach * reach) {  // spheres_touch (integrate/contact_pass.hpp)
        if (a.touching[k]) {  // the contact just ended (slots of pairs apart already hold zeros)
          a.touching[k] = 0;
          for (std::size_t q = 0; q < 3; ++q)
            a.history[3 * k + q] = a.f[3 * k + q] = a.t_i[3 * k + q] = a.t_j[3 * k + q] = 0.0;
        }
        continue;
      }
      pair[m++] = k;
    }
    if (m == 0) break;
    for (std::size_t l = m; l < W; ++l) pair[l] = pair[0];
    for (std::size_t l = 0; l < W; ++l) {
      const std::size_t c = pair[l], i = a.pair[2 * c], j = a.pair[2 * c + 1];
      for (std::size_t q = 0; q < 3; ++q) {
        in[xi + q][l] = a.x[3 * i + q];
        in[xj + q][l] = a.x[3 * j + q];
        in[vxi + q][l] = a.v[3 * i + q];
        in[vxj + q][l] = a.v[3 * j + q];
        in[wxi + q][l] = a.w[3 * i + q];
        in[wxj + q][l] = a.w[3 * j + q];
        in[pvxi + q][l] = a.v_pred[3 * i + q];
        in[pvxj + q][l] = a.v_pred[3 * j + q];
        in[pwxi + q][l] = a.w_pred[3 * i + q];
        in[pwxj + q][l] = a.w_pred[3 * j + q];
        in[hx + q][l] = a.history[3 * c + q];
      }
      in[Ri][l] = a.radius[i];
      in[Rj][l] = a.radius[j];
      in[imi][l] = a.inv_mass[i];
      in[imj][l] = a.inv_mass[j];
      const PairParams& p = a.params[static_cast<std::size_t>(a.material[i]) * a.materials + a.material[j]];
      in[Estar][l] = p.Estar;
      in[Gstar][l] = p.Gstar;
      in[beta][l] = p.beta;
      in[mu][l] = p.mu;
      in[mu_r][l] = p.mu_r;
      in[sqrt_2E][l] = p.sqrt_2Estar;
      in[sqrt_8G][l] = p.sqrt_8Gstar;
    }
    auto load = [&](Field f) { return L::row(in, f); };
    auto load3 = [&](Field f) { return L::row3(in, f); };
    const B dt(a.dt), zero(0.0);

    // The contact state (pair_state).
    const V3 d = L::sub(load3(xj), load3(xi));
    const B dist = xsimd::sqrt(L::dot(d, d));
    const B Rib = load(Ri), Rjb = load(Rj);
    const B overlap = Rib + Rjb - dist;
    const V3 n = L::divide(d, dist);
    const B half = B(0.5) * overlap;
    const B ri = Rib - half, rj = Rjb - half;
    const V3 rin = L::scale(n, ri), rjn = L::scale(n, rj);
    const V3 wpi = load3(pwxi), wpj = load3(pwxj);
    const V3 vrel = L::sub(L::add(load3(vxi), L::cross(load3(wxi), rin)), L::sub(load3(vxj), L::cross(load3(wxj), rjn)));
    const V3 vrel_d = L::sub(L::add(load3(pvxi), L::cross(wpi, rin)), L::sub(load3(pvxj), L::cross(wpj, rjn)));
    const V3 wrel_d = L::sub(wpi, wpj);
    const B Rstar = B(1.0) / (B(1.0) / Rib + B(1.0) / Rjb);
    const B mstar = B(1.0) / (load(imi) + load(imj));

    // Hertz normal part.
    const B contact_radius = xsimd::sqrt(Rstar * overlap);
    const B fn_elastic = B(4.0 / 3.0) * load(Estar) * contact_radius * overlap;
    // EDEM damping part.
    const B damping = B(-2.0 * sqrt_5_6) * load(beta) * xsimd::sqrt(contact_radius * mstar);
    B fn = fn_elastic + damping * load(sqrt_2E) * L::dot(vrel_d, n);
    if (a.tensile == TensileDamping::clip) fn = xsimd::select(fn < zero, zero, fn);
    const B tangential_damping = damping * load(sqrt_8G);

    // Mindlin tangential part with the Coulomb cap on the elastic normal force.
    const B St = B(8.0) * load(Gstar) * contact_radius;
    const V3 vt = L::sub(vrel, L::scale(n, L::dot(vrel, n)));
    const V3 vt_d = L::sub(vrel_d, L::scale(n, L::dot(vrel_d, n)));
    V3 history = L::into_tangent_plane(load3(hx), n);
    V3 ft;
    if constexpr (Spring == TangentialSpring::total_displacement) {
      history = L::add(history, L::scale(vt, dt));
      ft = L::sub(L::scale(history, L::negate(St)), L::scale(vt_d, tangential_damping));
    } else {
      history = L::sub(history, L::scale(L::scale(vt, St), dt));
      ft = L::sub(history, L::scale(vt_d, tangential_damping));
    }
    const B limit = load(mu) * fn_elastic;
    const B mag2 = L::dot(ft, ft);
    const auto slides = !(mag2 <= limit * limit);
    const V3 capped = L::scale(ft, limit / xsimd::sqrt(mag2));
    ft = L::select(slides, capped, ft);
    if constexpr (Spring == TangentialSpring::total_displacement)
      history = L::select(slides, L::divide(L::negate(capped), St), history);
    else
      history = L::select(slides, capped, history);

    // Constant-torque rolling part.
    const B mu_rb = load(mu_r);
    const V3 roll = L::sub(wrel_d, L::scale(n, L::dot(wrel_d, n)));
    const B speed = xsimd::sqrt(L::dot(roll, roll));
    const auto rolls = (mu_rb > zero) & (fn > zero) & (speed > zero);
    const V3 rolling = L::select(rolls, L::scale(roll, L::negate(mu_rb) * Rstar * fn / speed), V3{zero, zero, zero});

    // Force on i and the torques of the tangential force about each centre, plus the rolling moment.
    L::store3(history, out, oh);
    L::store3(L::sub(ft, L::scale(n, fn)), out, of);
    L::store3(L::add(L::cross(rin, ft), rolling), out, oti);
    L::store3(L::sub(L::cross(rjn, ft), rolling), out, otj);
    for (std::size_t l = 0; l < m; ++l) {
      const std::size_t c = pair[l];
      a.touching[c] = 1;
      for (std::size_t q = 0; q < 3; ++q) {
        a.history[3 * c + q] = out[oh + q][l];
        a.f[3 * c + q] = out[of + q][l];
        a.t_i[3 * c + q] = out[oti + q][l];
        a.t_j[3 * c + q] = out[otj + q][l];
      }
    }
  }
}

}  // namespace dem::contact_simd

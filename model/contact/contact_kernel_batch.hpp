#pragma once
// The contact passes of the Hertz-Mindlin laws, sphere-sphere and sphere-wall, on one SIMD batch of
// touching contacts at a time, for the instruction set Arch; included only by the per-instruction-set sources
// contact_kernel_<arch>.cpp, each compiled with its own flags and with -ffp-contract=off. Each line is
// the scalar expression it stands for, with its operations in the same order, so that every lane rounds
// exactly as the scalar pass does (core/simd_lanes.hpp):
//   the contact state       integrate/contact_pass.hpp (pair_state, wall_state)
//   Hertz normal            contact/parts/hertz_normal.hpp        a = sqrt(R* dn), Fn = 4/3 E* a dn
//   EDEM damping            contact/parts/edem_damping.hpp        d = -2 sqrt(5/6) beta sqrt(a m*)
//   Mindlin tangential      contact/parts/mindlin_tangential.hpp  St = 8 G* a, Coulomb cap mu Fn_elastic
//   constant-torque rolling contact/parts/rolling.hpp             M = -mu_r R* Fn w_r/|w_r|
//   torques                 integrate/contact_pass.hpp
// A branch of the scalar law is a select of both sides here; the side not taken may divide by zero in
// its lane and is discarded.
#include <cstddef>  // offsetof
#include <cstdint>

#include "contact/contact_kernel.hpp"
#include "core/simd_lanes.hpp"

namespace dem::contact_simd {

// A contact's state in lanes (pair_state, wall_state) and what the law gives: the total normal force,
// the tangential force and the rolling moment on body i, the advanced history.
template <class L>
struct State {
  typename L::B overlap;
  typename L::V3 n, vrel, vrel_d, wrel_d;  // vrel_d, wrel_d: predicted end-of-step (ContactState)
  typename L::B Rstar, mstar;
};
template <class L>
struct Law {
  typename L::B fn;
  typename L::V3 ft, rolling, history;
};

// The law of hertz_mindlin.hpp, part by part. param(offsetof(PairParams, field)) gathers a field of the
// lanes' pair parameters; stored is the history of the step before.
template <class L, TangentialSpring Spring, class Param>
[[gnu::always_inline]] inline Law<L> hertz_mindlin(const State<L>& s, const Param& param, const typename L::V3& stored, double step,
                     TensileDamping tensile) {
  using B = typename L::B;
  using V3 = typename L::V3;
  const B dt(step), zero(0.0);
  // Hertz normal part.
  const B Estar = param(offsetof(PairParams, Estar));
  const B contact_radius = xsimd::sqrt(s.Rstar * s.overlap);
  const B fn_elastic = B(4.0 / 3.0) * Estar * contact_radius * s.overlap;
  // EDEM damping part.
  const B beta = param(offsetof(PairParams, beta));
  const B sqrt_2Estar = param(offsetof(PairParams, sqrt_2Estar)), sqrt_8Gstar = param(offsetof(PairParams, sqrt_8Gstar));
  const B damping = B(-2.0 * sqrt_5_6) * beta * xsimd::sqrt(contact_radius * s.mstar);
  B fn = fn_elastic + damping * sqrt_2Estar * L::dot(s.vrel_d, s.n);
  if (tensile == TensileDamping::clip) fn = xsimd::select(fn < zero, zero, fn);
  const B tangential_damping = damping * sqrt_8Gstar;

  // Mindlin tangential part with the Coulomb cap on the elastic normal force.
  const B Gstar = param(offsetof(PairParams, Gstar));
  const B St = B(8.0) * Gstar * contact_radius;
  const V3 vt = L::sub(s.vrel, L::scale(s.n, L::dot(s.vrel, s.n)));
  const V3 vt_d = L::sub(s.vrel_d, L::scale(s.n, L::dot(s.vrel_d, s.n)));
  V3 history = L::into_tangent_plane(stored, s.n);
  V3 ft;
  if constexpr (Spring == TangentialSpring::total_displacement) {
    history = L::add(history, L::scale(vt, dt));
    ft = L::sub(L::scale(history, L::negate(St)), L::scale(vt_d, tangential_damping));
  } else {
    history = L::sub(history, L::scale(L::scale(vt, St), dt));
    ft = L::sub(history, L::scale(vt_d, tangential_damping));
  }
  const B mu = param(offsetof(PairParams, mu));
  const B limit = mu * fn_elastic;
  const B mag2 = L::dot(ft, ft);
  const auto slides = !(mag2 <= limit * limit);
  const V3 capped = L::scale(ft, limit / xsimd::sqrt(mag2));
  ft = L::select(slides, capped, ft);
  if constexpr (Spring == TangentialSpring::total_displacement)
    history = L::select(slides, L::divide(L::negate(capped), St), history);
  else
    history = L::select(slides, capped, history);

  // Constant-torque rolling part.
  const B mu_r = param(offsetof(PairParams, mu_r));
  const V3 roll = L::sub(s.wrel_d, L::scale(s.n, L::dot(s.wrel_d, s.n)));
  const B speed = xsimd::sqrt(L::dot(roll, roll));
  const auto rolls = (mu_r > zero) & (fn > zero) & (speed > zero);
  const V3 rolling = L::select(rolls, L::scale(roll, L::negate(mu_r) * s.Rstar * fn / speed), V3{zero, zero, zero});
  return {fn, ft, rolling, history};
}

template <class Arch, TangentialSpring Spring>
void run(const PairArrays& a, std::size_t begin, std::size_t end) {
  using L = simd::Lanes<Arch>;
  using B = typename L::B;
  using V3 = typename L::V3;
  constexpr std::size_t W = L::W;
  // Lane indices of one batch, in doubles from each array's start: sphere i and j (per sphere and per
  // vector), the pair (per vector), the material pair's PairParams.
  alignas(64) std::int64_t lane_i[W], lane_j[W], lane_i3[W], lane_j3[W], lane_k3[W], lane_p[W];
  std::size_t pair[W];
  static_assert(sizeof(PairParams) % sizeof(double) == 0);
  constexpr std::int64_t params_stride = sizeof(PairParams) / sizeof(double);
  auto param = [&](std::size_t byte_offset) {
    return L::gather(reinterpret_cast<const double*>(a.params) + byte_offset / sizeof(double), lane_p);
  };

  std::size_t k = begin;
  while (k < end) {
    // Up to W touching pairs; a partial batch repeats its first pair in the spare lanes (discarded).
    std::size_t m = 0;
    for (; k < end && m < W; ++k) {
      const std::uint32_t i = a.pair[2 * k], j = a.pair[2 * k + 1];
      const double dx = a.x[3 * j] - a.x[3 * i], dy = a.x[3 * j + 1] - a.x[3 * i + 1], dz = a.x[3 * j + 2] - a.x[3 * i + 2];
      const double reach = a.radius[i] + a.radius[j];
      if (dx * dx + dy * dy + dz * dz >= reach * reach) {  // spheres_touch (integrate/contact_pass.hpp)
        if (a.touching[k]) {  // the contact just ended (the history of a pair apart is zero)
          a.touching[k] = 0;
          const std::size_t o = 3 * (k - a.out_begin);
          for (std::size_t q = 0; q < 3; ++q) a.history[3 * k + q] = a.f[o + q] = a.t_i[o + q] = a.t_j[o + q] = 0.0;
        }
        continue;
      }
      pair[m++] = k;
    }
    if (m == 0) break;
    for (std::size_t l = 0; l < W; ++l) {
      const std::size_t c = pair[l < m ? l : 0], i = a.pair[2 * c], j = a.pair[2 * c + 1];
      lane_i[l] = static_cast<std::int64_t>(i);
      lane_j[l] = static_cast<std::int64_t>(j);
      lane_i3[l] = 3 * lane_i[l];
      lane_j3[l] = 3 * lane_j[l];
      lane_k3[l] = static_cast<std::int64_t>(3 * c);
      lane_p[l] = params_stride * static_cast<std::int64_t>(static_cast<std::size_t>(a.material[i]) * a.materials + a.material[j]);
    }
    // The contact state (pair_state); each input is gathered where it is first used.
    const V3 d = L::sub(L::gather3(a.x, lane_j3), L::gather3(a.x, lane_i3));
    const B dist = xsimd::sqrt(L::dot(d, d));
    const B Ri = L::gather(a.radius, lane_i), Rj = L::gather(a.radius, lane_j);
    const B overlap = Ri + Rj - dist;
    const V3 n = L::divide(d, dist);
    const B half = B(0.5) * overlap;
    const V3 rin = L::scale(n, Ri - half), rjn = L::scale(n, Rj - half);
    const V3 wpi = L::gather3(a.w_pred, lane_i3), wpj = L::gather3(a.w_pred, lane_j3);
    const V3 vi = L::gather3(a.v, lane_i3), wi = L::gather3(a.w, lane_i3);
    const V3 vj = L::gather3(a.v, lane_j3), wj = L::gather3(a.w, lane_j3);
    const V3 vrel = L::sub(L::add(vi, L::cross(wi, rin)), L::sub(vj, L::cross(wj, rjn)));
    const V3 vpi = L::gather3(a.v_pred, lane_i3), vpj = L::gather3(a.v_pred, lane_j3);
    const V3 vrel_d = L::sub(L::add(vpi, L::cross(wpi, rin)), L::sub(vpj, L::cross(wpj, rjn)));
    const V3 wrel_d = L::sub(wpi, wpj);
    const B Rstar = B(1.0) / (B(1.0) / Ri + B(1.0) / Rj);
    const B inv_mi = L::gather(a.inv_mass, lane_i), inv_mj = L::gather(a.inv_mass, lane_j);
    const B mstar = B(1.0) / (inv_mi + inv_mj);

    const Law<L> law = hertz_mindlin<L, Spring>(
        {overlap, n, vrel, vrel_d, wrel_d, Rstar, mstar}, param, L::gather3(a.history, lane_k3), a.dt, a.tensile);

    // Force on i and the torques of the tangential force about each centre, plus the rolling moment.
    // Rows of out: history, force on i, torque on i, torque on j (three each); written back for the m
    // touching pairs of the batch only.
    alignas(64) double out[12][W];
    L::store3(law.history, out, 0);
    L::store3(L::sub(law.ft, L::scale(n, law.fn)), out, 3);
    L::store3(L::add(L::cross(rin, law.ft), law.rolling), out, 6);
    L::store3(L::sub(L::cross(rjn, law.ft), law.rolling), out, 9);
    for (std::size_t l = 0; l < m; ++l) {
      const std::size_t c = pair[l], o = 3 * (c - a.out_begin);
      a.touching[c] = 1;
      for (std::size_t q = 0; q < 3; ++q) {
        a.history[3 * c + q] = out[q][l];
        a.f[o + q] = out[3 + q][l];
        a.t_i[o + q] = out[6 + q][l];
        a.t_j[o + q] = out[9 + q][l];
      }
    }
  }
}

// The sphere-wall touches: the wall is the limit of a huge, rigid, heavy sphere (wall_state).
template <class Arch, TangentialSpring Spring>
void run_walls(const WallTouchArrays& a, std::size_t begin, std::size_t end) {
  using L = simd::Lanes<Arch>;
  using B = typename L::B;
  using V3 = typename L::V3;
  constexpr std::size_t W = L::W;
  // Lane indices of one batch, in doubles from each array's start: the particle (per particle and per
  // vector), the slot (per vector), the entry (per entry and per vector), the wall (per vector), the pair
  // parameters.
  alignas(64) std::int64_t lane_i[W], lane_i3[W], lane_s3[W], lane_e[W], lane_e3[W], lane_w3[W], lane_p[W];
  constexpr std::int64_t params_stride = sizeof(PairParams) / sizeof(double);
  auto param = [&](std::size_t byte_offset) {
    return L::gather(reinterpret_cast<const double*>(a.params) + byte_offset / sizeof(double), lane_p);
  };
  for (std::size_t t = begin; t < end; t += W) {
    // A partial batch repeats its first touch in the spare lanes (discarded).
    const std::size_t m = end - t < W ? end - t : W;
    for (std::size_t l = 0; l < W; ++l) {
      const std::size_t touch = t + (l < m ? l : 0), slot = a.slot[touch], i = slot / a.walls, w = slot % a.walls;
      lane_i[l] = static_cast<std::int64_t>(i);
      lane_i3[l] = 3 * lane_i[l];
      lane_s3[l] = static_cast<std::int64_t>(3 * slot);
      lane_e[l] = static_cast<std::int64_t>(a.entry[touch]);
      lane_e3[l] = 3 * lane_e[l];
      lane_w3[l] = static_cast<std::int64_t>(3 * w);
      lane_p[l] = params_stride * static_cast<std::int64_t>(static_cast<std::size_t>(a.material[i]) * a.materials +
                                                            a.wall_material[w]);
    }
    // The contact state (wall_state): R* = R, m* = m, lever arm R - overlap/2.
    const B overlap = L::gather(a.overlap, lane_e);
    const V3 n = L::gather3(a.normal, lane_e3);
    const B R = L::gather(a.radius, lane_i);
    const V3 lever = L::scale(n, R - B(0.5) * overlap);
    const V3 wall_v = L::gather3(a.wall_velocity, lane_w3);
    const V3 wp = L::gather3(a.w_pred, lane_i3);
    const V3 vrel = L::sub(L::add(L::gather3(a.v, lane_i3), L::cross(L::gather3(a.w, lane_i3), lever)), wall_v);
    const V3 vrel_d = L::sub(L::add(L::gather3(a.v_pred, lane_i3), L::cross(wp, lever)), wall_v);
    const Law<L> law = hertz_mindlin<L, Spring>({overlap, n, vrel, vrel_d, wp, R, L::gather(a.mass, lane_i)}, param,
                                                L::gather3(a.history, lane_s3), a.dt, a.tensile);

    // Rows of out: history, force, torque (three each); written back for the m touches only.
    alignas(64) double out[9][W];
    L::store3(law.history, out, 0);
    L::store3(L::sub(law.ft, L::scale(n, law.fn)), out, 3);
    L::store3(L::add(L::cross(lever, law.ft), law.rolling), out, 6);
    for (std::size_t l = 0; l < m; ++l) {
      const std::size_t s3 = static_cast<std::size_t>(lane_s3[l]), e3 = static_cast<std::size_t>(lane_e3[l]);
      for (std::size_t q = 0; q < 3; ++q) {
        a.history[s3 + q] = out[q][l];
        a.f[s3 + q] = out[3 + q][l];
        a.t[e3 + q] = out[6 + q][l];
      }
    }
  }
}

}  // namespace dem::contact_simd

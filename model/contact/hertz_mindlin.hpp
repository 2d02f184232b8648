#pragma once
// EDEM "Hertz-Mindlin (no slip)" contact law (docs/theory.md, the contact model; EDEM 2.7 theory reference; Mindlin 1949,
// Tsuji et al. 1992):
//   Fn  = 4/3 E* sqrt(R*) dn^{3/2},          Sn = 2 E* sqrt(R* dn)
//   Fnd = -2 sqrt(5/6) beta sqrt(Sn m*) vn
//   Ft  = -St dt_vec,   St = 8 G* sqrt(R* dn),  dt_vec = tangential displacement since first touch
//   Ftd = -2 sqrt(5/6) beta sqrt(St m*) vt
//   |Ft + Ftd| <= mu Fn           (Coulomb on the elastic normal force, see coulomb_cap; when sliding
//                                  the stored displacement is rescaled)
// The history is the tangential displacement dt_vec, turned into the current tangent plane each step.
#include <cmath>
#include <string_view>

#include "contact/contact_law.hpp"

namespace dem {

// Shared pieces of the Hertz-Mindlin family.
namespace hertz {
inline double normal_elastic(double Estar, double Rstar, double overlap) {
  return 4.0 / 3.0 * Estar * std::sqrt(Rstar) * overlap * std::sqrt(overlap);
}
// Strain energy stored by the Hertz normal force: int_0^delta F dd = 8/15 E* sqrt(R*) delta^{5/2}.
inline double normal_energy(double Estar, double Rstar, double overlap) {
  return 8.0 / 15.0 * Estar * std::sqrt(Rstar) * overlap * overlap * std::sqrt(overlap);
}
// The per-contact quantities every Hertz-Mindlin variant needs, with two square roots: the contact
// radius a = sqrt(R* dn) gives Fn = 4/3 E* a dn, Sn = 2 E* a, St = 8 G* a, and sqrt(a m*) gives both
// damping coefficients 2 sqrt(5/6) |beta| sqrt(S m*) = 2 sqrt(5/6) |beta| sqrt(2 E*) sqrt(a m*) (normal)
// and ... sqrt(8 G*) sqrt(a m*) (tangential).
struct HertzTerms {
  double fn_elastic, fn, St, damp_t;  // elastic and total normal force, St, tangential damping coefficient
};
[[gnu::always_inline]] inline HertzTerms hertz_terms(const PairParams& p, const ContactState& s, TensileDamping tensile) {
  const double a = std::sqrt(s.Rstar * s.overlap);
  const double d = -2.0 * sqrt_5_6 * p.beta * std::sqrt(a * s.mstar);
  HertzTerms t;
  t.fn_elastic = 4.0 / 3.0 * p.Estar * a * s.overlap;
  t.fn = t.fn_elastic + d * p.sqrt_2Estar * s.vrel_damping.dot(s.n);
  if (tensile == TensileDamping::clip && t.fn < 0.0) t.fn = 0.0;
  t.St = 8.0 * p.Gstar * a;
  t.damp_t = d * p.sqrt_8Gstar;
  return t;
}
// Coulomb cap |Ft| <= mu Fn_elastic; returns true when the contact slides.
// The cap uses the elastic normal force: the damping force depends on the overlap only through Sn(dn),
// so its impulse over a contact that starts and ends at dn = 0 is zero, and capping with the elastic
// force makes the sliding impulse exactly mu times the normal impulse, as in rigid-body impact theory
// (Chung & Ooi tests 4-8). Capping with the total force (LIGGGHTS, LAMMPS) instead lets the damping's
// compressive peak raise, and its tensile tail remove, friction: for e = 0.5 the tangential impulse
// then exceeds mu times the normal impulse by about 3 %.
inline bool coulomb_cap(Vec3& ft, double mu, double fn_elastic) {
  const double limit = mu * fn_elastic;
  const double mag2 = ft.squaredNorm();
  if (mag2 <= limit * limit) return false;
  ft *= limit / std::sqrt(mag2);
  return true;
}
}  // namespace hertz

struct HertzMindlinEDEM {
  static constexpr std::string_view name = "hertz_mindlin";
  static constexpr std::string_view description =
      "EDEM Hertz-Mindlin no-slip: total tangential displacement history, Ft = -St(dn) * delta_t";
  static constexpr TangentialSpring spring = TangentialSpring::total_displacement;
  TensileDamping tensile = TensileDamping::keep;

  [[gnu::always_inline]] ContactForce evaluate(const PairParams& p, const ContactState& s, ContactHistory& h) const {
    const hertz::HertzTerms t = hertz::hertz_terms(p, s, tensile);
    ContactForce out;
    out.normal = t.fn;
    const Vec3 vt = s.vrel - s.n * s.vrel.dot(s.n);
    const Vec3 vt_damping = s.vrel_damping - s.n * s.vrel_damping.dot(s.n);
    h.tangential = into_tangent_plane(h.tangential, s.n) + vt * s.dt;
    out.tangential = -t.St * h.tangential - t.damp_t * vt_damping;
    if (hertz::coulomb_cap(out.tangential, p.mu, t.fn_elastic))
      h.tangential = -out.tangential / t.St;  // the spring alone carries the sliding force
    return out;
  }
};

// Alternative: the incremental tangential-force form (e.g. Di Renzo & Di Maio 2005; LIGGGHTS/LAMMPS
// "history" variants): Ft_spring(t+dt) = Ft_spring(t) - St(dn) vt dt. It differs from the EDEM form
// when St changes while the contact sticks (loading/unloading at fixed tangential displacement):
// the stored force does not shrink when the overlap does. Same normal law, same damping and cap.
struct HertzMindlinIncremental {
  static constexpr std::string_view name = "hertz_mindlin_incremental";
  static constexpr std::string_view description =
      "Hertz-Mindlin with incremental tangential force, dFt = -St(dn) vt dt";
  static constexpr TangentialSpring spring = TangentialSpring::incremental_force;
  TensileDamping tensile = TensileDamping::keep;

  [[gnu::always_inline]] ContactForce evaluate(const PairParams& p, const ContactState& s, ContactHistory& h) const {
    const hertz::HertzTerms t = hertz::hertz_terms(p, s, tensile);
    ContactForce out;
    out.normal = t.fn;
    const Vec3 vt = s.vrel - s.n * s.vrel.dot(s.n);
    const Vec3 vt_damping = s.vrel_damping - s.n * s.vrel_damping.dot(s.n);
    h.tangential = into_tangent_plane(h.tangential, s.n) - t.St * vt * s.dt;  // stored spring force
    out.tangential = h.tangential - t.damp_t * vt_damping;
    if (hertz::coulomb_cap(out.tangential, p.mu, t.fn_elastic)) h.tangential = out.tangential;
    return out;
  }
};

}  // namespace dem

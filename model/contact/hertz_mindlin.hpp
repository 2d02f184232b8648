#pragma once
// EDEM "Hertz-Mindlin (no slip)" contact law (SPEC §1; EDEM 2.7 theory reference; Mindlin 1949,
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
inline double normal_stiffness(double Estar, double Rstar, double overlap) {
  return 2.0 * Estar * std::sqrt(Rstar * overlap);
}
inline double tangential_stiffness(double Gstar, double Rstar, double overlap) {
  return 8.0 * Gstar * std::sqrt(Rstar * overlap);
}
// Damping coefficient 2 sqrt(5/6) |beta| sqrt(S m*).
inline double damping_coefficient(double beta, double stiffness, double mstar) {
  return -2.0 * sqrt_5_6 * beta * std::sqrt(stiffness * mstar);
}
// Total normal force (elastic + damping), with the tensile damping tail kept or clipped at zero.
// The elastic part is returned through *elastic (it bounds the friction, see coulomb_cap).
inline double normal_force(const PairParams& p, const ContactState& s, TensileDamping tensile, double* elastic) {
  const double Sn = normal_stiffness(p.Estar, s.Rstar, s.overlap);
  const double vn = s.vrel_damping.dot(s.n);
  *elastic = normal_elastic(p.Estar, s.Rstar, s.overlap);
  double fn = *elastic + damping_coefficient(p.beta, Sn, s.mstar) * vn;
  if (tensile == TensileDamping::clip && fn < 0.0) fn = 0.0;
  return fn;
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
  TensileDamping tensile = TensileDamping::keep;

  ContactForce evaluate(const PairParams& p, const ContactState& s, ContactHistory& h) const {
    double elastic = 0.0;
    ContactForce out;
    out.normal = hertz::normal_force(p, s, tensile, &elastic);

    const Vec3 vt = s.vrel - s.n * s.vrel.dot(s.n);
    const Vec3 vt_damping = s.vrel_damping - s.n * s.vrel_damping.dot(s.n);
    h.tangential = into_tangent_plane(h.tangential, s.n) + vt * s.dt;
    const double St = hertz::tangential_stiffness(p.Gstar, s.Rstar, s.overlap);
    out.tangential = -St * h.tangential - hertz::damping_coefficient(p.beta, St, s.mstar) * vt_damping;
    if (hertz::coulomb_cap(out.tangential, p.mu, elastic))
      h.tangential = -out.tangential / St;  // the spring alone carries the sliding force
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
  TensileDamping tensile = TensileDamping::keep;

  ContactForce evaluate(const PairParams& p, const ContactState& s, ContactHistory& h) const {
    double elastic = 0.0;
    ContactForce out;
    out.normal = hertz::normal_force(p, s, tensile, &elastic);

    const Vec3 vt = s.vrel - s.n * s.vrel.dot(s.n);
    const Vec3 vt_damping = s.vrel_damping - s.n * s.vrel_damping.dot(s.n);
    const double St = hertz::tangential_stiffness(p.Gstar, s.Rstar, s.overlap);
    h.tangential = into_tangent_plane(h.tangential, s.n) - St * vt * s.dt;  // stored spring force
    out.tangential = h.tangential - hertz::damping_coefficient(p.beta, St, s.mstar) * vt_damping;
    if (hertz::coulomb_cap(out.tangential, p.mu, elastic)) h.tangential = out.tangential;
    return out;
  }
};

}  // namespace dem

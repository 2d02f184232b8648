#pragma once
// Tangential parts: Mindlin's no-slip stiffness St = 8 G* a (Mindlin 1949; a from the Hertz part),
// the EDEM damping coefficient, and the Coulomb cap on the elastic normal force. The two parts differ
// in what the history holds (docs/theory.md, tangential history):
//   MindlinTotalDisplacement: xi, the tangential displacement since first touch; Ft = -St(dn) xi
//     (EDEM "Hertz-Mindlin (no slip)");
//   MindlinIncrementalForce:  the spring force itself; dFt = -St(dn) vt dt (Di Renzo & Di Maio 2005;
//     the LIGGGHTS/LAMMPS "history" variants).
// Both turn the history into the current tangent plane each step (keeping its length).
//
// Coulomb cap |Ft| <= mu Fn_elastic. It uses the elastic normal force: the damping force depends on the
// overlap only through Sn(dn), so its impulse over a contact that starts and ends at dn = 0 is zero, and
// capping with the elastic force makes the sliding impulse exactly mu times the normal impulse, as in
// rigid-body impact theory (Chung & Ooi tests 4-8). Capping with the total force (LIGGGHTS, LAMMPS)
// instead lets the damping's compressive peak raise, and its tensile tail remove, friction: for e = 0.5
// the tangential impulse then exceeds mu times the normal impulse by about 3 %.
#include <cmath>

#include "contact/contact_law.hpp"
#include "contact/parts/hertz_normal.hpp"
#include "contact/parts/part.hpp"

namespace dem {

namespace mindlin {
inline constexpr std::array parameters{
    PartParameter{"contact.friction_particle", "-", 0.0, 10.0, "Coulomb coefficient mu between particles"},
    PartParameter{"contact.friction_wall", "-", 0.0, 10.0, "Coulomb coefficient mu between a particle and a wall"}};

// Mindlin's no-slip tangential stiffness St = 8 G* a.
[[gnu::always_inline]] inline double stiffness(const PairParams& p, const HertzNormal::Terms& n) {
  return 8.0 * p.Gstar * n.a;
}
// What both tangential parts need of a contact: St and the tangential relative velocity, half-step
// (it moves the history) and predicted end-of-step (it is damped; ContactState).
struct TangentialMotion {
  double St;
  Vec3 vt, vt_damping;
};
[[gnu::always_inline]] inline TangentialMotion tangential_motion(const PairParams& p, const ContactState& s,
                                                                const HertzNormal::Terms& n) {
  return {stiffness(p, n), s.vrel - s.n * s.vrel.dot(s.n), s.vrel_damping - s.n * s.vrel_damping.dot(s.n)};
}
// Caps ft at mu fn_elastic; returns true when the contact slides.
inline bool coulomb_cap(Vec3& ft, double mu, double fn_elastic) {
  const double limit = mu * fn_elastic;
  const double mag2 = ft.squaredNorm();
  if (mag2 <= limit * limit) return false;
  ft *= limit / std::sqrt(mag2);
  return true;
}
}  // namespace mindlin

struct MindlinTotalDisplacement {
  static constexpr std::string_view name = "mindlin_total_displacement";
  static constexpr std::array parameters = mindlin::parameters;
  static constexpr std::size_t history_doubles = 3;  // xi
  static constexpr TangentialSpring spring = TangentialSpring::total_displacement;

  // The tangential force on i with the damping part's coefficient d.tangential; updates xi (rescaled to
  // -Ft/St while sliding: the spring alone carries the sliding force).
  template <class DampingTerms>
  [[gnu::always_inline]] static Vec3 force(const PairParams& p, const ContactState& s, const HertzNormal::Terms& n,
                                           const DampingTerms& d, ContactHistory& h) {
    const mindlin::TangentialMotion m = mindlin::tangential_motion(p, s, n);
    h.tangential = into_tangent_plane(h.tangential, s.n) + m.vt * s.dt;
    Vec3 ft = -m.St * h.tangential - d.tangential * m.vt_damping;
    if (mindlin::coulomb_cap(ft, p.mu, n.fn_elastic)) h.tangential = -ft / m.St;
    return ft;
  }
  // Energy in the spring at the current stiffness: 1/2 St |xi|^2.
  static double energy(const PairParams& p, const HertzNormal::Terms& n, const ContactHistory& h) {
    return 0.5 * mindlin::stiffness(p, n) * h.tangential.squaredNorm();
  }
};

struct MindlinIncrementalForce {
  static constexpr std::string_view name = "mindlin_incremental_force";
  static constexpr std::array parameters = mindlin::parameters;
  static constexpr std::size_t history_doubles = 3;  // the spring force
  static constexpr TangentialSpring spring = TangentialSpring::incremental_force;

  template <class DampingTerms>
  [[gnu::always_inline]] static Vec3 force(const PairParams& p, const ContactState& s, const HertzNormal::Terms& n,
                                           const DampingTerms& d, ContactHistory& h) {
    const mindlin::TangentialMotion m = mindlin::tangential_motion(p, s, n);
    h.tangential = into_tangent_plane(h.tangential, s.n) - m.St * m.vt * s.dt;
    Vec3 ft = h.tangential - d.tangential * m.vt_damping;
    if (mindlin::coulomb_cap(ft, p.mu, n.fn_elastic)) h.tangential = ft;
    return ft;
  }
  // Energy in the spring at the current stiffness: |Fs|^2 / (2 St).
  static double energy(const PairParams& p, const HertzNormal::Terms& n, const ContactHistory& h) {
    const double St = mindlin::stiffness(p, n);
    return St > 0.0 ? h.tangential.squaredNorm() / (2.0 * St) : 0.0;
  }
};

}  // namespace dem

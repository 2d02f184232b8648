#pragma once
// Damping part: the EDEM form of Tsuji et al. (1992) (EDEM 2.7 theory reference),
//   Fnd = -2 sqrt(5/6) beta sqrt(Sn m*) vn,   Ftd = -2 sqrt(5/6) beta sqrt(St m*) vt,
// beta = ln e / sqrt(ln^2 e + pi^2), with the Hertz-Mindlin stiffnesses Sn = 2 E* a and St = 8 G* a, so
// that sqrt(S m*) = sqrt(2 E*) sqrt(a m*) (normal) and sqrt(8 G*) sqrt(a m*) (tangential): one square
// root gives both coefficients. The velocities are the predicted end-of-step ones (ContactState).
// TensileDamping::clip sets a negative total normal force to zero (docs/theory.md, the contact model).
#include "contact/contact_law.hpp"
#include "contact/parts/hertz_normal.hpp"
#include "contact/parts/part.hpp"

namespace dem {

struct EdemDamping {
  static constexpr std::string_view name = "edem_tsuji";
  static constexpr std::array parameters{
      PartParameter{"contact.restitution", "-", 0.0, 1.0, "coefficient of restitution e, gives beta"}};
  static constexpr std::size_t history_doubles = 0;

  struct Terms {
    double fn;         // total normal force, elastic + damping (clipped if asked) [N]
    double tangential; // tangential damping coefficient 2 sqrt(5/6) |beta| sqrt(St m*) [N s/m]
  };
  [[gnu::always_inline]] static Terms terms(const PairParams& p, const ContactState& s, const HertzNormal::Terms& n,
                                            TensileDamping tensile) {
    const double d = -2.0 * sqrt_5_6 * p.beta * std::sqrt(n.a * s.mstar);
    Terms t;
    t.fn = n.fn_elastic + d * p.sqrt_2Estar * s.vrel_damping.dot(s.n);
    if (tensile == TensileDamping::clip && t.fn < 0.0) t.fn = 0.0;
    t.tangential = d * p.sqrt_8Gstar;
    return t;
  }
};

}  // namespace dem

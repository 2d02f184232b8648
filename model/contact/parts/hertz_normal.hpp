#pragma once
// Normal part: Hertz's elastic sphere contact (Hertz 1882; Johnson 1985, ch. 4).
//   a = sqrt(R* dn) (contact radius),  Fn = 4/3 E* a dn,  Sn = dFn/ddn = 2 E* a,
//   stored energy int_0^dn Fn = 8/15 E* sqrt(R*) dn^{5/2}.
// The damping and tangential parts of the Hertz-Mindlin family take a from here (their stiffnesses
// are proportional to it), so one square root per contact serves all three.
#include <cmath>

#include "contact/contact_law.hpp"
#include "contact/parts/part.hpp"

namespace dem {

struct HertzNormal {
  static constexpr std::string_view name = "hertz";
  static constexpr std::array parameters{
      PartParameter{"material.shear_modulus", "Pa", 0.0, 1e12, "G of the particles; E* mixes E = 2 G (1 + nu)"},
      PartParameter{"material.poisson_ratio", "-", -1.0, 0.5, "nu of the particles, in E* and G*"}};
  static constexpr std::size_t history_doubles = 0;

  struct Terms {
    double a;           // contact radius sqrt(R* dn) [m]
    double fn_elastic;  // 4/3 E* a dn [N]
  };
  [[gnu::always_inline]] static Terms terms(const PairParams& p, const ContactState& s) {
    const double a = std::sqrt(s.Rstar * s.overlap);
    return {a, 4.0 / 3.0 * p.Estar * a * s.overlap};
  }
  static double energy(const PairParams& p, const ContactState& s) {
    return 8.0 / 15.0 * p.Estar * std::sqrt(s.Rstar) * s.overlap * s.overlap * std::sqrt(s.overlap);
  }
};

}  // namespace dem

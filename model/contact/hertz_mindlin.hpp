#pragma once
// The registered laws: EDEM's "Hertz-Mindlin (no slip)" and its incremental-history variant, composed
// of the parts in parts/ (composed_law.hpp; docs/theory.md, the contact model; EDEM 2.7 theory
// reference; Mindlin 1949; Tsuji et al. 1992):
//   Fn  = 4/3 E* sqrt(R*) dn^{3/2},          Sn = 2 E* sqrt(R* dn)
//   Fnd = -2 sqrt(5/6) beta sqrt(Sn m*) vn
//   Ft  = -St xi,   St = 8 G* sqrt(R* dn)     (incremental: dFt = -St vt dt)
//   Ftd = -2 sqrt(5/6) beta sqrt(St m*) vt
//   |Ft + Ftd| <= mu Fn_elastic
//   M_roll = -mu_r R* Fn w_r/|w_r|            (Ai et al. 2011 type A; off at mu_r = 0, the paper's model)
// The two differ only in the tangential part, i.e. when St changes while the contact sticks.
#include <string_view>

#include "contact/composed_law.hpp"
#include "contact/parts/edem_damping.hpp"
#include "contact/parts/hertz_normal.hpp"
#include "contact/parts/mindlin_tangential.hpp"
#include "contact/parts/rolling.hpp"

namespace dem {

struct HertzMindlinEDEM : ComposedLaw<HertzNormal, EdemDamping, MindlinTotalDisplacement, ConstantTorqueRolling> {
  static constexpr std::string_view name = "hertz_mindlin";
  static constexpr std::string_view description =
      "EDEM Hertz-Mindlin no-slip: total tangential displacement history, Ft = -St(dn) * delta_t";
};

struct HertzMindlinIncremental
    : ComposedLaw<HertzNormal, EdemDamping, MindlinIncrementalForce, ConstantTorqueRolling> {
  static constexpr std::string_view name = "hertz_mindlin_incremental";
  static constexpr std::string_view description =
      "Hertz-Mindlin with incremental tangential force, dFt = -St(dn) vt dt";
};

}  // namespace dem

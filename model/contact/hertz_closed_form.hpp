#pragma once
// Closed forms of an elastic Hertz impact at normal approach speed v0 (Johnson 1985, §11.1; as
// quoted by Chung & Ooi 2011, eqs. 12-14):
//   delta_max = (15 m* v0^2 / (16 E* sqrt(R*)))^{2/5}
//   F_max     = 4/3 E* sqrt(R*) delta_max^{3/2}
//   t_c       = 2.86823 (m*^2 / (R* E*^2 v0))^{1/5}
#include <cmath>

namespace dem::hertz {

inline double impact_max_overlap(double Estar, double Rstar, double mstar, double v0) {
  return std::pow(15.0 * mstar * v0 * v0 / (16.0 * Estar * std::sqrt(Rstar)), 0.4);
}
inline double impact_max_force(double Estar, double Rstar, double mstar, double v0) {
  const double d = impact_max_overlap(Estar, Rstar, mstar, v0);
  return 4.0 / 3.0 * Estar * std::sqrt(Rstar) * d * std::sqrt(d);
}
inline double impact_duration(double Estar, double Rstar, double mstar, double v0) {
  return 2.86823 * std::pow(mstar * mstar / (Rstar * Estar * Estar * v0), 0.2);
}

}  // namespace dem::hertz

#include "analysis/mohr_coulomb.hpp"

#include <gsl/gsl_fit.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/vec.hpp"

namespace dem::analysis {

MohrCoulomb fit_mohr_coulomb(const std::vector<double>& N, const std::vector<double>& T, double area) {
  if (N.size() != T.size() || N.size() < 2)
    throw std::invalid_argument("Mohr-Coulomb fit needs at least two (normal load, peak) pairs");
  if (!(area > 0.0)) throw std::invalid_argument("Mohr-Coulomb fit: shear area must be > 0");
  if (*std::min_element(N.begin(), N.end()) == *std::max_element(N.begin(), N.end()))
    throw std::invalid_argument("Mohr-Coulomb fit needs at least two different normal loads");
  double c0, c1, cov00, cov01, cov11, sumsq;
  gsl_fit_linear(N.data(), 1, T.data(), 1, N.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  double mean = 0.0;
  for (double t : T) mean += t / T.size();
  double sst = 0.0;
  for (double t : T) sst += (t - mean) * (t - mean);
  MohrCoulomb m;
  m.intercept_N = c0;
  m.slope = c1;
  m.area_m2 = area;
  m.cohesion_Pa = c0 / area;
  m.friction_angle_deg = std::atan(c1) * 180.0 / pi;
  m.r_squared = sst > 0.0 ? 1.0 - sumsq / sst : 1.0;
  const bool dof = N.size() > 2;  // gsl's covariance uses sumsq/(n-2)
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.cohesion_se_Pa = dof ? std::sqrt(cov00) / area : nan;
  // d(phi)/d(slope) = 1/(1 + slope^2)
  m.friction_angle_se_deg = dof ? std::sqrt(cov11) / (1.0 + c1 * c1) * 180.0 / pi : nan;
  return m;
}

double circle_area(double d) { return pi * 0.25 * d * d; }

Peak find_peak(const std::vector<double>& x, const std::vector<double>& y, std::size_t window) {
  if (x.size() != y.size() || x.empty()) throw std::invalid_argument("find_peak: empty or mismatched curve");
  Peak p;
  const auto it = std::max_element(y.begin(), y.end());
  p.raw = *it;
  p.raw_at = x[static_cast<std::size_t>(it - y.begin())];
  const std::size_t w = std::max<std::size_t>(1, window), half = w / 2;
  p.smoothed = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < y.size(); ++k) {
    const std::size_t a = k >= half ? k - half : 0, b = std::min(y.size() - 1, k + half);
    double s = 0.0;
    for (std::size_t q = a; q <= b; ++q) s += y[q];
    s /= static_cast<double>(b - a + 1);
    if (s > p.smoothed) {
      p.smoothed = s;
      p.smoothed_at = x[k];
    }
  }
  return p;
}

}  // namespace dem::analysis

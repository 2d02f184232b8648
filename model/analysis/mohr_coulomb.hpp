#pragma once
// Mohr-Coulomb envelope from peak shear forces: T = c A + N tan(phi), fitted by ordinary least squares
// (Terzaghi 1943; the paper's Table 3), with the standard errors of intercept and slope.
#include <vector>

namespace dem::analysis {

struct MohrCoulomb {
  double intercept_N = 0.0, slope = 0.0;          // T = intercept + slope N
  double cohesion_Pa = 0.0, friction_angle_deg = 0.0;
  double r_squared = 0.0;
  double cohesion_se_Pa = 0.0, friction_angle_se_deg = 0.0;  // NaN with two points (no residual dof)
  double area_m2 = 0.0;
};

// Needs at least two distinct normal loads; throws std::invalid_argument otherwise.
MohrCoulomb fit_mohr_coulomb(const std::vector<double>& normal_N, const std::vector<double>& peak_N, double area_m2);

// Shear area of a circular box of the given diameter.
double circle_area(double diameter_m);

// Peak of a curve: the raw maximum and the maximum of a centred moving average of `window` samples.
struct Peak {
  double raw = 0.0, raw_at = 0.0;            // value and abscissa
  double smoothed = 0.0, smoothed_at = 0.0;  // same after the moving average
};
Peak find_peak(const std::vector<double>& x, const std::vector<double>& y, std::size_t window);

}  // namespace dem::analysis

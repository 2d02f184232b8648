#pragma once
// A simulator with a closed form, so that a calibration's truth is exact: for packing s at load L the
// curve is F(x) = min(k x, P) with the initial gradient k = k_G G (1 + e_s) (1 + 0.002 L) and the peak
// P = (c0 + (tan_phi_per_mu mu) L + b R_B^2) (1 + e_s) (no bond term with bonds off), as the DEM's trends are (stiffer with G and
// the load, stronger with the bond radius and the friction); e_s is a fixed packing-to-packing
// scatter of the whole curve, g_s one of the initial gradient alone (k x (1 + g_s); 0 unless set). The
// dilation rises as dilatancy x x, the same for every packing; probe_noise multiplies a probe's peaks
// (a realisation's own noise, as the DEM's). Its sample is two bonded spheres whose contact radii overlap by du_s (the stretch allowance).
#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "bonds/bonds.hpp"
#include "calibration/calibration.hpp"

namespace dem::testing {

class ClosedFormSimulator : public calibration::Simulator {
 public:
  static constexpr double k_gradient = 0.01;  // [N/m per Pa]
  static constexpr double c0 = 20.0, tan_phi_per_mu = 0.5, b_bond = 4e7;  // [N], [-], [N/m^2]
  static constexpr double dilatancy = 0.02;                                // [m/m]
  std::function<double(unsigned)> scatter = [](unsigned seed) { return 0.03 * std::sin(1.7 * seed); };  // +-3 %
  std::function<double(unsigned)> stiffness_scatter = [](unsigned) { return 0.0; };
  std::function<double(unsigned)> stretch_allowance = [](unsigned) { return 1e-3; };  // du [m]
  // A probe's own realisation: its peaks times 1 + probe_noise(configuration) (0 unless set).
  std::function<double(const ShearBoxConfig&)> probe_noise = [](const ShearBoxConfig&) { return 0.0; };

  // A DEM-like envelope of a cohesionless bed (unset: the plain form): the slope stops rising at
  // mu = slope_saturation_mu while the intercept keeps rising by c0_per_mu x mu (interlocking).
  double slope_saturation_mu = 0.0, c0_per_mu = 0.0;  // [-], [N]
  // Coupling as in the DEM (unset: none): peaks x (G / 3 MPa)^peak_G_exponent, gradient x (mu /
  // 0.5)^gradient_mu_exponent.
  double peak_G_exponent = 0.0, gradient_mu_exponent = 0.0;

  // The closed form of the peak and of the initial gradient.
  double peak(const ShearBoxConfig& c, double L) const {
    const double R = c.bond.radius_is_factor ? c.bond.radius * c.radius_min : c.bond.radius;
    const double bonds = c.bonds_enabled ? b_bond * R * R : 0.0;  // a cohesionless soil: no bond term
    const double mu = c.friction_particle, mu_slope = slope_saturation_mu > 0.0 ? std::min(mu, slope_saturation_mu) : mu;
    return (c0 + c0_per_mu * mu + tan_phi_per_mu * mu_slope * L + bonds) * std::pow(c.soil.shear_modulus() / 3e6, peak_G_exponent) *
           (1.0 + scatter(c.seed)) * (1.0 + probe_noise(c));
  }
  double gradient(const ShearBoxConfig& c, double L) const {
    return k_gradient * c.soil.shear_modulus() * std::pow(c.friction_particle / 0.5, gradient_mu_exponent) * (1.0 + scatter(c.seed)) *
           (1.0 + stiffness_scatter(c.seed)) * (1.0 + 0.002 * L);
  }

  Sample sample(const ShearBoxConfig& c) override {
    Sample s;
    const int m = s.system.materials.add(c.soil);
    const double rc = 0.004;
    s.system.particles.add(Vec3::Zero(), 0.003, c.soil.density, m, Vec3::Zero(), Vec3::Zero(), rc);
    s.system.particles.add(Vec3(2.0 * rc - stretch_allowance(c.seed), 0, 0), 0.003, c.soil.density, m, Vec3::Zero(),
                           Vec3::Zero(), rc);
    add_bond(s.system.bonds, s.system.particles, 0, 1, c.bond);
    return s;
  }
  std::vector<std::vector<calibration::Curve>> shear(const std::vector<ShearBoxConfig>& packings,
                                                     const std::vector<double>& loads) override {
    std::vector<std::vector<calibration::Curve>> out;
    for (const auto& c : packings) {
      std::vector<calibration::Curve> per_load;
      for (double L : loads) {
        const double P = peak(c, L), k = gradient(c, L);
        calibration::Curve cv;
        for (int n = 0; n <= 400; ++n) {
          const double x = c.shear_distance * n / 400.0;
          cv.displacement_m.push_back(x);
          cv.shear_force_N.push_back(std::min(k * x, P));
          cv.dilation_m.push_back(dilatancy * x);
        }
        per_load.push_back(cv);
      }
      out.push_back(per_load);
      ++runs;
    }
    return out;
  }
  int runs = 0;
};

// Data "measured" on the closed form: the truth's peaks (and curves) at the loads.
inline calibration::Measured measured_from(ClosedFormSimulator& sim, const ShearBoxConfig& truth,
                                           const std::vector<double>& loads, bool curves) {
  calibration::Measured m;
  m.normal_loads_N = loads;
  const auto c = sim.shear({truth}, loads);
  for (std::size_t l = 0; l < loads.size(); ++l) {
    m.peak_shear_force_N.push_back(calibration::curve_peak(c[0][l], 1));
    if (curves) m.curves.push_back({loads[l], c[0][l].displacement_m, c[0][l].shear_force_N, {}});
  }
  return m;
}

}  // namespace dem::testing

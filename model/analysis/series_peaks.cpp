#include "analysis/series_peaks.hpp"

#include <cmath>

namespace dem::analysis {

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x / double(v.size());
  return s;
}

double sample_sd(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean_of(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size() - 1));
}

SeriesPeaks series_peaks(const std::vector<double>& loads, const std::vector<ShearResult>& results, std::size_t window,
                         double area_m2) {
  const std::size_t nload = loads.size(), nseed = nload ? results.size() / nload : 0;
  SeriesPeaks out;
  out.per_packing_N.assign(nload, {});
  for (std::size_t s = 0; s < nseed; ++s) {
    std::vector<Peak> row;
    std::vector<double> p_s;
    for (std::size_t l = 0; l < nload; ++l) {
      std::vector<double> x, y;
      for (const auto& q : results[s * nload + l].records) {
        x.push_back(q.shear_displacement_m);
        y.push_back(q.shear_force_N);
      }
      row.push_back(find_peak(x, y, window));
      out.per_packing_N[l].push_back(row.back().smoothed);
      p_s.push_back(row.back().smoothed);
    }
    out.per_test.push_back(row);
    if (nload >= 2) {
      const auto mc = fit_mohr_coulomb(loads, p_s, area_m2);
      out.cohesion_per_packing_Pa.push_back(mc.cohesion_Pa);
      out.friction_angle_per_packing_deg.push_back(mc.friction_angle_deg);
    }
  }
  for (std::size_t l = 0; l < nload; ++l) {
    out.mean_N.push_back(mean_of(out.per_packing_N[l]));
    out.sd_N.push_back(sample_sd(out.per_packing_N[l]));
  }
  out.fitted = nload >= 2;
  if (out.fitted) out.envelope = fit_mohr_coulomb(loads, out.mean_N, area_m2);
  return out;
}

}  // namespace dem::analysis

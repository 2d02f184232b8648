#pragma once
// The peaks of a shear series and their Mohr-Coulomb envelope: per test the maximum of the centred
// moving average of the shear force (find_peak); per load the mean and the sample sd over packings;
// the envelope fitted to the means, and once per packing (its spread is the packing-to-packing scatter).
#include <cstddef>
#include <vector>

#include "analysis/mohr_coulomb.hpp"
#include "experiments/shear_box.hpp"

namespace dem::analysis {

struct SeriesPeaks {
  std::vector<std::vector<Peak>> per_test;          // [packing][load]
  std::vector<std::vector<double>> per_packing_N;  // [load][packing]: the smoothed peaks
  std::vector<double> mean_N, sd_N;                // [load]
  bool fitted = false;                             // two loads or more
  MohrCoulomb envelope;                            // of the means
  std::vector<double> cohesion_per_packing_Pa, friction_angle_per_packing_deg;
};

// results[s * loads.size() + l]: the test of packing s at load l.
SeriesPeaks series_peaks(const std::vector<double>& loads, const std::vector<ShearResult>& results, std::size_t window,
                         double area_m2);

// Mean and sample standard deviation (0 for fewer than two values), as series_peaks computes them.
double mean_of(const std::vector<double>& v);
double sample_sd(const std::vector<double>& v);

}  // namespace dem::analysis

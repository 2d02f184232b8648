// Gated: the Mohr-Coulomb fit of the paper's Table 2 reproduces the paper's Table 3 fit (docs/validation.md) within 0.1 %.
#include <catch2/catch.hpp>

#include <cmath>

#include "analysis/mohr_coulomb.hpp"
#include "analysis/series_peaks.hpp"
#include "csv.hpp"
#include "paper_reference.hpp"

using namespace dem::analysis;

TEST_CASE("Mohr-Coulomb of the paper's Table 2 (docs/validation.md)", "[validation]") {
  auto t = validation::read_csv(std::string(SHEARBOX_DATA_DIR) + "/kotrocz2016/table2.csv");
  const auto& N = t["normal_load_N"];
  REQUIRE(N.size() == 3);
  const double d60 = circle_area(0.060), d64 = circle_area(0.064);
  const auto sim60 = fit_mohr_coulomb(N, t["simulated_peak_N"], d60);
  const auto soil60 = fit_mohr_coulomb(N, t["measured_peak_N"], d60);
  const auto sim64 = fit_mohr_coulomb(N, t["simulated_peak_N"], d64);
  const auto soil64 = fit_mohr_coulomb(N, t["measured_peak_N"], d64);
  CHECK(sim60.friction_angle_deg == Approx(17.057).epsilon(1e-3));
  CHECK(soil60.friction_angle_deg == Approx(18.200).epsilon(1e-3));
  CHECK(sim60.cohesion_Pa == Approx(3.821e4).epsilon(1e-3));
  CHECK(soil60.cohesion_Pa == Approx(3.658e4).epsilon(1e-3));
  CHECK(sim64.cohesion_Pa == Approx(3.358e4).epsilon(1e-3));
  CHECK(soil64.cohesion_Pa == Approx(3.215e4).epsilon(1e-3));
  CHECK(sim60.r_squared == Approx(0.9909).epsilon(1e-3));
  CHECK(soil60.r_squared == Approx(0.9369).epsilon(1e-3));
  CHECK(sim60.intercept_N == Approx(108.03).epsilon(1e-3));
  CHECK(soil60.intercept_N == Approx(103.42).epsilon(1e-3));
  // Three points leave one residual degree of freedom: standard errors exist and are positive.
  CHECK(sim60.cohesion_se_Pa > 0.0);
  CHECK(soil60.friction_angle_se_deg > 0.0);
  // The numbers the command line prints beside ours are the same as the data files.
  for (int k = 0; k < 3; ++k) {
    CHECK(N[k] == dem::paper::loads_N[k]);
    CHECK(t["simulated_peak_N"][k] == dem::paper::simulated_peak_N[k]);
    CHECK(t["measured_peak_N"][k] == dem::paper::measured_peak_N[k]);
  }
}

TEST_CASE("Mohr-Coulomb fit rejects what it cannot fit", "[validation]") {
  CHECK_THROWS(fit_mohr_coulomb({200.0}, {100.0}, 1e-3));
  CHECK_THROWS(fit_mohr_coulomb({200.0, 200.0}, {100.0, 110.0}, 1e-3));
  CHECK_THROWS(fit_mohr_coulomb({200.0, 400.0}, {100.0, 110.0}, 0.0));
  const auto two = fit_mohr_coulomb({200.0, 400.0}, {100.0, 150.0}, 1e-3);
  CHECK(two.slope == Approx(0.25));
  CHECK(std::isnan(two.cohesion_se_Pa));  // no residual degree of freedom with two points
}

TEST_CASE("peak finder: raw maximum and moving average", "[validation]") {
  const std::vector<double> x{0, 1, 2, 3, 4, 5, 6};
  const std::vector<double> y{0, 1, 5, 1, 2, 3, 2};
  const auto p = find_peak(x, y, 3);
  CHECK(p.raw == 5);
  CHECK(p.raw_at == 2);
  CHECK(p.smoothed == Approx(8.0 / 3.0));  // windows of 3: 2, 7/3, 8/3, 2, 7/3; the largest, (5 + 1 + 2) / 3, at x = 3
  CHECK(p.smoothed_at == 3);
}

TEST_CASE("series peaks: mean and sd over packings, envelope of the means and per packing", "[validation]") {
  // Packing s at load l: a triangle whose top is P[s][l] (window 1: the peak is that top). Results are
  // ordered [packing][load]; a mix-up of the order, an sd over n instead of n - 1, or the envelope
  // fitted to one packing instead of the means gives other numbers.
  const std::vector<double> loads{100, 300};
  const double P[2][2] = {{50, 110}, {58, 122}};
  std::vector<dem::ShearResult> results;
  for (int s = 0; s < 2; ++s)
    for (int l = 0; l < 2; ++l) {
      dem::ShearResult r;
      for (int k = 0; k <= 10; ++k) {
        dem::ShearRecord q{};
        q.shear_displacement_m = 1e-4 * k;
        q.shear_force_N = P[s][l] * (1.0 - std::abs(k - 4) / 6.0);
        r.records.push_back(q);
      }
      results.push_back(r);
    }
  const double area = 2e-3;
  const auto pk = series_peaks(loads, results, 1, area);
  REQUIRE(pk.mean_N.size() == 2);
  CHECK(pk.mean_N[0] == Approx(54.0));
  CHECK(pk.mean_N[1] == Approx(116.0));
  CHECK(pk.sd_N[0] == Approx(8.0 / std::sqrt(2.0)));
  CHECK(pk.sd_N[1] == Approx(12.0 / std::sqrt(2.0)));
  CHECK(pk.per_test[1][0].smoothed_at == Approx(4e-4));
  REQUIRE(pk.fitted);
  CHECK(pk.envelope.slope == Approx((116.0 - 54.0) / 200.0));
  CHECK(pk.envelope.cohesion_Pa == Approx((54.0 - 0.31 * 100.0) / area));
  REQUIRE(pk.cohesion_per_packing_Pa.size() == 2);
  CHECK(pk.cohesion_per_packing_Pa[0] == Approx((50.0 - 0.3 * 100.0) / area));
  CHECK(pk.cohesion_per_packing_Pa[1] == Approx((58.0 - 0.32 * 100.0) / area));
  CHECK(sample_sd({1.0}) == 0.0);
  CHECK_FALSE(series_peaks({100}, {results[0]}, 1, area).fitted);  // one load: no envelope
}

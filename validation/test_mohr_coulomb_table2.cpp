// Gated: the Mohr-Coulomb fit of the paper's Table 2 reproduces the paper's Table 3 fit (docs/validation.md) within 0.1 %.
#include <catch2/catch.hpp>

#include "analysis/mohr_coulomb.hpp"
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

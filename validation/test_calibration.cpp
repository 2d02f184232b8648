// The calibration procedure (model/calibration) end to end against the simulator with a closed form of
// closed_form_simulator.hpp, so that the truth is exact. The calibration must
// find G and R_B back from curves made with known values, report intervals that contain them, and
// reproduce the measured peaks; with peaks only it must keep the configured G and say so.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>

#include "calibration/calibration.hpp"
#include "closed_form_simulator.hpp"
#include "io/shear_config.hpp"
#include "io/toml_config.hpp"

using namespace dem;
using namespace dem::calibration;

using dem::testing::ClosedFormSimulator;
using dem::testing::measured_from;

TEST_CASE("calibration pieces: gradient, interval, stretch allowance", "[validation]") {
  CHECK(initial_gradient({0, 1e-4, 2e-4, 3e-4, 5e-3}, {0, 5, 10, 15, 1}, 1e-3) == Approx(5e4));
  // In log space: values e^-0.1, e^0, e^0.1 -> mean 0, sd 0.1; t(0.975, 2) = 4.3027 and sqrt(1 + 1/3).
  const Estimate e = estimate_over_packings({std::exp(-0.1), 1.0, std::exp(0.1)});
  CHECK(e.value == Approx(1.0));
  CHECK(std::log(e.hi) == Approx(0.1 * 4.3027 * std::sqrt(4.0 / 3.0)).epsilon(1e-4));
  CHECK(std::log(e.lo) == Approx(-0.1 * 4.3027 * std::sqrt(4.0 / 3.0)).epsilon(1e-4));
  ClosedFormSimulator sim;
  ShearBoxConfig c;
  CHECK(bond_stretch_allowance(sim.sample(c).system) == Approx(1e-3));
}

TEST_CASE("calibration recovers a known shear modulus and bond radius from curves", "[validation]") {
  ClosedFormSimulator sim;
  ShearBoxConfig truth;
  truth.shear_distance = 8e-3;
  truth.seed = 900;  // the truth's packing: not one the calibration uses
  truth.bond.radius = 1.7e-3;
  truth.soil.young_modulus = 2.0 * 4.1e6 * 1.3;  // G = 4.1 MPa
  const std::vector<double> loads{200, 400, 600};
  const Measured m = measured_from(sim, truth, loads, true);

  ShearBoxConfig base;  // Table 1: G = 2.88 MPa, R_B = 1.2 mm
  base.shear_distance = 8e-3;
  Options o;
  o.seeds = {101, 102, 103, 104};
  o.area_m2 = 3.217e-3;
  o.gradient_range_m = 1e-3;
  for (const std::string fit : {"least_squares", "one_load"}) {
    o.fit = fit;
    const Result r = calibrate(m, base, o, sim);
    INFO(fit);
    for (const auto& line : r.log) INFO(line);
    CHECK(r.shear_modulus_fitted);
    CHECK(r.shear_modulus_Pa.value == Approx(4.1e6).epsilon(0.05));
    CHECK(r.bond_radius_m.value == Approx(1.7e-3).epsilon(0.05));
    CHECK(r.shear_modulus_Pa.lo <= 4.1e6);
    CHECK(r.shear_modulus_Pa.hi >= 4.1e6);
    CHECK(r.bond_radius_m.lo <= 1.7e-3);
    CHECK(r.bond_radius_m.hi >= 1.7e-3);
    // ... and the intervals are informative: the +-3 % packing scatter, not the whole bracket.
    CHECK(r.shear_modulus_Pa.hi - r.shear_modulus_Pa.lo < 0.3 * 4.1e6);
    CHECK(r.bond_radius_m.hi - r.bond_radius_m.lo < 0.3 * 1.7e-3);
    CHECK(r.bond_radius_m.per_packing.size() == 4);
    CHECK(r.bond_shear_strength_Pa > 0.0);
    CHECK(r.bond_normal_strength_Pa == Approx(2.0 * r.bond_shear_strength_Pa));
    CHECK(r.bond_stiffness_Pa_m == Approx(r.bond_shear_strength_Pa / 1e-3));
    for (std::size_t l = 0; l < loads.size(); ++l) CHECK(r.simulated_peak_N[l] == Approx(m.peak_shear_force_N[l]).epsilon(0.05));
  }
}

TEST_CASE("calibration with peaks only keeps the configured shear modulus", "[validation]") {
  ClosedFormSimulator sim;
  ShearBoxConfig truth;
  truth.bond.radius = 2.2e-3;
  truth.seed = 900;
  const Measured m = measured_from(sim, truth, {200, 400, 600}, false);
  ShearBoxConfig base;
  Options o;
  o.area_m2 = 3.217e-3;
  o.seeds = {101, 102, 103};
  const Result r = calibrate(m, base, o, sim);
  CHECK_FALSE(r.shear_modulus_fitted);
  CHECK(r.shear_modulus_Pa.value == Approx(base.soil.shear_modulus()));
  CHECK(r.bond_radius_m.value == Approx(2.2e-3).epsilon(0.05));
  bool said = false;
  for (const auto& line : r.log) said = said || line.find("peaks only") != std::string::npos;
  CHECK(said);
}

TEST_CASE("step 5 by least squares brackets a minimum next to the end of the bond-radius range", "[validation]") {
  ClosedFormSimulator sim;
  ShearBoxConfig base;  // radius_min 2 mm: the bracket ends at 2 x 2 mm
  base.shear_distance = 0.03;  // long enough for the closed form's curves to reach peaks of ~800 N
  Options o;
  o.area_m2 = 3.217e-3;
  o.seeds = {101, 102};
  ShearBoxConfig truth = base;
  truth.seed = 900;
  truth.bond.radius = 3.8e-3;
  const Result r = calibrate(measured_from(sim, truth, {200, 400, 600}, false), base, o, sim);
  CHECK(r.bond_radius_m.value == Approx(3.8e-3).epsilon(0.05));
  // Every probe is kept, by radius, inside the bracket.
  REQUIRE(r.bond_radius_response.size() >= 3);
  for (std::size_t k = 1; k < r.bond_radius_response.size(); ++k)
    CHECK(r.bond_radius_response[k].bond_radius_m > r.bond_radius_response[k - 1].bond_radius_m);
  CHECK(r.bond_radius_response.back().bond_radius_m <= 4e-3 * (1 + 1e-12));
  // Beyond the end: refused, with the radius it reached.
  truth.bond.radius = 4.6e-3;
  CHECK_THROWS_WITH(calibrate(measured_from(sim, truth, {200, 400, 600}, false), base, o, sim),
                    Catch::Contains("end of the bond-radius bracket") && Catch::Contains("R_B = 0.004"));
}

TEST_CASE("leave-one-out refit of step 5 on its probes' peaks", "[validation]") {
  ClosedFormSimulator sim;
  ShearBoxConfig base, truth;
  truth.seed = 900;
  truth.bond.radius = 2.2e-3;
  const std::vector<double> loads{200, 400, 600};
  const Measured m = measured_from(sim, truth, loads, false);
  Options o;
  o.area_m2 = 3.217e-3;
  o.seeds = {101, 102, 103};
  const Result r = calibrate(m, base, o, sim);
  // Any two of the loads fit the same radius in the closed form (up to the packings' mean scatter).
  for (std::size_t l = 0; l < loads.size(); ++l)
    CHECK(refit_bond_radius(r.bond_radius_response, m.peak_shear_force_N, l) == Approx(r.bond_radius_m.value).epsilon(0.03));
  // The interpolant between two probes: peaks 100 and 200 N at 1 and e mm, measured 150 N -> e^0.5 mm.
  const std::vector<ResponsePoint> line{{1e-3, {{100, 100}}}, {std::exp(1.0) * 1e-3, {{200, 200}}}, {1e-2, {{400, 400}}}};
  CHECK(refit_bond_radius(line, {150, 150}, 0) == Approx(std::exp(0.5) * 1e-3).epsilon(1e-3));
  // A minimum at the end of the probed radii cannot be told: 0.
  CHECK(refit_bond_radius(line, {500, 500}, 1) == 0.0);
}

TEST_CASE("calibration refuses what it cannot fit, saying why", "[validation]") {
  ClosedFormSimulator sim;
  ShearBoxConfig base;
  Options o;
  o.area_m2 = 3.217e-3;
  Measured one;
  one.normal_loads_N = {200};
  one.peak_shear_force_N = {150};
  CHECK_THROWS_WITH(calibrate(one, base, o, sim), Catch::Contains("at least 2 normal loads"));
  // Peaks far above anything a bond radius in the bracket can give: no bracket, and the message says so.
  Measured high;
  high.normal_loads_N = {200, 400};
  high.peak_shear_force_N = {5000, 5100};
  o.fit = "one_load";
  CHECK_THROWS_WITH(calibrate(high, base, o, sim), Catch::Contains("no root in the bracket"));
}

TEST_CASE("the parallel simulator keeps each test as it finishes and recalls it", "[validation]") {
  // The golden small rig, two loads on one thread; the store raises the stop after the first test:
  // that test is kept and the second is interrupted. The second call recalls the first, runs only the
  // second, and both curves equal those of an uninterrupted run.
  const auto cfg = dem::io::read_series(dem::io::parse_toml(std::string(SHEARBOX_DATA_DIR) + "/golden/small.toml"));
  const std::vector<double> loads{60.0, 100.0};
  std::atomic<bool> stop{false};
  runner::TestRunner sim(1, &stop);
  std::vector<std::pair<double, Curve>> kept;
  sim.set_store({[&](const ShearBoxConfig&, double load, Curve& c) {
                   for (const auto& [l, k] : kept)
                     if (l == load) return c = k, true;
                   return false;
                 },
                 [&](const ShearBoxConfig&, double load, const Curve& c) {
                   kept.emplace_back(load, c);
                   stop.store(true);
                 }});
  CHECK_THROWS_AS(sim.shear({cfg.box}, loads), dem::Interrupted);
  REQUIRE(kept.size() == 1);
  CHECK(kept[0].first == 60.0);
  CHECK(sim.tests_run() == 1);
  stop.store(false);
  const auto again = sim.shear({cfg.box}, loads);
  CHECK(sim.tests_recalled() == 1);
  CHECK(sim.tests_run() == 2);
  runner::TestRunner plain(1);
  const auto ref = plain.shear({cfg.box}, loads);
  for (std::size_t l = 0; l < loads.size(); ++l) {
    CHECK(again[0][l].shear_force_N == ref[0][l].shear_force_N);
    CHECK(again[0][l].displacement_m == ref[0][l].displacement_m);
  }
}

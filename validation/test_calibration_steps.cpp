// The calibration's steps one at a time (model/calibration/steps.hpp) against the closed form of
// closed_form_simulator.hpp, where each step's answer is known exactly. Each case names the mistake it
// would catch.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "calibration/steps.hpp"
#include "closed_form_simulator.hpp"
#include "numerics/solvers.hpp"

using namespace dem;
using namespace dem::calibration;
using dem::testing::ClosedFormSimulator;
using dem::testing::measured_from;

namespace {
constexpr double area = 3.217e-3;  // [m^2]
const std::vector<double> loads{200, 400, 600};
const ShearBoxConfig defaults;  // Table 1

// Packings 101 and 102 scatter by +3 % and -3 % (their mean is the truth's), 103 not at all.
ClosedFormSimulator balanced() {
  ClosedFormSimulator sim;
  sim.scatter = [](unsigned seed) { return seed == 101 ? 0.03 : seed == 102 ? -0.03 : 0.0; };
  return sim;
}
Options options(std::vector<unsigned> seeds = {101, 102}) {
  Options o;
  o.seeds = std::move(seeds);
  o.area_m2 = area;
  o.tolerance = 1e-6;  // the closed form is smooth: the steps must then hit it closely
  o.max_iterations = 100;
  return o;
}
ShearBoxConfig truth_with(double bond_radius, double G = 2.88e6, double mu = 0.6) {
  ShearBoxConfig t;
  t.seed = 0;  // no scatter
  t.shear_distance = 8e-3;
  t.bond.radius = bond_radius;
  set_shear_modulus(t, G);
  t.friction_particle = mu;
  return t;
}
}  // namespace

TEST_CASE("1-D solvers: Brent root and minimum, downhill bracketing", "[validation]") {
  // Root of x^2 - 2 on [0, 2]: sqrt 2 (kills a solver that returns the midpoint or an end).
  const auto f = [](double x) { return x * x - 2.0; };
  const auto root = numerics::brent_root(f, 0.0, 2.0, f(0.0), f(2.0), 1e-10, 100);
  REQUIRE(root);
  CHECK(*root == Approx(std::sqrt(2.0)).epsilon(1e-9));
  CHECK_FALSE(numerics::brent_root(f, 2.0, 3.0, f(2.0), f(3.0), 1e-10, 100));  // no sign change: no root
  CHECK(*numerics::brent_root(f, std::sqrt(2.0), 3.0, 0.0, f(3.0), 1e-10, 100) == std::sqrt(2.0));  // a known end
  // Minimum of (x - 1)^2 + 1 from inside [-2, 3].
  const auto g = [](double x) { return (x - 1.0) * (x - 1.0) + 1.0; };
  CHECK(numerics::brent_min(g, -2.0, 0.0, 3.0, g(0.0), 1e-8, 100) == Approx(1.0).epsilon(1e-6));
  // Bracketing from x0 = -4 towards the minimum at 1, uphill start included (step in the wrong direction).
  for (double step : {0.5, -0.5}) {
    const auto b = numerics::bracket_minimum(g, -4.0, step, -5.0, 5.0, 1e-3);
    INFO("step " << step);
    CHECK(b.found);
    CHECK(b.a < 1.0);
    CHECK(b.b > 1.0);
    CHECK(g(b.m) < g(b.a));
    CHECK(g(b.m) < g(b.b));
  }
  // Still falling at the end of [0, 3]: not found, and m is that end.
  const auto falling = numerics::bracket_minimum([](double x) { return -x; }, 0.0, 0.5, 0.0, 3.0, 1e-3);
  CHECK_FALSE(falling.found);
  CHECK(falling.m == 3.0);
}

TEST_CASE("calibration start: the probes settle at the base stiffness; bad data refused", "[validation]") {
  auto sim = balanced();
  ShearBoxConfig base;
  const Measured m = measured_from(sim, truth_with(1.5e-3), loads, true);
  const Options o = options();
  // Kills settling every probe at its own G (then no two probes share a packing).
  CHECK(begin_calibration(m, base, o, sim).current.settle_shear_modulus == Approx(base.soil.shear_modulus()));
  Measured odd = m;
  odd.curves.pop_back();
  CHECK_THROWS_WITH(begin_calibration(odd, base, o, sim), Catch::Contains("2 curves for 3 loads"));
  Options bad = o;
  bad.fit = "two_loads";
  CHECK_THROWS_WITH(begin_calibration(m, base, bad, sim), Catch::Contains("\"two_loads\" is not allowed"));
}

TEST_CASE("step 2: tau_c is the measured cohesion and sigma_c twice it", "[validation]") {
  // Peaks on the line c A + N tan(phi): the cohesion is c exactly (kills the intercept in N instead of
  // Pa, a wrong area, sigma_c = tau_c).
  auto sim = balanced();
  Measured m;
  m.normal_loads_N = loads;
  for (double L : loads) m.peak_shear_force_N.push_back(12e3 * area + 0.7 * L);
  Calibration k = begin_calibration(m, defaults, options(), sim);
  const auto mc = step2_bond_strengths(k);
  CHECK(mc.slope == Approx(0.7));
  CHECK(k.current.bond.shear_strength == Approx(12e3));
  CHECK(k.current.bond.normal_strength == Approx(24e3));
  CHECK(k.result.bond_shear_strength_Pa == Approx(12e3));
  // "configured": the base's strengths stay.
  Options o = options();
  o.bond_strength = "configured";
  ShearBoxConfig base;
  base.bond.shear_strength = 5e3;
  base.bond.normal_strength = 7e3;
  Calibration kept = begin_calibration(m, base, o, sim);
  step2_bond_strengths(kept);
  CHECK(kept.current.bond.shear_strength == 5e3);
  CHECK(kept.current.bond.normal_strength == 7e3);
  // A negative cohesion cannot make bonds.
  for (auto& p : m.peak_shear_force_N) p -= 60.0;
  Calibration neg = begin_calibration(m, defaults, options(), sim);
  CHECK_THROWS_WITH(step2_bond_strengths(neg), Catch::Contains("bonds need a positive cohesion"));
}

TEST_CASE("step 4: bond stiffness tau_c / du, du averaged over the packings", "[validation]") {
  // du 1.0, 0.9 and 0.8 mm on the three packings: the mean 0.9 mm (kills the first packing's du only,
  // or the sphere radius in place of the contact radius: 2 x 3 mm - 7 mm < 0).
  auto sim = balanced();
  sim.stretch_allowance = [](unsigned seed) { return 1e-3 - 1e-4 * double(seed - 101); };
  ShearBoxConfig base;
  base.bond.shear_strength = 9e3;
  const Measured m = measured_from(sim, truth_with(1.5e-3), loads, false);
  Calibration k = begin_calibration(m, base, options({101, 102, 103}), sim);
  step4_bond_stiffness(k);
  CHECK(k.result.stretch_allowance_m == Approx(0.9e-3));
  CHECK(k.current.bond.normal_stiffness == Approx(9e3 / 0.9e-3));
  CHECK(k.current.bond.shear_stiffness == Approx(9e3 / 0.9e-3));
}

TEST_CASE("step 5 at one load: the root of the peak mismatch", "[validation]") {
  // Packings' mean scatter 0 and the truth's 0: the joint root is the truth's radius; each packing's
  // own root is sqrt((P / (1 + e_s) - c0 - tan(phi) L) / b), found by one Newton step from the joint root.
  auto sim = balanced();
  const double R = 1.7e-3;
  const Measured m = measured_from(sim, truth_with(R), loads, false);
  Options o = options();
  o.fit = "one_load";
  o.fit_load_N = 400;
  ShearBoxConfig base;  // R_B given as a factor of the smaller radius: the result must be in metres
  base.bond.radius = 0.6;
  base.bond.radius_is_factor = true;
  Calibration k = begin_calibration(m, base, o, sim);
  step5_bond_radius(k);
  CHECK(k.current.bond.radius == Approx(R).epsilon(1e-5));
  CHECK_FALSE(k.current.bond.radius_is_factor);  // kills a radius in metres left flagged as a factor
  const double P = m.peak_shear_force_N[1], cst = ClosedFormSimulator::c0 + 0.5 * 0.6 * 400.0;
  REQUIRE(k.result.bond_radius_m.per_packing.size() == 2);
  for (std::size_t p = 0; p < 2; ++p) {
    const double e = p == 0 ? 0.03 : -0.03;
    CHECK(k.result.bond_radius_m.per_packing[p] ==
          Approx(std::sqrt((P / (1.0 + e) - cst) / ClosedFormSimulator::b_bond)).epsilon(0.01));
  }
  CHECK(k.result.bond_radius_m.lo < R);
  CHECK(k.result.bond_radius_m.hi > R);
  finish_calibration(k);
  for (std::size_t l = 0; l < loads.size(); ++l) CHECK(k.result.simulated_peak_N[l] == Approx(m.peak_shear_force_N[l]).epsilon(1e-4));
  // A load that was not measured is refused by name.
  o.fit_load_N = 500;
  Calibration wrong = begin_calibration(m, base, o, sim);
  CHECK_THROWS_WITH(step5_bond_radius(wrong), Catch::Contains("the fit load 500 N is not a measured load"));
}

TEST_CASE("step 5 by least squares: the minimum of the squared peak errors over the loads", "[validation]") {
  auto sim = balanced();
  const double R = 2.3e-3;
  {
    // Every probe's curve peaks within the shear (12 mm): the packing-mean peak is exactly
    // a + b R_B^2, which the pooled quadratic in (R_B/R_0)^2 - 1 represents, so the answer is exact
    // (kills a quadratic in ln R_B, 4e-4 off here, and a pooled fit of the wrong probes).
    ShearBoxConfig truth = truth_with(R), base = defaults;
    truth.shear_distance = base.shear_distance = 12e-3;
    const Measured m = measured_from(sim, truth, loads, false);
    Calibration k = begin_calibration(m, base, options(), sim);
    step5_bond_radius(k);
    CHECK(k.current.bond.radius == Approx(R).epsilon(1e-5));
    CHECK(k.result.bond_radius_brent_m == Approx(R).epsilon(1e-4));
    // Every probe is kept by radius, and the data's own radius is among the probed range.
    REQUIRE(k.result.bond_radius_response.size() >= 3);
    CHECK(k.result.bond_radius_response.front().bond_radius_m < R);
    CHECK(k.result.bond_radius_response.back().bond_radius_m > R);
    CHECK_THAT(k.result.log.back(), Catch::Contains("pooled over the"));
  }
  {
    // 8 mm: beyond R_B = 2.4 mm the 200 N curve is still rising at the end of the shear, so its
    // "peak" bends away from a + b R_B^2 inside the pooled window; the smooth fit's bias there is
    // 2.6e-4 of R_B, far below the probe-to-probe noise of a DEM (next case), and bounded here.
    const Measured m = measured_from(sim, truth_with(R), loads, false);
    Calibration k = begin_calibration(m, defaults, options(), sim);
    step5_bond_radius(k);
    CHECK(k.result.bond_radius_brent_m == Approx(R).epsilon(1e-4));
    CHECK(k.current.bond.radius == Approx(R).epsilon(1e-3));
  }
}

TEST_CASE("step 5 by least squares on noisy probes: the pooled smooth fit, not Brent's minimum of the noise",
          "[validation]") {
  // Each probe a different realisation: its peaks carry a deterministic probe noise of +-2 % (a
  // hash of the radius), as the DEM's do. Brent's minimum of the noisy sum lands where the noise is
  // favourable; the quadratic pooled over the probes near it averages the noise out. In each of eight
  // noise phases the pooled fit is within 1 % of the truth; Brent's minimum is not in four of them
  // (kills keeping Brent's minimum, and a pooled fit of too few probes).
  const double R = 2.3e-3;
  double brent_worst = 0.0;
  for (unsigned phase = 0; phase < 8; ++phase) {
    INFO("phase " << phase);
    auto sim = balanced();
    sim.probe_noise = [phase](const ShearBoxConfig& c) {
      const double u = std::sin(1e6 * c.bond.radius + 12.9898 * phase) * 43758.5453;
      return 0.02 * (2.0 * (u - std::floor(u)) - 1.0);  // uniform in +-2 %
    };
    ShearBoxConfig truth = truth_with(R), base = defaults;
    truth.shear_distance = base.shear_distance = 12e-3;
    const auto noiseless = sim.probe_noise;
    sim.probe_noise = [](const ShearBoxConfig&) { return 0.0; };
    const Measured m = measured_from(sim, truth, loads, false);
    sim.probe_noise = noiseless;
    Options o = options();
    o.tolerance = 1e-3;
    Calibration k = begin_calibration(m, base, o, sim);
    step5_bond_radius(k);
    const double pooled = std::abs(k.current.bond.radius / R - 1.0), brent = std::abs(k.result.bond_radius_brent_m / R - 1.0);
    INFO("pooled " << pooled << ", Brent " << brent);
    CHECK(pooled <= 0.01);  // measured: 0.05-0.6 %
    brent_worst = std::max(brent_worst, brent);
  }
  CHECK(brent_worst > 0.01);  // the noise is one that defeats Brent's minimum (measured: 2.3 % at worst)
}

TEST_CASE("steps 1 and 5 jointly: G from the gradient and R_B from the peaks", "[validation]") {
  // The gradient depends on G only and the peak on R_B only: Gauss-Newton in (ln G, ln R_B) must land
  // on both (kills E taken for G, the Jacobian's columns swapped, the residuals of one load only).
  auto sim = balanced();
  const double G = 4.1e6, R = 1.9e-3;
  const Measured m = measured_from(sim, truth_with(R, G), loads, true);
  for (const std::string fit : {"least_squares", "one_load"}) {
    INFO(fit);
    Options o = options();
    o.fit = fit;
    ShearBoxConfig base;
    base.shear_distance = 8e-3;
    Calibration k = begin_calibration(m, base, o, sim);
    steps1_and_5_jointly(k);
    CHECK(k.result.shear_modulus_fitted);
    CHECK(k.current.soil.shear_modulus() == Approx(G).epsilon(0.01));
    CHECK(k.current.bond.radius == Approx(R).epsilon(0.01));
    CHECK(k.result.shear_modulus_Pa.lo < G);
    CHECK(k.result.shear_modulus_Pa.hi > G);
    CHECK(k.current.soil.poisson_ratio == base.soil.poisson_ratio);  // G moved with nu held
  }
  // Without curves the joint step cannot run.
  Calibration none = begin_calibration(measured_from(sim, truth_with(R, G), loads, false), defaults, options(), sim);
  CHECK_THROWS_WITH(steps1_and_5_jointly(none), Catch::Contains("need the measured curves"));
}

TEST_CASE("step 6: the ball-ball friction whose envelope slope matches the measured one", "[validation]") {
  // Slope of the envelope = tan_phi_per_mu mu (1 + e_s): the root is the truth's mu exactly.
  auto sim = balanced();
  const Measured m = measured_from(sim, truth_with(1.5e-3, 2.88e6, 0.83), loads, false);
  Options o = options();
  Calibration k = begin_calibration(m, defaults, o, sim);
  const auto mc = analysis::fit_mohr_coulomb(loads, m.peak_shear_force_N, area);
  step6_friction(k, mc);
  CHECK(k.result.friction_fitted);
  CHECK(k.current.friction_particle == Approx(0.83).epsilon(1e-5));
}

TEST_CASE("step 1 alone: the shear modulus whose initial gradient matches the measured one", "[validation]") {
  // Gradient = k_G G (1 + e_s) (1 + 0.002 L): with packings scattering +-3 %, the root of the mean log
  // ratio is the truth's G within 0.05 % (kills E taken for G, the gradient at the wrong load, the
  // log ratio's sign).
  auto sim = balanced();
  const double G = 5.3e6;
  const Measured m = measured_from(sim, truth_with(1.2e-3, G), loads, true);
  Calibration k = begin_calibration(m, defaults, options(), sim);
  step1_shear_modulus(k);
  CHECK(k.current.soil.shear_modulus() == Approx(G).epsilon(5e-4));
  CHECK(k.current.soil.poisson_ratio == defaults.soil.poisson_ratio);
  CHECK(k.result.shear_modulus_fitted);
  CHECK(k.result.steps_run == std::vector<int>{1});
  Calibration none = begin_calibration(measured_from(sim, truth_with(1.2e-3, G), loads, false), defaults, options(), sim);
  CHECK_THROWS_WITH(step1_shear_modulus(none), Catch::Contains("needs the measured curves"));
}

namespace {
// The closed form, refusing every probe the DEM would refuse (validate: the time step against the
// Rayleigh time of the probe's G).
struct ValidatingSimulator : ClosedFormSimulator {
  std::vector<std::vector<calibration::Curve>> shear(const std::vector<ShearBoxConfig>& packings,
                                                     const std::vector<double>& loads) override {
    for (const auto& c : packings) validate(c);
    return ClosedFormSimulator::shear(packings, loads);
  }
};
}  // namespace

TEST_CASE("step 1 on spheres finer than the paper's: no probe stiffer than the time step allows", "[validation]") {
  // 0.4 x the paper's radii at its 1e-5 s step: 0.2 x the Rayleigh time reaches the step at G_cap, well
  // below the bracket's 5e7 Pa. Kills: a bracket walked past G_cap (the DEM refuses such a probe after
  // a calibration's worth of tests), and a root beyond G_cap reported as an unexplained "no root".
  ValidatingSimulator sim;
  sim.scatter = balanced().scatter;
  ShearBoxConfig fine = defaults;
  fine.radius_min *= 0.4;
  fine.radius_max *= 0.4;
  const double G_cap = shear_modulus_for_rayleigh_time(fine.soil, fine.radius_min, fine.dt / 0.2);
  REQUIRE(G_cap < Options{}.shear_modulus_max);
  const double G_base = fine.soil.shear_modulus();
  REQUIRE(G_cap > G_base);  // the walk's first doubling from the base meets the cap
  REQUIRE(G_cap < 2.0 * G_base);
  auto truth = [&](double G) {  // the base itself at another G, on a packing without scatter
    ShearBoxConfig t = fine;
    t.seed = 0;
    set_shear_modulus(t, G);
    return t;
  };
  SECTION("a truth just below the cap is recovered, in a bracket that ends at the cap") {
    const double G = 4.5e6;  // where the closed form's gradient is linear in G (its peak beyond the range)
    REQUIRE(G > G_base);
    REQUIRE(G < G_cap);
    Calibration k = begin_calibration(measured_from(sim, truth(G), loads, true), fine, options(), sim);
    step1_shear_modulus(k);
    CHECK(k.current.soil.shear_modulus() == Approx(G).epsilon(5e-4));
    CHECK(std::any_of(k.result.log.begin(), k.result.log.end(),
                      [](const std::string& line) { return line.find("G searched up to") != std::string::npos; }));
  }
  SECTION("a truth above it is refused, naming the step and the cap") {
    ClosedFormSimulator lab;  // the truth is a measurement, not a probe: it need not be a valid DEM run
    const Measured stiff = measured_from(lab, truth(3.0 * G_cap), loads, true);
    Calibration s = begin_calibration(stiff, fine, options(), sim);
    CHECK_THROWS_WITH(step1_shear_modulus(s), Catch::Contains("needs a stiffer soil") && Catch::Contains("protocol.dt = 1e-05"));
  }
}

namespace {
// The same configuration with its bonds switched off (a sand), and the base of the cohesionless cases.
ShearBoxConfig cohesionless(ShearBoxConfig c) {
  c.bonds_enabled = false;
  return c;
}
ShearBoxConfig cohesionless_base() {
  ShearBoxConfig base;
  base.shear_distance = 8e-3;
  return cohesionless(base);
}
// A cohesionless truth at G = 3.6 MPa and friction mu, measured on `sim` and calibrated from the base.
struct CohesionlessRun {
  Measured measured;
  Result result;
};
CohesionlessRun calibrate_cohesionless(ClosedFormSimulator& sim, double mu, bool curves = true) {
  const Measured m = measured_from(sim, cohesionless(truth_with(1.2e-3, 3.6e6, mu)), loads, curves);
  return {m, calibrate(m, cohesionless_base(), options(), sim)};
}
}  // namespace

TEST_CASE("a cohesionless soil (bonds off): steps 1 and 6 recover G and mu, steps 2-5 do not run and say why",
          "[validation]") {
  // Peaks (c0 + 0.5 mu L)(1 + e_s) without a bond term: only the friction can match the peaks and only
  // G the gradient. Kills running the bond steps on a bondless model (step 2 would set
  // tau_c from the measured cohesion, step 5 would find no root), and skipping step 6 by default.
  auto sim = balanced();
  const ShearBoxConfig base = cohesionless_base();
  for (const bool curves : {true, false}) {
    INFO((curves ? "curves" : "peaks only"));
    const auto [m, r] = calibrate_cohesionless(sim, 0.42, curves);
    CHECK(r.friction_fitted);
    CHECK(r.calibrated.friction_particle == Approx(0.42).epsilon(1e-4));
    CHECK_FALSE(r.calibrated.bonds_enabled);
    CHECK(r.calibrated.bond.shear_strength == base.bond.shear_strength);  // untouched: no step 2
    CHECK(r.bond_stiffness_Pa_m == 0.0);                                  // no step 4
    const std::vector<int> expected = curves ? std::vector<int>{1, 6, 1} : std::vector<int>{6};
    CHECK(r.steps_run == expected);
    CHECK(r.shear_modulus_fitted == curves);
    if (curves) CHECK(r.calibrated.soil.shear_modulus() == Approx(3.6e6).epsilon(1e-3));
    if (!curves) CHECK(r.calibrated.soil.shear_modulus() == Approx(base.soil.shear_modulus()).epsilon(1e-12));
    REQUIRE_FALSE(r.log.empty());
    CHECK_THAT(r.log.front(), Catch::Contains("steps 2-5 not run: bonds.enabled = false"));
    for (std::size_t l = 0; l < loads.size(); ++l) CHECK(r.simulated_peak_N[l] == Approx(m.peak_shear_force_N[l]).epsilon(1e-3));
  }
}

TEST_CASE("a cohesionless soil whose envelope slope stops rising with mu: step 6 matches the peaks' level",
          "[validation]") {
  // The DEM's cohesionless beds: the envelope's slope flattens above a friction while its intercept (the
  // interlocking) still rises (docs/calibration.md). Here the slope is flat above mu = 0.4 and the truth
  // is 0.6: a step 6 that matches the slope has no unique root there and lands anywhere in [0.4, 1.5];
  // matching the peaks' level recovers 0.6. The packings scatter by +-3 % (the simulator's default).
  auto sim = balanced();
  sim.slope_saturation_mu = 0.4;
  sim.c0_per_mu = 40.0;
  const auto [m, r] = calibrate_cohesionless(sim, 0.6);
  CHECK(r.calibrated.friction_particle == Approx(0.6).epsilon(1e-4));
  CHECK(r.calibrated.soil.shear_modulus() == Approx(3.6e6).epsilon(1e-3));
  CHECK(r.steps_run == std::vector<int>{1, 6, 1});  // G does not move the closed form's peaks: one round
  for (std::size_t l = 0; l < loads.size(); ++l) CHECK(r.simulated_peak_N[l] == Approx(m.peak_shear_force_N[l]).epsilon(1e-3));
}

TEST_CASE("a cohesionless soil whose gradient moves with mu and peaks with G: steps 6 and 1 alternate until G settles",
          "[validation]") {
  // Peaks x (G / 3 MPa)^0.5 and gradient x (mu / 0.5)^0.5: step 1 at the base's mu = 0.6 puts G about
  // 16 % low, step 6 at that G puts mu about 11 % high, and one more step 1 leaves G 5 % low. Kills
  // stopping after [1, 6, 1] (mu 11 % off) and running more rounds than three.
  auto sim = balanced();
  sim.peak_G_exponent = 0.5;
  sim.gradient_mu_exponent = 0.5;
  const Result r = calibrate_cohesionless(sim, 0.42).result;
  CHECK(r.steps_run == std::vector<int>{1, 6, 1, 6, 1, 6, 1});
  CHECK(r.calibrated.friction_particle == Approx(0.42).epsilon(0.02));
  CHECK(r.calibrated.soil.shear_modulus() == Approx(3.6e6).epsilon(0.01));
}

TEST_CASE("a bonded calibration lists the paper's steps it ran, in order", "[validation]") {
  auto sim = balanced();
  const Measured m = measured_from(sim, truth_with(1.9e-3, 4.1e6), loads, true);
  ShearBoxConfig base;
  base.shear_distance = 8e-3;
  CHECK(calibrate(m, base, options(), sim).steps_run == std::vector<int>{2, 3, 4, 1, 5});
  const Measured peaks = measured_from(sim, truth_with(1.9e-3, 4.1e6), loads, false);
  Options o = options();
  o.fit_friction = true;
  CHECK(calibrate(peaks, base, o, sim).steps_run == std::vector<int>{2, 3, 4, 5, 6, 4, 5});
}

TEST_CASE("step 6 runs by default when the calibrated friction angle misses the measured one by more than 1 degree",
          "[validation]") {
  // Peaks only, a truth with mu = 0.83 against the base's 0.6: no bond radius gives the truth's slope
  // (the bond term adds the same force at every load), so steps 2-5 alone leave the envelope at the
  // base's friction angle, 16.7 against 22.5 deg. Kills step 6 left optional, run when the angles
  // agree, run for one_load, and a failed step 6 that loses the calibration before it.
  auto sim = balanced();
  const Measured m = measured_from(sim, truth_with(1.9e-3, 2.88e6, 0.83), loads, false);
  const Result r = calibrate(m, defaults, options(), sim);
  CHECK(r.steps_run == std::vector<int>{2, 3, 4, 5, 6, 4, 5});
  CHECK(r.friction_fitted);
  CHECK(r.calibrated.friction_particle == Approx(0.83).epsilon(1e-4));
  CHECK(r.calibrated.bond.radius == Approx(1.9e-3).epsilon(1e-3));
  const auto said = [&](const std::string& what) {
    return std::any_of(r.log.begin(), r.log.end(), [&](const std::string& l) { return l.find(what) != std::string::npos; });
  };
  CHECK(said("step 6 run: the calibrated envelope's friction angle 16.7"));

  Options never = options();
  never.fit_friction_when_missed = false;
  CHECK(calibrate(m, defaults, never, sim).steps_run == std::vector<int>{2, 3, 4, 5});
  Options wide = options();
  wide.friction_angle_tolerance_deg = 7.0;  // 5.8 deg apart: within
  const Result within = calibrate(m, defaults, wide, sim);
  CHECK(within.steps_run == std::vector<int>{2, 3, 4, 5});
  CHECK_THAT(within.log.back(), Catch::Contains("step 6 not run") && Catch::Contains("is within 7 deg"));
  Options one = options();
  one.fit = "one_load";
  CHECK(calibrate(m, defaults, one, sim).steps_run == std::vector<int>{2, 3, 4, 5});

  // A truth steeper than mu = 1.5 allows: step 6 finds no root, the calibration of steps 2-5 is kept.
  ShearBoxConfig long_shear = defaults, steep_truth = truth_with(1.2e-3, 2.88e6, 1.8);
  long_shear.shear_distance = steep_truth.shear_distance = 0.03;  // every curve peaks
  const Measured steep = measured_from(sim, steep_truth, loads, false);
  const Result kept = calibrate(steep, long_shear, options(), sim);
  Options none = options();
  none.fit_friction_when_missed = false;
  const Result without = calibrate(steep, long_shear, none, sim);
  CHECK(kept.steps_run == std::vector<int>{2, 3, 4, 5});
  CHECK(kept.calibrated.friction_particle == defaults.friction_particle);
  CHECK(kept.calibrated.bond.radius == without.calibrated.bond.radius);
  CHECK_THAT(kept.log.back(), Catch::Contains("step 6 stopped, the calibration before it is kept") &&
                                  Catch::Contains("no root in the bracket"));
}

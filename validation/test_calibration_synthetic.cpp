// Synthetic truth for the five-step calibration, with the DEM itself (docs/calibration.md, gated in CI):
// draw a bond radius and a shear modulus (both away from Table 1's), simulate "measured" curves on a
// packing the calibration never uses, calibrate back on other packings, and score the recovery.
//
// The truth follows the calibration's own rules where they are rules: step 3 (the configured contact
// radius) and step 4 (S = tau_c / du on the truth's packing). Step 2 is given the truth's strengths
// (--bond-strength configured): the paper's tau_c = cohesion has a self-consistent truth only when the
// bonds crossing the shear plane cover it (n pi R_B^2 ~ box area), i.e. not for a bond radius drawn
// freely below the particle radius (docs/calibration.md).
//
// Specimen: data/synthetic/reduced.toml, on the fast protocol (protocol.profile = "fast", as `shearbox
// calibrate` runs by default; its equivalence gate with the paper's: docs/benchmarks.md) for the truth and
// the calibration alike. SHEARBOX_SYNTH_DRAWS (default 5) and SHEARBOX_SYNTH_SEED
// (default 20261212) choose the draws; the seed is printed, so any draw can be rerun.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "calibration/calibration.hpp"
#include "io/shear_config.hpp"

using namespace dem;
using namespace dem::calibration;

namespace {
long env_or(const char* name, long fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtol(v, nullptr, 10) : fallback;
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
}  // namespace

TEST_CASE("synthetic truth: the calibration recovers a drawn bond radius and shear modulus from DEM curves",
          "[validation][synthetic]") {
  const io::SeriesConfig cfg = io::load_series(SHEARBOX_DATA_DIR "/synthetic/reduced.toml", {"protocol.profile=fast"});
  const int draws = static_cast<int>(env_or("SHEARBOX_SYNTH_DRAWS", 5));
  const auto seed = static_cast<unsigned>(env_or("SHEARBOX_SYNTH_SEED", 20261212));
  REQUIRE(draws >= 5);
  std::printf("synthetic truth: %d draws, SHEARBOX_SYNTH_SEED=%u, specimen data/synthetic/reduced.toml, protocol.profile %s\n",
              draws, seed, cfg.box.protocol_profile.c_str());
  std::mt19937_64 rng(seed);
  // Ranges: Table 1 has R_B = 1.2 mm and G = 2.88 MPa; both ranges exclude them.
  std::uniform_real_distribution<double> bond_radius(0.6e-3, 1.0e-3), log_g(std::log(3.5e6), std::log(6.0e6));
  std::uniform_int_distribution<unsigned> packing(1000, 99999);

  Options o;
  o.seeds = {cfg.box.seed + 100, cfg.box.seed + 101, cfg.box.seed + 102};  // as `shearbox calibrate --packings 3`
  o.fit = "least_squares";
  o.area_m2 = io::shear_area(cfg);
  o.peak_window = cfg.peak_window;
  o.bond_strength = "configured";
  o.fit_friction_when_missed = false;  // the truth's friction is the base's: this test is of G and R_B
  // Step 1's bracket for this rig: below 1 MPa the 1.5 mm spheres at 150 N overlap so much that the
  // disk passes through them (the escape guard stops the test); the truth range lies well inside.
  o.shear_modulus_min = 1e6;
  o.shear_modulus_max = 1.5e7;  // the paper's dt = 1e-5 s stays below 0.2 x the Rayleigh time (the fast step follows G)
  runner::TestRunner sim(2);

  std::vector<double> err_rb, err_g;
  int covered = 0;
  for (int d = 0; d < draws; ++d) {
    const auto t0 = std::chrono::steady_clock::now();
    ShearBoxConfig truth = cfg.box;
    truth.bond.radius = bond_radius(rng);
    set_shear_modulus(truth, std::exp(log_g(rng)));
    do truth.seed = packing(rng);
    while (std::find(o.seeds.begin(), o.seeds.end(), truth.seed) != o.seeds.end());
    // Step 4 on the truth's own packing.
    truth.bond.normal_stiffness = truth.bond.shear_stiffness =
        truth.bond.shear_strength / bond_stretch_allowance(sim.sample(truth).system);
    const Measured m = simulate_measured(sim, truth, cfg.normal_loads, cfg.peak_window);

    const Result r = calibrate(m, cfg.box, o, sim);
    const double G = truth.soil.shear_modulus(), R = truth.bond.radius;
    const bool in_r = r.bond_radius_m.lo <= R && R <= r.bond_radius_m.hi;
    const bool in_g = r.shear_modulus_Pa.lo <= G && G <= r.shear_modulus_Pa.hi;
    covered += in_r && in_g;
    err_rb.push_back(std::abs(r.bond_radius_m.value / R - 1.0));
    err_g.push_back(std::abs(r.shear_modulus_Pa.value / G - 1.0));
    std::printf("draw %d: truth packing %u, R_B %.4e m, G %.4e Pa; peaks", d, truth.seed, R, G);
    for (double p : m.peak_shear_force_N) std::printf(" %.2f", p);
    std::printf(" N\n  recovered R_B %.4e [%.4e, %.4e] (%+.1f %%%s), G %.4e [%.4e, %.4e] (%+.1f %%%s); %.0f s\n",
                r.bond_radius_m.value, r.bond_radius_m.lo, r.bond_radius_m.hi, 100 * (r.bond_radius_m.value / R - 1),
                in_r ? "" : ", OUTSIDE", r.shear_modulus_Pa.value, r.shear_modulus_Pa.lo, r.shear_modulus_Pa.hi,
                100 * (r.shear_modulus_Pa.value / G - 1), in_g ? "" : ", OUTSIDE",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    for (const auto& line : r.log) std::printf("    %s\n", line.c_str());
    std::fflush(stdout);
  }
  const double med_rb = median(err_rb), med_g = median(err_g);
  const int need = (4 * draws + 4) / 5;  // at least 4 of 5
  std::printf("synthetic truth: both truths inside their intervals in %d of %d draws (need %d); median error "
              "R_B %.1f %% (<= 10), G %.1f %% (<= 15)\n",
              covered, draws, need, 100 * med_rb, 100 * med_g);
  CHECK(covered >= need);
  CHECK(med_rb <= 0.10);
  CHECK(med_g <= 0.15);
}

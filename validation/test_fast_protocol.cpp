// The fast protocol's equivalence gate (docs/benchmarks.md, the fast protocol): the same settled
// packings sheared with protocol.profile = "paper" and = "fast"; the paired differences of the peak and
// of the initial gradient must be those of one experiment, not of two.
//   reduced specimen: 24 packings x its 3 loads; the mean paired difference of the peaks within +-2 %
//   and within two standard errors of zero, the mean of the gradients' within +-5 % (24 packings, not
//   the 8 asked for at least: one block of 8 resolves a shift of -0.04 % that 72 pairs do not, as its
//   pairs happen to scatter little: docs/benchmarks.md, the fast protocol);
//   the paper's specimen (the default configuration), one packing at 400 and 600 N: peak within +-2 %,
//   gradient +-5 %.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#include "analysis/mohr_coulomb.hpp"
#include "analysis/series_peaks.hpp"
#include "calibration/calibration.hpp"
#include "io/shear_config.hpp"
#include "runner/test_runner.hpp"

using namespace dem;

namespace {
struct ProfilePair {
  double peak_paper, peak_fast, gradient_paper, gradient_fast;
};

constexpr std::size_t peak_window = 5;     // as the series
constexpr double gradient_range_m = 1e-3;  // as the calibration's step 1

double peak(const runner::Curve& c) { return analysis::find_peak(c.displacement_m, c.shear_force_N, peak_window).smoothed; }
double gradient(const runner::Curve& c) { return calibration::initial_gradient(c.displacement_m, c.shear_force_N, gradient_range_m); }

// Every packing of `paper` at every load, once per profile, on the same settled samples.
std::vector<ProfilePair> paired(const io::SeriesConfig& paper, int packings) {
  runner::TestRunner runner(2);
  std::vector<ShearBoxConfig> both;  // the packings on the paper's protocol, then the same on the fast one
  for (const char* profile : {"paper", "fast"})
    for (int s = 0; s < packings; ++s) {
      ShearBoxConfig c = paper.box;
      c.seed = paper.box.seed + static_cast<unsigned>(s);
      c.protocol_profile = profile;
      both.push_back(c);
    }
  const auto curves = runner.shear(both, paper.normal_loads);  // one batch: both cores busy to the end
  std::vector<ProfilePair> out;
  for (int s = 0; s < packings; ++s)
    for (std::size_t l = 0; l < paper.normal_loads.size(); ++l) {
      const auto &a = curves[s][l], &b = curves[packings + s][l];
      out.push_back({peak(a), peak(b), gradient(a), gradient(b)});
    }
  return out;
}

struct Stats {
  double mean = 0.0, se = 0.0;
};
Stats stats(const std::vector<double>& d) {
  Stats s;
  s.mean = analysis::mean_of(d);
  s.se = analysis::sample_sd(d) / std::sqrt(double(d.size()));
  return s;
}

// The reduced specimen's pairs, their relative differences and the statistics of the gate.
struct ReducedGate {
  std::vector<ProfilePair> pairs;
  Stats peak, gradient;
};
ReducedGate reduced_gate() {
  const io::SeriesConfig cfg = io::load_series(std::string(SHEARBOX_DATA_DIR) + "/synthetic/reduced.toml", {});
  ReducedGate g;
  g.pairs = paired(cfg, 24);
  std::vector<double> dpeak, dgrad;
  for (const auto& p : g.pairs) {
    dpeak.push_back(p.peak_fast / p.peak_paper - 1.0);
    dgrad.push_back(p.gradient_fast / p.gradient_paper - 1.0);
  }
  g.peak = stats(dpeak);
  g.gradient = stats(dgrad);
  std::printf("fast protocol, reduced specimen, %zu pairs: peak %+.3f %% (se %.3f %%), gradient %+.3f %% (se %.3f %%)\n",
              g.pairs.size(), 100 * g.peak.mean, 100 * g.peak.se, 100 * g.gradient.mean, 100 * g.gradient.se);
  for (std::size_t k = 0; k < g.pairs.size(); ++k)
    std::printf("  pair %2zu (packing %zu, load %zu): peak %.2f / %.2f N, gradient %.2f / %.2f N/mm\n", k, k / 3, k % 3,
                g.pairs[k].peak_paper, g.pairs[k].peak_fast, g.pairs[k].gradient_paper * 1e-3, g.pairs[k].gradient_fast * 1e-3);
  return g;
}
}  // namespace

TEST_CASE("fast protocol: paired peaks and gradients on 24 packings of the reduced specimen", "[fast_protocol][reduced]") {
  // Kills: a fast profile whose step or speed shifts the peak (a step too large for the stiffest
  // contact or bond: 0.175 T_R = 2.2e-5 s here lowered the peaks by 1.4 % on average and by up to
  // 3.6 % at 150 N), or whose records fall at other displacements (the gradient's fit and the peak's
  // window would move).
  const ReducedGate g = reduced_gate();
  CHECK(std::abs(g.peak.mean) <= 0.02);
  // No bias that the pairs resolve. Kills, besides the above, shifts far inside +-2 % but systematic:
  // records every round(interval / step) steps instead of at the interval's times (on 8 packings
  // -0.09 %, se 0.04 %), a shear up to inertial number 5e-4 instead of 2.5e-4 (on three blocks of 8
  // packings -0.07, +0.07 and -0.25 %, the last at t = -2.6), a step of 0.175 T_R (-1.37 %).
  CHECK(std::abs(g.peak.mean) <= 2.0 * g.peak.se);
  CHECK(std::abs(g.gradient.mean) <= 0.05);
}

TEST_CASE("fast protocol: the paper's specimen at 400 and 600 N", "[fast_protocol][paper_specimen]") {
  // Kills: a fast profile that holds on the small specimen but not on the paper's (its softer
  // material, larger spheres and 24 times slower shear give another step and speed factor); 600 N, the
  // largest overlaps, is where a step of 0.175 T_R moved the peak by -3.1 % (docs/benchmarks.md).
  io::SeriesConfig cfg = io::load_series("", {});
  cfg.normal_loads = {400.0, 600.0};
  const auto pairs = paired(cfg, 1);
  for (std::size_t l = 0; l < pairs.size(); ++l) {
    const ProfilePair& p = pairs[l];
    std::printf("fast protocol, paper's specimen at %.0f N: peak %.2f / %.2f N (%+.2f %%), gradient %.2f / %.2f N/mm (%+.2f %%)\n",
                cfg.normal_loads[l], p.peak_paper, p.peak_fast, 100 * (p.peak_fast / p.peak_paper - 1),
                p.gradient_paper * 1e-3, p.gradient_fast * 1e-3, 100 * (p.gradient_fast / p.gradient_paper - 1));
    CHECK(std::abs(p.peak_fast / p.peak_paper - 1.0) <= 0.02);
    CHECK(std::abs(p.gradient_fast / p.gradient_paper - 1.0) <= 0.05);
  }
}

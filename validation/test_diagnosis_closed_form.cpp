// The diagnosis (model/diagnosis/diagnosis.hpp, docs/diagnosis.md) on the closed-form simulator
// (closed_form_simulator.hpp), where each packing's deviation is set by hand: its parameter interval
// (the measured specimen is a packing the base model never ran, and the interval must say so) and its
// effect sets (two effects hidden at once).
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "closed_form_simulator.hpp"
#include "diagnosis/diagnosis.hpp"
#include "experiments/load_train.hpp"
#include "io/shear_config.hpp"

using namespace dem;

namespace {
// Curves of the truth's packing through its load train, with white noise of 0.5 % of each peak.
calibration::Measured measured(testing::ClosedFormSimulator& sim, const ShearBoxConfig& truth,
                               const std::vector<double>& loads) {
  calibration::Measured m;
  m.normal_loads_N = loads;
  const auto ring = sim.shear({truth}, loads);
  for (std::size_t l = 0; l < loads.size(); ++l) {
    const auto r = record_through_load_train(truth.extensions, loads[l], ring[0][l].displacement_m, ring[0][l].shear_force_N);
    calibration::Curve c{r.displacement_m, r.shear_force_N, {}};
    const double peak = *std::max_element(c.shear_force_N.begin(), c.shear_force_N.end());
    for (std::size_t k = 0; k < c.shear_force_N.size(); ++k)
      c.shear_force_N[k] += 0.005 * peak * std::sin(12.9898 * double(k) + 78.233 * loads[l]);  // deterministic "white"
    m.peak_shear_force_N.push_back(peak);
    m.curves.push_back({loads[l], c.displacement_m, c.shear_force_N, {}});
  }
  return m;
}

struct Setup {
  io::SeriesConfig cfg = io::load_series(SHEARBOX_DATA_DIR "/synthetic/reduced.toml", {});
  testing::ClosedFormSimulator sim;
  diagnosis::Options o;
  std::vector<double> loads{50.0, 100.0, 150.0};
  Setup(std::map<unsigned, double> deviation) {
    o.seeds = {107, 108, 109, 110};
    o.dem_grid = {0.1, 0.2};  // the closed form has no rolling resistance: its two runs are the base's curves
    sim.scatter = [deviation](unsigned seed) { return deviation.at(seed); };
  }
  diagnosis::Result diagnose(double truth_deviation, double box_friction, double seating_offset = 0.0) {
    ShearBoxConfig truth = cfg.box;
    truth.seed = 5000;
    truth.extensions.box_friction = box_friction;
    truth.extensions.seating_offset = seating_offset;
    auto dev = sim.scatter;
    sim.scatter = [dev, truth_deviation](unsigned seed) { return seed == 5000 ? truth_deviation : dev(seed); };
    const auto m = measured(sim, truth, loads);
    return diagnosis::diagnose(m, {}, cfg.box, o, sim);
  }
};
}  // namespace

TEST_CASE("diagnosis intervals: the measured specimen's own packing widens the interval", "[validation]") {
  // Base packings 3.3 % apart (sd of the deviations), their mean exactly 0.
  Setup s({{107, -0.04}, {108, -0.01}, {109, 0.01}, {110, 0.04}});
  SECTION("an average packing: named, close, covered, and the packing share counted") {
    const auto r = s.diagnose(0.0, 0.1);
    REQUIRE(r.effect == "box_friction");
    CHECK(r.value == Approx(0.1).epsilon(0.05));
    CHECK(r.ci_lo <= 0.1);
    CHECK(r.ci_hi >= 0.1);
    // Kills: an interval without the packing refits (s_p = 0 where the packings differ).
    CHECK(r.packing_sd_log > 0.0);
    CHECK(r.ci_lo < r.fit_lo);
    CHECK(r.ci_hi > r.fit_hi);
  }
  SECTION("a packing 8 % stronger than the base mean (2.4 sd): the fit is pulled, the interval still covers the truth") {
    const auto r = s.diagnose(0.08, 0.1);
    REQUIRE(r.effect == "box_friction");
    INFO("value " << r.value << " ci [" << r.ci_lo << ", " << r.ci_hi << "] fit alone [" << r.fit_lo << ", " << r.fit_hi
                  << "] s_p " << r.packing_sd_log);
    CHECK(r.value > 0.1);  // the stronger packing reads as more friction
    // Kills: an interval from the fit's curvature alone, which misses the truth here.
    CHECK_FALSE((r.fit_lo <= 0.1 && 0.1 <= r.fit_hi));
    CHECK(r.ci_lo <= 0.1);
    CHECK(r.ci_hi >= 0.1);
    // Kills: coverage bought with width.
    CHECK(r.ci_hi / r.ci_lo < 3.0);
  }
}

TEST_CASE("diagnosis intervals: identical packings add nothing to the fit's interval", "[validation]") {
  // Kills: a packing share from anything but the packings' deviations (the refits must return the fit).
  Setup s({{107, 0.0}, {108, 0.0}, {109, 0.0}, {110, 0.0}});
  const auto r = s.diagnose(0.0, 0.1);
  REQUIRE(r.effect == "box_friction");
  CHECK(r.packing_sd_log == 0.0);
  CHECK(r.ci_lo == Approx(r.fit_lo).epsilon(1e-12));
  CHECK(r.ci_hi == Approx(r.fit_hi).epsilon(1e-12));
  for (const auto& c : r.candidates) CHECK(c.ci_lo <= c.value);
}

TEST_CASE("diagnosis effect sets: two hidden effects are named together, one alone stays one", "[validation]") {
  Setup s({{107, -0.04}, {108, -0.01}, {109, 0.01}, {110, 0.04}});
  SECTION("box friction and a seating offset together") {
    const auto r = s.diagnose(0.0, 0.1, 5e-4);
    // Kills: a pair never chosen, or a pair fitted with one of its parameters held at zero.
    REQUIRE(r.effect_set == std::vector<std::string>{"seating_offset", "box_friction"});
    const auto& top = r.effect_sets.front();
    CHECK(top.chosen);
    CHECK(top.values[0] == Approx(5e-4).epsilon(0.1));
    CHECK(top.values[1] == Approx(0.1).epsilon(0.1));
    // The single key stays the best single effect (scripts read it).
    CHECK(r.effect != "none");
  }
  SECTION("box friction alone: the single effect, not a pair") {
    const auto r = s.diagnose(0.0, 0.1);
    // Kills: a pair chosen whenever its chi2 is lower (a second parameter always fits a little better).
    CHECK(r.effect_set == std::vector<std::string>{"box_friction"});
    CHECK(r.effect == "box_friction");
    int chosen = 0;
    for (const auto& e : r.effect_sets) chosen += e.chosen;
    CHECK(chosen == 1);
    CHECK(r.effect_sets.size() == 1 + 4 + 6);  // none, four singles, six pairs
  }
}

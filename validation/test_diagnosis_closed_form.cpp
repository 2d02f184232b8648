// The diagnosis (model/diagnosis/diagnosis.hpp, docs/diagnosis.md) on the closed-form simulator
// (closed_form_simulator.hpp), where each packing's deviation is set by hand: its parameter interval
// (the measured specimen is a packing the base model never ran, and the interval must say so) and its
// effect sets (two effects hidden at once).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "closed_form_simulator.hpp"
#include "diagnosis/diagnosis.hpp"
#include "experiments/load_train.hpp"
#include "io/shear_config.hpp"

using namespace dem;

namespace {
// Curves of the truth's packing through its load train, with white noise of 0.5 % of each peak (and of
// the largest dilation on the dilation).
calibration::Measured measured(testing::ClosedFormSimulator& sim, const ShearBoxConfig& truth,
                               const std::vector<double>& loads) {
  calibration::Measured m;
  m.normal_loads_N = loads;
  const auto ring = sim.shear({truth}, loads);
  for (std::size_t l = 0; l < loads.size(); ++l) {
    const auto r = record_through_load_train(truth.extensions, loads[l], ring[0][l].displacement_m,
                                             ring[0][l].shear_force_N, ring[0][l].dilation_m);
    calibration::Curve c{r.displacement_m, r.shear_force_N, r.dilation_m};
    const double peak = *std::max_element(c.shear_force_N.begin(), c.shear_force_N.end());
    const double top = *std::max_element(c.dilation_m.begin(), c.dilation_m.end());
    for (std::size_t k = 0; k < c.shear_force_N.size(); ++k) {
      c.shear_force_N[k] += 0.005 * peak * std::sin(12.9898 * double(k) + 78.233 * loads[l]);  // deterministic "white"
      c.dilation_m[k] += 0.005 * top * std::sin(4.1414 * double(k) + 39.346 * loads[l]);
    }
    m.peak_shear_force_N.push_back(peak);
    m.curves.push_back({loads[l], c.displacement_m, c.shear_force_N, c.dilation_m});
  }
  return m;
}

// Each packing's deviation: of the whole curve (`scatter`) or of its initial gradient alone.
enum class Deviation { strength, stiffness };
struct Setup {
  io::SeriesConfig cfg = io::load_series(SHEARBOX_DATA_DIR "/synthetic/reduced.toml", {});
  testing::ClosedFormSimulator sim;
  diagnosis::Options o;
  std::vector<double> loads{50.0, 100.0, 150.0};
  Deviation kind;
  Setup(std::map<unsigned, double> deviation, Deviation k = Deviation::strength) : kind(k) {
    o.seeds = {107, 108, 109, 110};
    o.dem_grid = {0.1, 0.2};  // the closed form has no rolling resistance: its two runs are the base's curves
    deviations() = [deviation](unsigned seed) { return deviation.at(seed); };
  }
  std::function<double(unsigned)>& deviations() { return kind == Deviation::strength ? sim.scatter : sim.stiffness_scatter; }
  diagnosis::Result diagnose(double truth_deviation, double box_friction, double seating_offset = 0.0) {
    ShearBoxConfig truth = cfg.box;
    truth.seed = 5000;
    truth.extensions.box_friction = box_friction;
    truth.extensions.seating_offset = seating_offset;
    auto dev = deviations();
    deviations() = [dev, truth_deviation](unsigned seed) { return seed == 5000 ? truth_deviation : dev(seed); };
    const auto m = measured(sim, truth, loads);
    return diagnosis::diagnose(m, {}, cfg.box, o, sim);
  }
};
}  // namespace

TEST_CASE("diagnosis: a packing stronger all over is the packing's strength, not an effect", "[validation]") {
  // Base packings 3.3 % apart in strength (sd of the deviations), their mean exactly 0.
  Setup s({{107, -0.04}, {108, -0.01}, {109, 0.01}, {110, 0.04}});
  SECTION("8 % stronger (2.4 sd) with box friction 0.1: the fit is not pulled") {
    const auto r = s.diagnose(0.08, 0.1);
    REQUIRE(r.effect == "box_friction");
    INFO("value " << r.value << " ci [" << r.ci_lo << ", " << r.ci_hi << "]");
    // Kills: a likelihood without the strength factor, where the stronger packing reads as more
    // friction (+14 %, as with the factor left out, below).
    CHECK(r.value == Approx(0.1).epsilon(0.05));
    CHECK(r.ci_lo <= 0.1);
    CHECK(r.ci_hi >= 0.1);
    s.o.packing_strength = false;
    const auto without = s.diagnose(0.08, 0.1);
    INFO("without the factor: " << without.effect << " = " << without.value);
    CHECK(without.value > 1.1 * 0.1);
  }
  SECTION("8 % stronger and nothing else: none") {
    const auto r = s.diagnose(0.08, 0.0);
    INFO("named " << r.effect << " = " << r.value << ", best delta_BIC " << r.candidates.front().delta_bic);
    // Kills: a likelihood in which the stronger packing alone is named an effect.
    CHECK(r.effect == "none");
  }
}

TEST_CASE("diagnosis: a softer packing is the packing's stiffness, not more slack", "[validation]") {
  // Base packings whose initial gradient alone is 3.3 % apart (sd), their mean exactly 0: a deviation the
  // strength factor cannot take up, and one that a seating offset resembles.
  Setup s({{107, -0.04}, {108, -0.01}, {109, 0.01}, {110, 0.04}}, Deviation::stiffness);
  const double d0 = 5e-4;
  SECTION("an average packing: named, close, covered, and the packing share counted") {
    const auto r = s.diagnose(0.0, 0.0, d0);
    REQUIRE(r.effect == "seating_offset");
    CHECK(r.value == Approx(d0).epsilon(0.03));
    CHECK(r.ci_lo <= d0);
    CHECK(r.ci_hi >= d0);
    // Kills: an interval without the packing refits (s_p = 0 where the packings differ).
    CHECK(r.packing_sd_log > 0.0);
    CHECK(r.ci_lo < r.fit_lo);
    CHECK(r.ci_hi > r.fit_hi);
  }
  SECTION("a packing 8 % softer than the base mean (2.4 sd): the fit is not pulled, and is without the stiffness factor") {
    const auto r = s.diagnose(-0.08, 0.0, d0);
    REQUIRE(r.effect == "seating_offset");
    INFO("value " << r.value << " ci [" << r.ci_lo << ", " << r.ci_hi << "]");
    // Kills: a likelihood without the stiffness factor, where the softer packing reads as more slack.
    CHECK(r.value == Approx(d0).epsilon(0.03));
    CHECK(r.ci_lo <= d0);
    CHECK(r.ci_hi >= d0);
    CHECK(r.ci_hi / r.ci_lo < 3.0);  // kills: coverage bought with width
    s.o.packing_stiffness = false;
    const auto without = s.diagnose(-0.08, 0.0, d0);
    INFO("without the stiffness factor: " << without.effect << " = " << without.value);
    CHECK(without.value > 1.03 * d0);
  }
}

TEST_CASE("diagnosis: a seating slack longer than the initial-stiffness range is named, that part not compared",
          "[validation]") {
  // 1.2 mm of slack leaves a single measured point in the first 1 mm (the range of calibration step 1).
  // Kills: a diagnosis refused because one part of its report cannot be computed.
  Setup s({{107, -0.04}, {108, -0.01}, {109, 0.01}, {110, 0.04}}, Deviation::stiffness);
  const double d0 = 1.2e-3;
  const auto r = s.diagnose(0.0, 0.0, d0);
  REQUIRE(r.effect == "seating_offset");
  CHECK(r.value == Approx(d0).epsilon(0.03));
  REQUIRE(r.curve_parts.size() == 3);
  for (const auto& c : r.curve_parts) {
    CHECK(std::isnan(c.gradient_measured_N_m));
    CHECK(c.peak_measured_N > 0.0);
  }
}

TEST_CASE("diagnosis: the dilation channel pins a seating offset the packings' stiffness blurs", "[validation]") {
  // Packings 8.5 % apart in initial gradient (sd) but dilating alike; the truth 24 % softer (2.4 sd).
  Setup s({{107, -0.12}, {108, -0.03}, {109, 0.03}, {110, 0.12}}, Deviation::stiffness);
  const double d0 = 5e-4;
  const auto force_only = s.diagnose(-0.24, 0.0, d0);
  s.o.dilation = true;
  const auto r = s.diagnose(-0.24, 0.0, d0);
  INFO("force only: " << force_only.effect << " = " << force_only.value << " [" << force_only.ci_lo << ", " << force_only.ci_hi
                      << "]; with the dilation: " << r.effect << " = " << r.value << " [" << r.ci_lo << ", " << r.ci_hi << "]");
  CHECK_FALSE(force_only.dilation_channel);
  REQUIRE(r.dilation_channel);
  REQUIRE(r.effect == "seating_offset");
  // Kills: a dilation channel that is not fitted (the interval stays the force's, tens of per cent wide).
  CHECK(r.ci_hi / r.ci_lo < 1.05);
  CHECK(force_only.ci_hi / force_only.ci_lo > 1.5);
  // Kills: a dilation not carried through the load train with the force (its onset would not move with d0).
  CHECK(r.value == Approx(d0).epsilon(0.01));
  CHECK(r.candidates.front().delta_bic < force_only.candidates.front().delta_bic - 50.0);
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

TEST_CASE("diagnosis: an effect smaller than what a base packing alone mimics is not named", "[validation]") {
  // Base packings apart in strength, one of them 12 % above the others, with the packing factors left
  // out: that packing, as the data against the other three, reads as box friction.
  Setup s({{107, -0.02}, {108, -0.01}, {109, 0.01}, {110, 0.12}});
  s.o.packing_strength = s.o.packing_stiffness = false;
  SECTION("each null is the diagnosis of one base packing by the others") {
    const auto r = s.diagnose(0.0, 0.0);
    const auto& bf = *std::find_if(r.candidates.begin(), r.candidates.end(), [](const auto& c) { return c.effect == "box_friction"; });
    REQUIRE(bf.null_delta_bic.size() == 4);
    // Kills: a null fitted with the data's own packing left in the model, or another packing left out.
    for (std::size_t p = 0; p < 4; ++p) {
      auto inner = s.o;
      inner.packing_null = false;
      inner.seeds.erase(inner.seeds.begin() + static_cast<long>(p));
      ShearBoxConfig packing = s.cfg.box;
      packing.seed = s.o.seeds[p];
      auto m = measured_from(s.sim, packing, s.loads, true);
      const auto alone = diagnosis::diagnose(m, {}, s.cfg.box, inner, s.sim);
      for (const auto& c : alone.candidates)
        if (c.effect == "box_friction") CHECK(bf.null_delta_bic[p] == Approx(c.delta_bic).epsilon(1e-9));
    }
    CHECK(bf.threshold == *std::min_element(bf.null_delta_bic.begin(), bf.null_delta_bic.end()));
    CHECK(bf.threshold < -10.0);  // the strong packing mimics box friction beyond the rule's -10
  }
  SECTION("box friction 0.06: named by the rule alone, not beside the null; 0.1 named by both") {
    const double mu = 0.06;
    s.o.packing_null = false;
    const auto alone = s.diagnose(0.0, mu);
    const auto& a = alone.candidates.front();
    INFO("the rule alone: " << alone.effect << " = " << alone.value << ", delta_BIC " << a.delta_bic);
    REQUIRE(alone.effect == "box_friction");
    s.o.packing_null = true;
    const auto r = s.diagnose(0.0, mu);
    const auto& top = r.candidates.front();
    INFO("with the null: " << r.effect << "; best " << top.effect << " delta_BIC " << top.delta_bic << ", threshold " << top.threshold);
    // Kills: a null computed and not applied, or applied to another effect than the candidate's own.
    CHECK(top.effect == "box_friction");
    CHECK(top.delta_bic > top.threshold);
    CHECK(r.effect == "none");
    // Kills: a null so strict that it hides what the rule found (the data's own fit taken as the null).
    const auto strong = s.diagnose(0.0, 0.1);
    CHECK(strong.effect == "box_friction");
    CHECK(strong.value == Approx(0.1).epsilon(0.05));
  }
}

// Detection limits of `shearbox diagnose` on a specimen (docs/diagnosis.md, detection limits): a measurement,
// not a test. For each catalogue effect a ladder of magnitudes, from well below the twin experiments' ranges
// to their top, is hidden in the curves of the same P truth packings (never the diagnosis' own), with
// white noise of a fixed share of each peak; the diagnosis runs as the twin gate's (eight base packings,
// threshold -3.5) and the study prints, per magnitude, how often the effect is named and how close its
// fitted value lies. The detection limit is the weakest magnitude from which on every stronger one of the
// ladder is named in at least 80 % of the packings.
//
// The load-train effects act on what the instruments record, so their truths are the clean truth
// packings' runs passed through the load train (no DEM run per magnitude); rolling resistance runs the
// DEM per magnitude. Every test goes through a probe journal (--work) that a rerun reuses.
//
//   build/validation/detection_limits [--config data/synthetic/twin.toml] [--packings 5] [--seed 20261225]
//       [--noise 0.01] [--work DIR]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "diagnosis/diagnosis.hpp"
#include "experiments/load_train.hpp"
#include "io/probe_journal.hpp"
#include "io/shear_config.hpp"

using namespace dem;

namespace {
struct Row {
  std::string effect;
  double value = 0.0;
  int named = 0, draws = 0;
  std::map<std::string, int> named_as;
  std::vector<double> errors;  // |fit / truth - 1| where the effect was named
};

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Detection limit of each diagnosis effect on a specimen (docs/diagnosis.md)"};
  std::string specimen = SHEARBOX_DATA_DIR "/synthetic/twin.toml";
  int packings = 5;
  unsigned seed = 20261225;
  double noise = 0.01;
  std::string work;
  app.add_option("--config", specimen, "The specimen (its three loads train the diagnosis)");
  app.add_option("--packings", packings, "Truth packings per magnitude")->check(CLI::Range(1, 50));
  app.add_option("--seed", seed, "Draws the truth packings");
  app.add_option("--noise", noise, "White noise, sd over each curve's peak")->check(CLI::Range(0.0, 0.1));
  app.add_option("--work", work, "Keep the probe journal here (a rerun reuses it)");
  CLI11_PARSE(app, argc, argv);

  const io::SeriesConfig cfg = io::load_series(specimen, {});
  const std::vector<double> loads = cfg.normal_loads;
  diagnosis::Options o;  // the twin gate's setting (validation/test_diagnosis_twin.cpp)
  o.delta_bic_threshold = -3.5;
  o.seeds.clear();
  for (unsigned k = 0; k < 8; ++k) o.seeds.push_back(cfg.box.seed + 100 + k);
  o.effect_pairs = false;  // the single effect named is what is measured

  std::mt19937_64 rng(seed);
  std::vector<unsigned> truths;
  while (static_cast<int>(truths.size()) < packings) {
    const unsigned s = std::uniform_int_distribution<unsigned>(1000, 99999)(rng);
    if (std::find(o.seeds.begin(), o.seeds.end(), s) == o.seeds.end()) truths.push_back(s);
  }
  std::printf("detection limits: specimen %s, loads", specimen.c_str());
  for (double L : loads) std::printf(" %g", L);
  std::printf(" N, %d truth packings from --seed %u, noise %g of each peak, 8 base packings, threshold %g\n", packings,
              seed, noise, o.delta_bic_threshold);

  const auto dir = work.empty() ? std::filesystem::temp_directory_path() / ("shearbox_detection_" + std::to_string(seed))
                                : std::filesystem::path(work);
  if (work.empty()) std::filesystem::remove_all(dir);
  runner::TestRunner dem_sim(2);
  io::ProbeJournal journal(dem_sim, dir / "probes", cfg);
  calibration::Simulator& sim = dem_sim;

  // Ladders, weakest first: a stiffer load train is a weaker compliance effect.
  const std::vector<std::pair<std::string, std::vector<double>>> ladders{
      {"none", {0.0}},
      {"machine_compliance", {1e6, 5e5, 2e5, 1e5, 5e4, 2e4}},
      {"seating_offset", {5e-5, 1e-4, 2e-4, 3e-4, 5e-4, 1e-3}},
      {"box_friction", {0.0125, 0.025, 0.05, 0.1, 0.2}},
      {"rolling_resistance", {0.025, 0.05, 0.1, 0.2}}};
  std::vector<Row> rows;
  for (const auto& [effect, values] : ladders) {
    for (double value : values) {
      Row row;
      row.effect = effect;
      row.value = value;
      for (unsigned s : truths) {
        ShearBoxConfig clean = cfg.box;
        clean.seed = s;
        ShearBoxConfig truth = clean;
        if (effect != "none") diagnosis::set_effect(truth, effect, value);
        // A load-train effect changes only the records: the clean run through the truth's load train.
        const bool dem_effect = effect == "rolling_resistance";
        std::vector<calibration::Curve> curves = sim.shear({dem_effect ? truth : clean}, loads)[0];
        if (!dem_effect)
          for (std::size_t l = 0; l < loads.size(); ++l) {
            const RecordedCurve r = record_through_load_train(truth.extensions, loads[l], curves[l].displacement_m,
                                                              curves[l].shear_force_N, curves[l].dilation_m);
            curves[l] = {r.displacement_m, r.shear_force_N, r.dilation_m};
          }
        const auto train = calibration::measured_from_curves(curves, loads, cfg.peak_window, noise, s);
        const diagnosis::Result r = diagnosis::diagnose(train, {}, cfg.box, o, sim);
        ++row.draws;
        ++row.named_as[r.effect];
        if (r.effect == effect) {
          ++row.named;
          if (effect != "none") row.errors.push_back(std::abs(r.value / value - 1.0));
        }
      }
      std::printf("%-18s %-9.4g named %d / %d (", effect.c_str(), value, row.named, row.draws);
      bool first = true;
      for (const auto& [name, n] : row.named_as) {
        std::printf("%s%s %d", first ? "" : ", ", name.c_str(), n);
        first = false;
      }
      std::printf(")");
      if (!row.errors.empty()) std::printf("; median |fit / truth - 1| %.1f %%", 100 * median(row.errors));
      std::printf("\n");
      std::fflush(stdout);
      rows.push_back(row);
    }
  }

  std::printf("\ndetection limit (weakest magnitude from which on every stronger one is named in >= 80 %%):\n");
  for (const auto& [effect, values] : ladders) {
    if (effect == "none") continue;
    double limit = NAN;
    for (auto it = values.rbegin(); it != values.rend(); ++it) {  // strongest first
      const auto row = std::find_if(rows.begin(), rows.end(), [&](const Row& w) { return w.effect == effect && w.value == *it; });
      if (5 * row->named < 4 * row->draws) break;
      limit = *it;
    }
    if (std::isnan(limit))
      std::printf("  %-18s not reached in the ladder\n", effect.c_str());
    else
      std::printf("  %-18s %g\n", effect.c_str(), limit);
  }
  return 0;
}

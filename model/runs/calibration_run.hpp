#pragma once
// `shearbox calibrate` as a run (docs/calibration.md): the measured data read and checked, the
// calibration (calibration/calibration.hpp) on the test runner with the probe journal in OUT/probes, the
// leave-one-load-out predictions, and OUT/calibrated.toml, OUT/summary.json and OUT/command.json.
// The same command again on its folder, or --resume DIR, continues from the journal.
#include <atomic>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/mohr_coulomb.hpp"
#include "calibration/calibration.hpp"
#include "io/shear_config.hpp"
#include "runs/run.hpp"

namespace dem::runs {

// The options of `shearbox calibrate` (its command.json holds the ones marked *).
struct CalibrateOptions {
  std::vector<std::string> measured;                          // * --measured (one file or several)
  std::string config;                                         // * --config
  std::vector<std::string> sets;                              // * --set
  std::string fit = "least_squares", bond_strength = "cohesion";  // * --fit, --bond-strength
  double fit_load = 0.0;                                      // * --fit-load
  int packings = 2;                                           // * --packings
  bool fit_friction = false, leave_one_out = true;            // * --fit-friction, --no-leave-one-out
  bool fit_friction_when_missed = true;                       // * --no-fit-friction clears it
  double friction_tolerance_deg = 1.0;                        // * --friction-tolerance
  // * --protocol: protocol.profile for every probe, set before --set ("fast" by default: it passed its
  // equivalence gate with the paper's, docs/benchmarks.md). Empty: the configuration's own (a folder
  // written before the option existed resumes so).
  std::string protocol = "fast";
  std::string out, resume;                                    // --out, --resume
  bool overwrite = false, force = false;                      // --overwrite, --force
};

struct CalibrationRun {
  CalibrateOptions options;  // as run (with --resume: as first given)
  io::SeriesConfig base;
  calibration::Measured measured;
  calibration::Options calibration_options;
  calibration::Result result;
  // The Mohr-Coulomb envelopes of the measured and of the calibrated model's peaks (on the shear area).
  analysis::MohrCoulomb measured_envelope, calibrated_envelope;
  // Leave one load out, per load: the relative error of the held-out peak, the bond radius without
  // it, and how that radius was found.
  std::vector<double> loo_error, loo_radius;
  std::vector<std::string> loo_how;
  std::size_t tests_run = 0, tests_from_journal = 0;
  std::filesystem::path folder;  // empty without --out
};

// Throws io::ConfigError before any work, Interrupted (the message says how to continue) or RunFailed.
CalibrationRun run_calibration(CalibrateOptions o, const std::atomic<bool>* stop, const Say& say);

// The steps' log and the report in the layout of the paper's Tables 1-3.
std::string calibration_report(const CalibrationRun& r);

}  // namespace dem::runs

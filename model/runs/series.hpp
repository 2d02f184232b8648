#pragma once
// The direct shear series as a run folder (docs/user-guide.md, "series"): one settled sample per packing
// (prepared through runner::TestRunner, saved as samples/seed_<s>.sample), every (packing, load) test on
// the runner's threads with its checkpoint, VTK frames and records, then the peaks, the Mohr-Coulomb
// envelope, summary.json, peaks.csv and the figures. A resumed run continues every test from its
// checkpoint and recomputes no finished one, bit for bit.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/series_peaks.hpp"
#include "io/shear_config.hpp"
#include "runs/run.hpp"

namespace dem::runs {

// What a series run is asked to do (the options of `shearbox series`).
struct SeriesOptions {
  std::string out, config, sample, resume;  // --out, --config, --sample, --resume
  std::vector<std::string> sets;            // --set KEY=VALUE
  int seeds = 0;                            // --seeds (0: series.seeds applies)
  double checkpoint_every = 60.0;           // [s] of wall time between checkpoints of each running test
  bool quiet = false, overwrite = false, force = false;
};


struct SeriesOutcome {
  std::filesystem::path folder;  // where the results are (the target folder, after an --overwrite commit)
  io::SeriesConfig config;
  analysis::SeriesPeaks peaks;
  double area_m2 = 0.0, run_time_s = 0.0;
};

// Runs the series; `stop` becoming true makes every running test write its checkpoint and stop
// (Interrupted, naming the folder to resume). Throws io::ConfigError before any work for a bad option,
// configuration, sample, checkpoint or folder.
SeriesOutcome run_series(const SeriesOptions& o, const std::atomic<bool>* stop, const Say& say);

// The comparison of a series with the paper's Tables 2 and 3 (text for the console).
std::string paper_comparison(const SeriesOutcome& r);

}  // namespace dem::runs

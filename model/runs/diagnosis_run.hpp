#pragma once
// `shearbox diagnose` as a run (docs/diagnosis.md): where the frozen base model departs from measured
// curves, which catalogue effect explains it (diagnosis/diagnosis.hpp), and the gain on held-out data
// or leave-one-load-out. Every shear test is kept in a probe journal (WORK/probes), so the same command
// again after an interruption reuses the finished tests. Writes the JSON, a report and the residuals
// (CSV and figure) beside it.
#include <atomic>
#include <string>
#include <vector>

#include "diagnosis/diagnosis.hpp"
#include "runs/run.hpp"

namespace dem::runs {

struct DiagnoseOptions {
  std::vector<std::string> measured;                 // --measured (one file or several)
  std::string check, config, json_out, work;  // --check, --config, --json, --work
  std::vector<std::string> sets;                        // --set
  int packings = 4;                                     // --packings
  double threshold = -10.0;                             // --threshold: delta_BIC an effect must reach
  bool dilation = false;                                // --dilation
  bool force = false;                                   // --force
  // --protocol: protocol.profile of every test, set before --set (so a --set of it wins): "fast" by
  // default, as calibrate's probes (it passed its equivalence gate, docs/benchmarks.md), or "paper".
  std::string protocol = "fast";
};

struct DiagnosisRun {
  diagnosis::Result result;
  std::string report;  // as written to <json stem>_report.txt
  std::string files;   // what was written, for the console
};

// Throws io::ConfigError before any work, Interrupted (the message says how to continue) or RunFailed.
DiagnosisRun run_diagnosis(const DiagnoseOptions& o, const std::atomic<bool>* stop, const Say& say);

}  // namespace dem::runs

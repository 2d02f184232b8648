// `shearbox diagnose`: which catalogue effect the frozen base model misses in measured curves, and the
// gain (runs/diagnosis_run.hpp).
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands/commands.hpp"
#include "io/toml_config.hpp"
#include "runs/diagnosis_run.hpp"

namespace shearbox {
namespace {

int run_diagnose(const dem::runs::DiagnoseOptions& o) {
  const auto say = [](const std::string& line) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  };
  try {
    const auto r = dem::runs::run_diagnosis(o, stop_on_signals(), say);
    std::printf("%swrote %s\n", r.report.c_str(), r.files.c_str());
    return 0;
  } catch (const dem::io::ConfigError& e) {  // refused before any work
    std::cerr << "shearbox diagnose: " << e.what() << "\n";
    return 2;
  } catch (const dem::Interrupted& e) {
    std::cerr << "shearbox diagnose: " << e.what() << "\n";
    return 130;
  } catch (const std::exception& e) {  // a test or a write failed; the probe journal keeps the finished tests
    std::cerr << "shearbox diagnose: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

Runner add_diagnose(CLI::App& app) {
  auto o = std::make_shared<dem::runs::DiagnoseOptions>();
  CLI::App* sub =
      app.add_subcommand("diagnose", "Find which catalogue effect the base model misses in measured curves, and the gain");
  sub->add_option("--measured", o->measured, "Training curves CSV: normal_load_N,displacement_m,shear_force_N[,dilation_m]; several files (e.g. one "
                  "per load) make one data set")
      ->required();
  sub->add_option("--check", o->check,
                  "Held-out curves CSV, one load or more (the gain is measured on them; default leave-one-load-out)");
  sub->add_option("--config", o->config, "Base TOML configuration, frozen (default: the paper's)");
  sub->add_option("--set", o->sets, "Override a key of the base (repeatable)");
  sub->add_option("--json", o->json_out, "Result JSON (the report, residual CSV and plot go beside it)")->required();
  sub->add_option("--packings", o->packings, "Packings of the base model, the noise floor (seeds base+100 ...; default 4)");
  sub->add_option("--threshold", o->threshold,
                  "delta_BIC an effect (and a second one) must reach to be named, -100 ... -2 (default -10; docs/diagnosis.md)");
  sub->add_flag("--dilation", o->dilation, "Fit the measured dilation_m beside the force (every training curve needs it)");
  sub->add_option("--work", o->work, "Probe journal folder (default OUT.json.d); rerun the command to resume");
  sub->add_option("--protocol", o->protocol,
                  "protocol.profile of every test: fast (default; equivalent to the paper's within its gate, "
                  "docs/benchmarks.md) or paper (the paper's step and shear speed); a --set of protocol.profile wins")
      ->check(CLI::IsMember({"paper", "fast"}));
  sub->add_flag("--force", o->force, "Run even when the memory or run-time estimate is beyond the guard's limit");
  return [sub, o] { return sub->parsed() ? run_diagnose(*o) : -1; };
}

}  // namespace shearbox

// `shearbox calibrate`: the paper's five-step calibration on measured direct shear data
// (runs/calibration_run.hpp), with the report in the layout of the paper's Tables 1-3.
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands/commands.hpp"
#include "io/toml_config.hpp"
#include "runs/calibration_run.hpp"

namespace shearbox {
namespace {

int run_calibrate(const dem::runs::CalibrateOptions& o) {
  const auto say = [](const std::string& line) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  };
  try {
    const auto r = dem::runs::run_calibration(o, stop_on_signals(), say);
    std::printf("%s", dem::runs::calibration_report(r).c_str());
    if (!r.folder.empty()) std::printf("wrote %s/calibrated.toml and summary.json\n", r.folder.string().c_str());
    return 0;
  } catch (const dem::io::ConfigError& e) {  // refused before any work
    std::cerr << "shearbox calibrate: " << e.what() << "\n";
    return 2;
  } catch (const dem::Interrupted& e) {
    std::cerr << "shearbox calibrate: " << e.what() << "\n";
    return 130;
  } catch (const std::exception& e) {  // a test or a write failed; the probe journal keeps the finished tests
    std::cerr << "shearbox calibrate: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

Runner add_calibrate(CLI::App& app) {
  auto o = std::make_shared<dem::runs::CalibrateOptions>();
  CLI::App* sub = app.add_subcommand("calibrate", "Calibrate the bond model to measured direct shear data (paper's steps 1-5)");
  auto* measured = sub->add_option("--measured", o->measured,
                                   "CSV: normal_load_N,peak_shear_force_N or normal_load_N,displacement_m,shear_force_N[,dilation_m] "
                                   "(units in the header: docs/user-guide.md); several files (e.g. one per load) make one data set");
  sub->add_option("--resume", o->resume,
                  "Continue the calibration whose --out was DIR (its command.json); finished tests are not rerun")
      ->excludes(measured);
  sub->add_option("--config", o->config, "Base TOML configuration (default: the paper's)");
  sub->add_option("--set", o->sets, "Override a key of the base (repeatable)");
  sub->add_option("--out", o->out, "Write DIR/calibrated.toml and DIR/summary.json");
  sub->add_option("--fit", o->fit, "Step 5: least_squares (all loads, default) or one_load");
  sub->add_option("--fit-load", o->fit_load, "Step 5 with --fit one_load: the load [N] (default the lowest)");
  sub->add_option("--packings", o->packings, "Packings every probe runs (seeds base+100 ...; default 2)");
  sub->add_option("--bond-strength", o->bond_strength,
                  "Step 2: cohesion (the paper: tau_c = measured cohesion, sigma_c = 2 tau_c; default) or configured");
  sub->add_flag("--fit-friction", o->fit_friction, "Step 6: also fit the ball-ball friction to the envelope's slope");
  sub->add_flag("!--no-fit-friction", o->fit_friction_when_missed,
                "Never run step 6 (by default it runs when the calibrated friction angle misses the measured one)");
  sub->add_option("--friction-tolerance", o->friction_tolerance_deg,
                  "Step 6 runs when the calibrated friction angle misses the measured one by more than this [deg] (default 1)")
      ->check(CLI::Range(0.0, 45.0));
  sub->add_option("--protocol", o->protocol,
                  "protocol.profile of every probe: fast (default; equivalent to the paper's within its gate, "
                  "docs/benchmarks.md) or paper (the paper's step and shear speed); a --set of protocol.profile wins")
      ->check(CLI::IsMember({"paper", "fast"}));
  sub->add_flag("!--no-leave-one-out", o->leave_one_out, "Skip the leave-one-load-out predictions");
  sub->add_flag("--overwrite", o->overwrite,
                "Replace a non-empty --out folder of another calibration (the old one stays until this one has finished)");
  sub->add_flag("--force", o->force, "Run even when the memory or run-time estimate is beyond the guard's limit");
  return [sub, o, measured] {
    if (!sub->parsed()) return -1;
    if (o->resume.empty() && measured->count() == 0) {
      std::cerr << "shearbox calibrate: --measured FILE.csv is required (or --resume DIR)\n";
      return 2;
    }
    return run_calibrate(*o);
  };
}

}  // namespace shearbox

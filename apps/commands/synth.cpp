// `shearbox synth`: synthetic measured data from the DEM (docs/diagnosis.md), with one catalogue effect turned
// on, for twin experiments: the curve CSV that `calibrate` and `diagnose` read.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "calibration/calibration.hpp"
#include "commands/commands.hpp"
#include "diagnosis/diagnosis.hpp"
#include "io/probe_journal.hpp"
#include "io/shear_config.hpp"
#include "io/toml_config.hpp"

namespace shearbox {
namespace {

struct SynthOptions {
  std::vector<double> loads{200.0, 400.0, 600.0};
  std::string effect = "none", config, out;
  std::vector<std::string> sets;
  unsigned seed = 1;
  double noise = 0.0;
  bool force = false;
};

int run_synth(const SynthOptions& o) {
  dem::io::SeriesConfig cfg;
  std::string name = o.effect;
  double value = 0.0;
  try {
    cfg = dem::io::load_series(o.config, o.sets);
    if (o.effect != "none") {
      const auto eq = o.effect.find('=');
      if (eq == std::string::npos)
        throw dem::io::ConfigError("--effect " + o.effect + " is not allowed: none or NAME=VALUE");
      name = o.effect.substr(0, eq);
      const std::string v = o.effect.substr(eq + 1);
      std::size_t used = 0;
      try {
        value = std::stod(v, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != v.size() || !(value > 0.0))
        throw dem::io::ConfigError("--effect " + o.effect + ": the value '" + v + "' is not allowed: a number > 0");
      dem::diagnosis::set_effect(cfg.box, name, value);
    }
    if (!(o.noise >= 0.0 && o.noise <= 0.5))
      throw dem::io::ConfigError("--noise " + std::to_string(o.noise) + " is not allowed: 0 ... 0.5 (relative to each curve's peak)");
    if (o.loads.empty()) throw dem::io::ConfigError("--loads: give at least one normal load [N]");
    dem::io::check_loads(cfg, o.loads, "--loads");
    cfg.box.seed = o.seed;
    dem::validate(cfg.box);
    dem::io::SeriesConfig run = cfg;
    run.normal_loads = o.loads;
    run.seeds = 1;
    dem::io::check_run_size(run, o.force);
    if (std::filesystem::is_directory(o.out))
      throw dem::io::ConfigError("--out " + o.out + " is a folder; give the name of the CSV file to write");
  } catch (const std::exception& e) {
    std::cerr << "shearbox synth: " << e.what() << "\n";
    return 2;
  }
  dem::runner::TestRunner sim(cfg.threads);
  sim.set_progress([](std::size_t done, std::size_t batch, double t, std::size_t before) {
    dem::io::print_test_progress("synth", done, batch, t, before);
  });
  std::vector<dem::calibration::Curve> curves;
  dem::calibration::simulate_measured(sim, cfg.box, o.loads, cfg.peak_window, o.noise, o.seed, &curves);
  std::ostringstream csv;
  csv.precision(10);
  csv << "# shearbox synth --effect " << o.effect << " --seed " << o.seed << " --noise " << o.noise
      << " (noise: white, sd = noise x each curve's peak, on the force only)\n";
  csv << "normal_load_N,displacement_m,shear_force_N,dilation_m\n";
  for (std::size_t l = 0; l < o.loads.size(); ++l)
    for (std::size_t k = 0; k < curves[l].displacement_m.size(); ++k)
      csv << o.loads[l] << ',' << curves[l].displacement_m[k] << ',' << curves[l].shear_force_N[k] << ','
          << (k < curves[l].dilation_m.size() ? curves[l].dilation_m[k] : 0.0) << '\n';
  try {
    dem::io::write_atomic(o.out, csv.str());
  } catch (const std::exception& e) {
    std::cerr << "shearbox synth: " << e.what() << "\n";
    return 1;
  }
  std::printf("shearbox synth: %zu curve(s), effect %s, packing seed %u, noise %g -> %s\n", o.loads.size(),
              o.effect.c_str(), o.seed, o.noise, o.out.c_str());
  return 0;
}

}  // namespace

Runner add_synth(CLI::App& app) {
  auto o = std::make_shared<SynthOptions>();
  CLI::App* sub = app.add_subcommand("synth", "Synthetic measured curves from the DEM, optionally with one catalogue effect");
  sub->add_option("--loads", o->loads, "Normal loads [N], comma separated (default 200,400,600)")->delimiter(',');
  sub->add_option("--effect", o->effect,
                  "none (default) or NAME=VALUE: machine_compliance [N/m], seating_offset [m], rolling_resistance [-], "
                  "box_friction [-]");
  sub->add_option("--seed", o->seed, "Packing seed of the synthetic specimen (and of the noise)");
  sub->add_option("--noise", o->noise, "White noise on the force, relative to each curve's peak (default 0)");
  sub->add_option("--out", o->out, "CSV to write: normal_load_N,displacement_m,shear_force_N,dilation_m")->required();
  sub->add_option("--config", o->config, "Base TOML configuration (default: the paper's)");
  sub->add_option("--set", o->sets, "Override a key (repeatable)");
  sub->add_flag("--force", o->force, "Run even when the memory or run-time estimate is beyond the guard's limit");
  return [sub, o] { return sub->parsed() ? run_synth(*o) : -1; };
}

}  // namespace shearbox

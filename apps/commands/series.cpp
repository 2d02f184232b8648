// `shearbox series` (and plain `shearbox`): the paper's direct shear series (runs/series.hpp) and its
// comparison with Tables 2 and 3; `shearbox config` and `shearbox check CONFIG` live here too.
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands/commands.hpp"
#include "experiments/shear_box.hpp"
#include "io/parameters.hpp"
#include "io/shear_config.hpp"
#include "io/toml_config.hpp"
#include "runs/series.hpp"

namespace shearbox {

namespace {

int run_series(const dem::runs::SeriesOptions& o) {
  const auto say = [](const std::string& line) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  };
  try {
    const auto r = dem::runs::run_series(o, stop_on_signals(), say);
    std::printf("%s", dem::runs::paper_comparison(r).c_str());
    std::printf("\nwrote %s/summary.json, config.toml, <load>/timeseries.csv, plots; run time %.1f s\n",
                r.folder.string().c_str(), r.run_time_s);
    return 0;
  } catch (const dem::io::ConfigError& e) {  // refused before any work
    std::cerr << "shearbox series: " << e.what() << "\n";
    return 2;
  } catch (const dem::Interrupted& e) {
    std::cerr << "shearbox series: " << e.what() << "\n";
    return 130;
  } catch (const std::exception& e) {  // a test or a write failed; what was written is kept
    std::cerr << "shearbox series: " << e.what() << "\n";
    return 1;
  }
}

struct CheckOptions {
  std::string config;
  std::vector<std::string> sets;
  bool force = false;
};

int run_check(const CheckOptions& o) {
  try {
    const auto cfg = dem::io::load_series(o.config, o.sets);
    const auto& b = cfg.box;
    const auto e = dem::io::estimate_run(cfg);
    const double tr = dem::rayleigh_time(b.soil, b.radius_min);
    std::printf("expected particles          %.0f\n", e.particles);
    std::printf("Rayleigh time (R_min)       %.4e s\n", tr);
    std::printf("dt / T_R                    %.3f (EDEM advises <= 0.2)\n", b.dt / tr);
    std::printf("steps: settling (cap)       %.3g\n", e.settle_steps);
    std::printf("steps: load + shear / load  %.3g\n", e.test_steps);
    std::printf("loads x seeds               %zu x %d\n", cfg.normal_loads.size(), cfg.seeds);
    std::printf("memory (estimate)           %.1f MiB\n", e.memory_bytes / (1 << 20));
    std::printf("run time (estimate)         %.0f s on %d thread(s) at %.1f us per particle-step\n", e.run_time_s,
                cfg.threads, dem::io::cost_per_particle_step_s * 1e6);
    dem::io::check_run_size(cfg, o.force);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "shearbox check: " << e.what() << "\n";
    return 2;
  }
}
}  // namespace

Runner add_series(CLI::App& app, bool* as_default) {
  auto o = std::make_shared<dem::runs::SeriesOptions>();
  CLI::App* sub = app.add_subcommand("series", "Run the direct shear series (the paper's, by default) and compare");
  sub->add_option("--out", o->out, "Run folder (default: runs/<date-time>)");
  sub->add_option("--config", o->config, "TOML configuration (see `shearbox config --dump`)");
  sub->add_option("--set", o->sets, "Override a key, e.g. --set protocol.shear_distance=0.004 (repeatable)");
  sub->add_option("--seeds", o->seeds, "Packings per load (overrides series.seeds)")->check(CLI::Range(1, 100));
  sub->add_option("--sample", o->sample,
                  "Reuse a settled, bonded sample saved by an earlier run (RUNDIR/samples/seed_<s>.sample), or start "
                  "from a packing: a LAMMPS data file (.data, atom_style sphere) or a particle CSV (.csv) of shearbox export");
  sub->add_option("--resume", o->resume,
                  "Continue the run in this folder (its config.toml): finished tests are kept, running ones "
                  "continue from their checkpoints, bit for bit");
  sub->add_option("--checkpoint-every", o->checkpoint_every,
                  "Seconds of wall time between the checkpoints of each running test (default 60)");
  sub->add_flag("--quiet", o->quiet, "No progress lines");
  sub->add_flag("--overwrite", o->overwrite,
                "Replace the results in a non-empty --out folder (the old ones stay until the new run has finished)");
  sub->add_flag("--force", o->force, "Run even when the memory or run-time estimate is beyond the guard's limit");
  return [sub, o, as_default] { return (sub->parsed() || *as_default) ? run_series(*o) : -1; };
}

Runner add_config(CLI::App& app) {
  auto dump = std::make_shared<bool>(false), reference = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand("config", "Configuration helpers");
  sub->add_flag("--dump", *dump, "Print the full default configuration (the paper's parameters) as TOML");
  sub->add_flag("--reference", *reference, "Print the configuration reference (every key, unit, range, meaning) as Markdown");
  return [sub, dump, reference] {
    if (!sub->parsed()) return -1;
    if (*dump == *reference) {
      std::cerr << "shearbox config: give one of --dump or --reference\n";
      return 2;
    }
    std::cout << (*dump ? dem::io::default_shear_toml() : dem::io::parameters_markdown());
    return 0;
  };
}

Runner add_check(CLI::App& app) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* sub = app.add_subcommand("check", "Print derived quantities of a configuration without running it");
  sub->add_option("config", o->config, "TOML configuration (default: the paper's)");
  sub->add_option("--set", o->sets, "Override a key (repeatable)");
  sub->add_flag("--force", o->force, "Accept a run beyond the memory or run-time guard (exit 0)");
  return [sub, o] { return sub->parsed() ? run_check(*o) : -1; };
}

}  // namespace shearbox

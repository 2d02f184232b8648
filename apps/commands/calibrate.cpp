// `shearbox calibrate`: the paper's five-step calibration (model/calibration) on measured direct
// shear data, with the report in the layout of the paper's Tables 1-3 and leave-one-load-out errors.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "analysis/mohr_coulomb.hpp"
#include "calibration/calibration.hpp"
#include "commands/commands.hpp"
#include "io/probe_journal.hpp"
#include "commands/run_folder.hpp"
#include "io/measured_data.hpp"
#include "io/shear_config.hpp"
#include "io/toml_config.hpp"
#include "version.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace shearbox {
namespace {

struct CalibrateOptions {
  std::string measured, config, out, resume, fit = "least_squares", bond_strength = "cohesion";
  std::vector<std::string> sets;
  double fit_load = 0.0;
  int packings = 2;
  bool fit_friction = false, leave_one_out = true, overwrite = false, force = false;
};

// SIGINT / SIGTERM: running tests stop at a consistent point; the journal keeps the finished ones.
std::atomic<bool> calibrate_stop{false};
extern "C" void calibrate_request_stop(int) { calibrate_stop.store(true); }

dem::calibration::Measured without(const dem::calibration::Measured& m, std::size_t l) {
  dem::calibration::Measured s;
  for (std::size_t k = 0; k < m.normal_loads_N.size(); ++k) {
    if (k == l) continue;
    s.normal_loads_N.push_back(m.normal_loads_N[k]);
    s.peak_shear_force_N.push_back(m.peak_shear_force_N[k]);
    if (!m.curves.empty()) s.curves.push_back(m.curves[k]);
  }
  return s;
}

json estimate_json(const dem::calibration::Estimate& e) {
  return {{"value", e.value}, {"ci95", {e.lo, e.hi}}, {"per_packing", e.per_packing}};
}

json options_json(const CalibrateOptions& o) {
  return {{"measured", fs::absolute(o.measured).string()}, {"config", o.config.empty() ? "" : fs::absolute(o.config).string()},
          {"set", o.sets}, {"fit", o.fit}, {"fit_load", o.fit_load}, {"packings", o.packings},
          {"fit_friction", o.fit_friction}, {"leave_one_out", o.leave_one_out}, {"bond_strength", o.bond_strength}};
}

// The command as it was first given, from DIR/command.json; every key is checked for its type.
void read_command(const fs::path& dir, CalibrateOptions& o) {
  const fs::path file = dir / "command.json";
  std::ifstream in(file);
  if (!in) throw dem::io::ConfigError("--resume " + dir.string() + ": no command.json there (was it a --out of calibrate?)");
  const json j = json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw dem::io::ConfigError(file.string() + " is not a JSON object");
  auto take = [&](const char* key, auto& field) {
    if (!j.contains(key)) return;
    try {
      field = j.at(key).get<std::decay_t<decltype(field)>>();
    } catch (const json::exception&) {
      throw dem::io::ConfigError(file.string() + ": \"" + key + "\" is " + j.at(key).dump() + ", not of the type " +
                                 "calibrate wrote there (compare with a fresh --out)");
    }
  };
  take("measured", o.measured);
  take("config", o.config);
  take("set", o.sets);
  take("fit", o.fit);
  take("fit_load", o.fit_load);
  take("packings", o.packings);
  take("fit_friction", o.fit_friction);
  take("bond_strength", o.bond_strength);
  take("leave_one_out", o.leave_one_out);
}

int run_calibrate(CalibrateOptions o) {
  dem::io::SeriesConfig cfg;
  dem::calibration::Measured m;
  dem::calibration::Options opt;
  std::unique_ptr<RunFolder> folder;
  try {
    if (!o.resume.empty()) {
      read_command(o.resume, o);
      o.out = o.resume;
    }
    cfg = dem::io::load_series(o.config, o.sets);
    const auto data = dem::io::read_measured(o.measured);
    dem::io::check_measured(data, cfg, o.measured);
    m = dem::io::to_measured(data);
    if (o.packings < 1 || o.packings > 20)
      throw dem::io::ConfigError("--packings " + std::to_string(o.packings) + " is not allowed: 1 ... 20");
    if (o.fit != "least_squares" && o.fit != "one_load")
      throw dem::io::ConfigError("--fit " + o.fit + " is not allowed: least_squares or one_load");
    if (o.bond_strength != "cohesion" && o.bond_strength != "configured")
      throw dem::io::ConfigError("--bond-strength " + o.bond_strength + " is not allowed: cohesion or configured");
    if (o.fit == "one_load" && o.fit_load != 0.0 &&
        std::find(m.normal_loads_N.begin(), m.normal_loads_N.end(), o.fit_load) == m.normal_loads_N.end())
      throw dem::io::ConfigError("--fit-load " + dem::io::format_number(o.fit_load) + " is not a load of " + o.measured);
    dem::io::SeriesConfig probe = cfg;  // one probe's tests: every measured load on every packing
    probe.normal_loads = m.normal_loads_N;
    probe.seeds = o.packings;
    dem::io::check_run_size(probe, o.force);
    if (!o.out.empty()) {
      // The same command again on its own folder continues it (the probe journal), as --resume does.
      CalibrateOptions before = o;
      const bool own = fs::exists(fs::path(o.out) / "command.json") && [&] {
        try {
          read_command(o.out, before);
        } catch (const dem::io::ConfigError&) {
          return false;
        }
        return options_json(before) == options_json(o);
      }();
      folder = std::make_unique<RunFolder>(o.out, own ? RunFolder::Mode::resume : RunFolder::Mode::fresh, o.overwrite,
                                           o.resume.empty() ? "--out" : "--resume");
    }
  } catch (const std::exception& e) {
    std::cerr << "shearbox calibrate: " << e.what() << "\n";
    return 2;
  }
  opt.seeds.clear();
  for (int k = 0; k < o.packings; ++k) opt.seeds.push_back(cfg.box.seed + 100 + static_cast<unsigned>(k));
  opt.fit = o.fit;
  opt.fit_load_N = o.fit_load;
  opt.area_m2 = dem::io::shear_area(cfg);
  opt.peak_window = cfg.peak_window;
  opt.fit_friction = o.fit_friction;
  opt.bond_strength = o.bond_strength;
  calibrate_stop.store(false);
  std::signal(SIGINT, calibrate_request_stop);
  std::signal(SIGTERM, calibrate_request_stop);
  dem::runner::TestRunner dem_sim(cfg.threads, &calibrate_stop);
  dem_sim.set_progress([](std::size_t done, std::size_t batch, double t, std::size_t before) {
    dem::io::print_test_progress("calibrate", done, batch, t, before);
  });
  std::unique_ptr<dem::io::ProbeJournal> journal;
  const fs::path out = folder ? folder->path() : fs::path();
  if (folder) {
    dem::io::write_atomic((out / "command.json").string(), options_json(o).dump(2) + "\n");
    journal = std::make_unique<dem::io::ProbeJournal>(dem_sim, out / "probes", cfg);
  }
  dem::calibration::Simulator& sim = dem_sim;
  const auto& loads = m.normal_loads_N;
  std::printf("shearbox calibrate: %zu loads (%s), %d packing(s) (seeds %u ...), step 5 by %s\n", loads.size(),
              m.curves.empty() ? "peaks only" : "curves", o.packings, opt.seeds.front(), o.fit.c_str());
  dem::calibration::Result r;
  std::vector<double> loo_error, loo_radius;
  std::vector<std::string> loo_how;
  try {
    r = dem::calibration::calibrate(m, cfg.box, opt, sim);
    if (o.leave_one_out && loads.size() >= 3)
      for (std::size_t l = 0; l < loads.size(); ++l) {
        // Peaks only, least squares, no step 6: step 5 is refitted on the peaks its probes measured
        // (no new probes); otherwise, or when that minimum is at the end of the probed radii, the
        // whole calibration is rerun without the load. Either way the held-out load is then simulated.
        dem::ShearBoxConfig cl = r.calibrated;
        const double rb = r.bond_radius_response.empty() || o.fit_friction  // step 6 saw every load
                              ? 0.0
                              : dem::calibration::refit_bond_radius(r.bond_radius_response, m.peak_shear_force_N, l);
        if (rb > 0.0) {
          cl.bond.radius = rb;
          loo_how.push_back("step 5 refitted on its probes' peaks");
        } else {
          cl = dem::calibration::calibrate(without(m, l), cfg.box, opt, sim).calibrated;
          loo_how.push_back("calibration rerun");
        }
        loo_radius.push_back(cl.bond.radius);
        double pk = 0.0;
        for (const auto& per : sim.shear(dem::calibration::with_packings(cl, opt.seeds), {loads[l]}))
          pk += dem::calibration::curve_peak(per[0], opt.peak_window) / double(opt.seeds.size());
        loo_error.push_back(pk / m.peak_shear_force_N[l] - 1.0);
      }
  } catch (const dem::Interrupted&) {
    std::cerr << "shearbox calibrate: interrupted; the finished tests are kept"
              << (!folder ? std::string(" only with --out")
                          : " in " + (out / "probes").string() + ". Continue with\n  shearbox calibrate --resume " + out.string())
              << "\n";
    return 130;
  } catch (const std::exception& e) {
    std::cerr << "shearbox calibrate: " << e.what() << "\n";
    return 1;
  }
  for (const auto& line : r.log) std::printf("  %s\n", line.c_str());

  const auto mc_meas = dem::analysis::fit_mohr_coulomb(loads, m.peak_shear_force_N, opt.area_m2);
  const auto mc_sim = dem::analysis::fit_mohr_coulomb(loads, r.simulated_peak_N, opt.area_m2);
  const auto& b = r.calibrated;
  std::printf("\nTable 1 (calibrated parameters; 95 %% intervals over the packings)\n");
  std::printf("%-34s %14s %14s %28s\n", "parameter", "paper", "base", "calibrated");
  std::printf("%-34s %14.4g %14.4g %14.4g [%.4g, %.4g]%s\n", "shear modulus [Pa]", 2.88e6, cfg.box.soil.shear_modulus(),
              r.shear_modulus_Pa.value, r.shear_modulus_Pa.lo, r.shear_modulus_Pa.hi,
              r.shear_modulus_fitted ? "" : " (not fitted: peaks only)");
  std::printf("%-34s %14.4g %14.4g %14.4g [%.4g, %.4g]\n", "bond radius [m]", 1.2e-3, cfg.box.bond.radius,
              r.bond_radius_m.value, r.bond_radius_m.lo, r.bond_radius_m.hi);
  std::printf("%-34s %14.4g %14.4g %14.4g\n", "bond normal strength [Pa]", 7.738e4, cfg.box.bond.normal_strength,
              b.bond.normal_strength);
  std::printf("%-34s %14.4g %14.4g %14.4g\n", "bond shear strength [Pa]", 3.869e4, cfg.box.bond.shear_strength,
              b.bond.shear_strength);
  std::printf("%-34s %14.4g %14.4g %14.4g\n", "bond stiffness S_n = S_t [Pa/m]", 1.2e7, cfg.box.bond.shear_stiffness,
              b.bond.shear_stiffness);
  std::printf("%-34s %14.4g %14.4g %14.4g\n", "contact radius / radius", 4.0 / 3.0, cfg.box.contact_radius_factor,
              b.contact_radius_factor);
  std::printf("%-34s %14.4g %14.4g %14.4g%s\n", "ball-ball friction", 0.6, cfg.box.friction_particle,
              b.friction_particle, r.friction_fitted ? "" : " (not fitted)");
  std::printf("\nTable 2 (peak shear force [N])\n%8s %12s %14s %10s %16s\n", "N [N]", "measured", "calibrated",
              "error", "leave-one-out");
  for (std::size_t l = 0; l < loads.size(); ++l)
    std::printf("%8g %12.2f %14.2f %9.1f%% %15s\n", loads[l], m.peak_shear_force_N[l], r.simulated_peak_N[l],
                100.0 * (r.simulated_peak_N[l] / m.peak_shear_force_N[l] - 1.0),
                l < loo_error.size() ? (std::to_string(100.0 * loo_error[l]).substr(0, 6) + " %").c_str() : "-");
  for (std::size_t l = 0; l < loo_radius.size(); ++l)
    std::printf("  leave-one-out without %g N: R_B = %.4g m (%s)\n", loads[l], loo_radius[l], loo_how[l].c_str());
  std::printf("\nTable 3 (Mohr-Coulomb on %.4e m^2)\n%-22s %12s %12s\n", opt.area_m2, "", "measured", "calibrated");
  std::printf("%-22s %12.4g %12.4g\n%-22s %12.2f %12.2f\n", "cohesion [Pa]", mc_meas.cohesion_Pa, mc_sim.cohesion_Pa,
              "friction angle [deg]", mc_meas.friction_angle_deg, mc_sim.friction_angle_deg);
  std::printf("(bond area pi R_B^2 = %.3g m^2 against the smallest sphere's cross-section %.3g m^2)\n",
              dem::pi * r.bond_radius_m.value * r.bond_radius_m.value, dem::pi * cfg.box.radius_min * cfg.box.radius_min);
  std::printf("%zu shear tests run, %zu taken from the probe journal\n", dem_sim.tests_run(),
              journal ? journal->reused() : std::size_t{0});

  if (folder) {
    dem::io::SeriesConfig cal = cfg;
    cal.box = r.calibrated;
    cal.box.seed = cfg.box.seed;
    const std::string calibrated_toml = dem::io::to_toml(cal);
    json jl = json::array();
    for (std::size_t l = 0; l < loads.size(); ++l) {
      std::vector<double> per;
      for (const auto& p : r.simulated_peak_per_packing_N) per.push_back(p[l]);
      jl.push_back({{"normal_load_N", loads[l]},
                    {"peak_shear_force_N", r.simulated_peak_N[l]},
                    {"peak_per_seed_N", per},
                    {"measured_peak_shear_force_N", m.peak_shear_force_N[l]},
                    {"relative_error", r.simulated_peak_N[l] / m.peak_shear_force_N[l] - 1.0}});
    }
    json summary = {
        {"version", dem::build::version},
        {"commit", dem::build::commit},
        {"law", cfg.box.law},
        {"loads", jl},
        {"mohr_coulomb", {{"cohesion_Pa", mc_sim.cohesion_Pa}, {"friction_angle_deg", mc_sim.friction_angle_deg},
                          {"r_squared", mc_sim.r_squared}, {"area_m2", mc_sim.area_m2}, {"intercept_N", mc_sim.intercept_N},
                          {"slope", mc_sim.slope}}},
        {"measured_mohr_coulomb", {{"cohesion_Pa", mc_meas.cohesion_Pa}, {"friction_angle_deg", mc_meas.friction_angle_deg}}},
        {"calibration",
         {{"shear_modulus_Pa", estimate_json(r.shear_modulus_Pa)},
          {"shear_modulus_fitted", r.shear_modulus_fitted},
          {"bond_radius_m", estimate_json(r.bond_radius_m)},
          {"bond_shear_strength_Pa", r.bond_shear_strength_Pa},
          {"bond_normal_strength_Pa", r.bond_normal_strength_Pa},
          {"bond_stiffness_Pa_m", r.bond_stiffness_Pa_m},
          {"stretch_allowance_m", r.stretch_allowance_m},
          {"contact_radius_factor", r.contact_radius_factor},
          {"friction_particle", r.friction_particle},
          {"friction_fitted", r.friction_fitted},
          {"fit", o.fit},
          {"seeds", opt.seeds},
          {"leave_one_out_relative_error", loo_error},
          {"leave_one_out_bond_radius_m", loo_radius},
          {"leave_one_out_method", loo_how},
          {"steps", r.log},
          {"shear_tests_run", dem_sim.tests_run()}}}};
    try {
      dem::io::write_all_atomic({{(out / "calibrated.toml").string(), calibrated_toml},
                                 {(out / "summary.json").string(), summary.dump(2) + "\n"}});
      folder->commit();
    } catch (const std::exception& e) {
      std::cerr << "shearbox calibrate: " << e.what() << "\n";
      return 1;
    }
    std::printf("wrote %s/calibrated.toml and summary.json\n", o.out.c_str());
  }
  return 0;
}
}  // namespace

Runner add_calibrate(CLI::App& app) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* sub = app.add_subcommand("calibrate", "Calibrate the bond model to measured direct shear data (paper's steps 1-5)");
  auto* measured = sub->add_option("--measured", o->measured,
                                   "CSV: normal_load_N,peak_shear_force_N or normal_load_N,displacement_m,shear_force_N[,dilation_m]");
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

#include "runs/calibration_run.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "analysis/mohr_coulomb.hpp"
#include "core/text.hpp"
#include "io/measured_data.hpp"
#include "io/parameters.hpp"
#include "io/probe_journal.hpp"
#include "io/toml_config.hpp"
#include "runner/test_runner.hpp"
#include "runs/run_folder.hpp"
#include "version.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace dem::runs {

namespace {

// The options command.json keeps, each once with its key: written by a run, read back by --resume, and
// compared to tell the same command again.
template <class Visit>
void command_fields(CalibrateOptions& o, Visit&& visit) {
  visit("measured", o.measured);
  visit("config", o.config);
  visit("set", o.sets);
  visit("fit", o.fit);
  visit("fit_load", o.fit_load);
  visit("packings", o.packings);
  visit("fit_friction", o.fit_friction);
  visit("fit_friction_when_missed", o.fit_friction_when_missed);
  visit("friction_tolerance_deg", o.friction_tolerance_deg);
  visit("leave_one_out", o.leave_one_out);
  visit("bond_strength", o.bond_strength);
  visit("protocol", o.protocol);
}

json command_json(CalibrateOptions o) {  // the paths made absolute
  for (auto& m : o.measured) m = fs::absolute(m).string();
  if (!o.config.empty()) o.config = fs::absolute(o.config).string();
  json j = json::object();
  command_fields(o, [&](const char* key, const auto& field) { j[key] = field; });
  if (o.measured.size() == 1) j["measured"] = o.measured.front();  // one file: a string, as before several were read
  return j;
}

// The command as it was first given, from DIR/command.json; every key is checked for its type.
void read_command(const fs::path& dir, CalibrateOptions& o) {
  const fs::path file = dir / "command.json";
  std::ifstream in(file);
  if (!in) throw io::ConfigError("--resume " + dir.string() + ": no command.json there (was it a --out of calibrate?)");
  json j = json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw io::ConfigError(file.string() + " is not a JSON object");
  if (j.contains("measured") && j["measured"].is_string()) j["measured"] = json::array({j["measured"]});
  // Written before step 6 ran by default: such a calibration continues as it began, without it.
  if (!j.contains("fit_friction_when_missed")) o.fit_friction_when_missed = false;
  // Written before --protocol existed: the probes ran the configuration's protocol.profile.
  if (!j.contains("protocol")) o.protocol.clear();
  command_fields(o, [&](const char* key, auto& field) {
    if (!j.contains(key)) return;
    try {
      field = j.at(key).get<std::decay_t<decltype(field)>>();
    } catch (const json::exception&) {
      throw io::ConfigError(file.string() + ": \"" + key + "\" is " + j.at(key).dump() + ", not of the type " +
                            "calibrate wrote there (compare with a fresh --out)");
    }
  });
}

calibration::Measured without(const calibration::Measured& m, std::size_t l) {
  calibration::Measured s;
  for (std::size_t k = 0; k < m.normal_loads_N.size(); ++k) {
    if (k == l) continue;
    s.normal_loads_N.push_back(m.normal_loads_N[k]);
    s.peak_shear_force_N.push_back(m.peak_shear_force_N[k]);
    if (!m.curves.empty()) s.curves.push_back(m.curves[k]);
  }
  return s;
}

json estimate_json(const calibration::Estimate& e) {
  return {{"value", e.value}, {"ci95", {e.lo, e.hi}}, {"per_packing", e.per_packing}};
}

json summary_json(const CalibrationRun& run) {
  const auto& r = run.result;
  const auto& m = run.measured;
  const auto& loads = m.normal_loads_N;
  const auto& mc_meas = run.measured_envelope;
  const auto& mc_sim = run.calibrated_envelope;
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
  return {{"version", build::version},
          {"commit", build::commit},
          {"law", run.base.box.law},
          {"protocol_profile", run.base.box.protocol_profile},
          {"loads", jl},
          {"mohr_coulomb", {{"cohesion_Pa", mc_sim.cohesion_Pa}, {"friction_angle_deg", mc_sim.friction_angle_deg},
                            {"r_squared", mc_sim.r_squared}, {"area_m2", mc_sim.area_m2}, {"intercept_N", mc_sim.intercept_N},
                            {"slope", mc_sim.slope}}},
          {"measured_mohr_coulomb", {{"cohesion_Pa", mc_meas.cohesion_Pa}, {"friction_angle_deg", mc_meas.friction_angle_deg}}},
          {"calibration",
           {{"shear_modulus_Pa", estimate_json(r.shear_modulus_Pa)},
            {"shear_modulus_fitted", r.shear_modulus_fitted},
            {"bond_radius_m", estimate_json(r.bond_radius_m)},
            {"bond_radius_brent_m", r.bond_radius_brent_m > 0.0 ? json(r.bond_radius_brent_m) : json(nullptr)},
            {"bond_shear_strength_Pa", r.bond_shear_strength_Pa},
            {"bond_normal_strength_Pa", r.bond_normal_strength_Pa},
            {"bond_stiffness_Pa_m", r.bond_stiffness_Pa_m},
            {"stretch_allowance_m", r.stretch_allowance_m},
            {"contact_radius_factor", r.contact_radius_factor},
            {"friction_particle", r.friction_particle},
            {"friction_fitted", r.friction_fitted},
            {"fit", run.options.fit},
            {"seeds", run.calibration_options.seeds},
            {"leave_one_out_relative_error", run.loo_error},
            {"leave_one_out_bond_radius_m", run.loo_radius},
            {"leave_one_out_method", run.loo_how},
            {"steps", r.log},
            {"steps_run", r.steps_run},
            {"bonds_enabled", run.base.box.bonds_enabled},
            {"shear_tests_run", run.tests_run}}}};
}

}  // namespace

CalibrationRun run_calibration(CalibrateOptions o, const std::atomic<bool>* stop, const Say& say) {
  CalibrationRun run;
  std::optional<RunFolder> folder;
  const auto [cfg, m] = before_any_work([&] {
    if (!o.resume.empty()) {
      read_command(o.resume, o);
      o.out = o.resume;
    }
    if (!o.protocol.empty() && o.protocol != "paper" && o.protocol != "fast")
      throw io::ConfigError("--protocol " + o.protocol + " is not allowed: paper or fast");
    std::vector<std::string> sets = o.sets;  // --protocol first, so that a --set of protocol.profile wins
    if (!o.protocol.empty()) sets.insert(sets.begin(), "protocol.profile=" + o.protocol);
    const io::SeriesConfig cfg = io::load_series(o.config, sets);
    const auto data = io::read_measured(o.measured, 2, io::shear_area(cfg));  // stresses on the series' area
    io::check_measured(data, cfg, io::joined(o.measured));
    const calibration::Measured m = io::to_measured(data);
    if (o.packings < 1 || o.packings > 20)
      throw io::ConfigError("--packings " + std::to_string(o.packings) + " is not allowed: 1 ... 20");
    if (o.fit != "least_squares" && o.fit != "one_load")
      throw io::ConfigError("--fit " + o.fit + " is not allowed: least_squares or one_load");
    if (o.bond_strength != "cohesion" && o.bond_strength != "configured")
      throw io::ConfigError("--bond-strength " + o.bond_strength + " is not allowed: cohesion or configured");
    if (o.fit == "one_load" && o.fit_load != 0.0 &&
        std::find(m.normal_loads_N.begin(), m.normal_loads_N.end(), o.fit_load) == m.normal_loads_N.end())
      throw io::ConfigError("--fit-load " + io::format_number(o.fit_load) + " is not a load of " + io::joined(o.measured));
    io::SeriesConfig probe = cfg;  // one probe's tests: every measured load on every packing
    probe.normal_loads = m.normal_loads_N;
    probe.seeds = o.packings;
    io::check_run_size(probe, o.force);
    if (!o.out.empty()) {
      // The same command again on its own folder continues it (the probe journal), as --resume does.
      CalibrateOptions before = o;
      const bool own = fs::exists(fs::path(o.out) / "command.json") && [&] {
        try {
          read_command(o.out, before);
        } catch (const io::ConfigError&) {
          return false;
        }
        return command_json(before) == command_json(o);
      }();
      folder.emplace(o.out, own ? RunFolder::Mode::resume : RunFolder::Mode::fresh, o.overwrite,
                     o.resume.empty() ? "--out" : "--resume");
    }
    return std::pair{cfg, m};
  });

  calibration::Options& opt = run.calibration_options;
  opt.seeds.clear();
  for (int k = 0; k < o.packings; ++k) opt.seeds.push_back(cfg.box.seed + 100 + static_cast<unsigned>(k));
  opt.fit = o.fit;
  opt.fit_load_N = o.fit_load;
  opt.area_m2 = io::shear_area(cfg);
  opt.peak_window = cfg.peak_window;
  opt.fit_friction = o.fit_friction;
  opt.fit_friction_when_missed = o.fit_friction_when_missed;
  opt.friction_angle_tolerance_deg = o.friction_tolerance_deg;
  opt.bond_strength = o.bond_strength;
  runner::TestRunner sim(cfg.threads, stop);
  sim.set_progress([](std::size_t done, std::size_t batch, double t, std::size_t before) {
    io::print_test_progress("calibrate", done, batch, t, before);
  });
  std::unique_ptr<io::ProbeJournal> journal;
  const fs::path out = folder ? folder->path() : fs::path();
  if (folder) {
    io::write_atomic((out / "command.json").string(), command_json(o).dump(2) + "\n");
    journal = std::make_unique<io::ProbeJournal>(sim, out / "probes", cfg);
  }
  const auto& loads = m.normal_loads_N;
  say(formatted("shearbox calibrate: %zu loads (%s), %d packing(s) (seeds %u ...), step 5 by %s, protocol %s", loads.size(),
              m.curves.empty() ? "peaks only" : "curves", o.packings, opt.seeds.front(), o.fit.c_str(),
              cfg.box.protocol_profile.c_str()));
  calibration::Result& r = run.result;
  try {
    r = calibration::calibrate(m, cfg.box, opt, sim);
    if (o.leave_one_out && loads.size() >= 3)
      for (std::size_t l = 0; l < loads.size(); ++l) {
        // Peaks only, least squares, no step 6: step 5 is refitted on the peaks its probes measured
        // (no new probes); otherwise, or when that minimum is at the end of the probed radii, the
        // whole calibration is rerun without the load. Either way the held-out load is then simulated.
        ShearBoxConfig cl = r.calibrated;
        const double rb = r.bond_radius_response.empty() || r.friction_fitted  // step 6 saw every load
                              ? 0.0
                              : calibration::refit_bond_radius(r.bond_radius_response, m.peak_shear_force_N, l);
        if (rb > 0.0) {
          cl.bond.radius = rb;
          run.loo_how.push_back("step 5 refitted on its probes' peaks");
        } else {
          cl = calibration::calibrate(without(m, l), cfg.box, opt, sim).calibrated;
          run.loo_how.push_back("calibration rerun");
        }
        run.loo_radius.push_back(cl.bond.radius);
        double pk = 0.0;
        for (const auto& per : sim.shear(calibration::with_packings(cl, opt.seeds), {loads[l]}))
          pk += calibration::curve_peak(per[0], opt.peak_window) / double(opt.seeds.size());
        run.loo_error.push_back(pk / m.peak_shear_force_N[l] - 1.0);
      }
  } catch (const Interrupted&) {
    throw Interrupted("interrupted; the finished tests are kept" +
                      (!folder ? std::string(" only with --out")
                               : " in " + (out / "probes").string() + ". Continue with\n  shearbox calibrate --resume " +
                                     out.string()));
  } catch (const std::exception& e) {
    throw RunFailed(e.what());
  }
  run.options = o;
  run.base = cfg;
  run.measured = m;
  run.measured_envelope = analysis::fit_mohr_coulomb(loads, m.peak_shear_force_N, opt.area_m2);
  run.calibrated_envelope = analysis::fit_mohr_coulomb(loads, r.simulated_peak_N, opt.area_m2);
  run.tests_run = sim.tests_run();
  run.tests_from_journal = journal ? journal->reused() : 0;
  if (folder) {
    io::SeriesConfig cal = cfg;
    cal.box = r.calibrated;
    cal.box.seed = cfg.box.seed;
    try {
      io::write_all_atomic({{(out / "calibrated.toml").string(), io::to_toml(cal)},
                            {(out / "summary.json").string(), summary_json(run).dump(2) + "\n"}});
      folder->commit();
    } catch (const std::exception& e) {
      throw RunFailed(e.what());
    }
    run.folder = o.out;
  }
  return run;
}

std::string calibration_report(const CalibrationRun& run) {
  const auto& r = run.result;
  const auto& m = run.measured;
  const auto& cfg = run.base;
  const auto& loads = m.normal_loads_N;
  const double area = run.calibration_options.area_m2;
  const auto& mc_meas = run.measured_envelope;
  const auto& mc_sim = run.calibrated_envelope;
  const auto& b = r.calibrated;
  std::string t;
  for (const auto& line : r.log) t += "  " + line + "\n";
  t += "\nTable 1 (calibrated parameters; 95 % intervals over the packings)\n";
  t += formatted("%-34s %14s %14s %28s\n", "parameter", "paper", "base", "calibrated");
  t += formatted("%-34s %14.4g %14.4g %14.4g [%.4g, %.4g]%s\n", "shear modulus [Pa]", 2.88e6, cfg.box.soil.shear_modulus(),
               r.shear_modulus_Pa.value, r.shear_modulus_Pa.lo, r.shear_modulus_Pa.hi,
               r.shear_modulus_fitted ? "" : " (not fitted: peaks only)");
  if (!cfg.box.bonds_enabled) t += "  (bonds.enabled = false: no bond parameters; the bond rows are the configured ones, unused)\n";
  t += formatted("%-34s %14.4g %14.4g %14.4g [%.4g, %.4g]\n", "bond radius [m]", 1.2e-3, cfg.box.bond.radius,
               r.bond_radius_m.value, r.bond_radius_m.lo, r.bond_radius_m.hi);
  t += formatted("%-34s %14.4g %14.4g %14.4g\n", "bond normal strength [Pa]", 7.738e4, cfg.box.bond.normal_strength,
               b.bond.normal_strength);
  t += formatted("%-34s %14.4g %14.4g %14.4g\n", "bond shear strength [Pa]", 3.869e4, cfg.box.bond.shear_strength,
               b.bond.shear_strength);
  t += formatted("%-34s %14.4g %14.4g %14.4g\n", "bond stiffness S_n = S_t [Pa/m]", 1.2e7, cfg.box.bond.shear_stiffness,
               b.bond.shear_stiffness);
  t += formatted("%-34s %14.4g %14.4g %14.4g\n", "contact radius / radius", 4.0 / 3.0, cfg.box.contact_radius_factor,
               b.contact_radius_factor);
  t += formatted("%-34s %14.4g %14.4g %14.4g%s\n", "ball-ball friction", 0.6, cfg.box.friction_particle, b.friction_particle,
               r.friction_fitted ? "" : " (not fitted)");
  t += formatted("\nTable 2 (peak shear force [N])\n%8s %12s %14s %10s %16s\n", "N [N]", "measured", "calibrated", "error",
               "leave-one-out");
  for (std::size_t l = 0; l < loads.size(); ++l)
    t += formatted("%8g %12.2f %14.2f %9.1f%% %15s\n", loads[l], m.peak_shear_force_N[l], r.simulated_peak_N[l],
                 100.0 * (r.simulated_peak_N[l] / m.peak_shear_force_N[l] - 1.0),
                 l < run.loo_error.size() ? (std::to_string(100.0 * run.loo_error[l]).substr(0, 6) + " %").c_str() : "-");
  for (std::size_t l = 0; l < run.loo_radius.size(); ++l)
    t += formatted("  leave-one-out without %g N: R_B = %.4g m (%s)\n", loads[l], run.loo_radius[l], run.loo_how[l].c_str());
  t += formatted("\nTable 3 (Mohr-Coulomb on %.4e m^2)\n%-22s %12s %12s\n", area, "", "measured", "calibrated");
  t += formatted("%-22s %12.4g %12.4g\n%-22s %12.2f %12.2f\n", "cohesion [Pa]", mc_meas.cohesion_Pa, mc_sim.cohesion_Pa,
               "friction angle [deg]", mc_meas.friction_angle_deg, mc_sim.friction_angle_deg);
  t += formatted("(bond area pi R_B^2 = %.3g m^2 against the smallest sphere's cross-section %.3g m^2)\n",
               pi * r.bond_radius_m.value * r.bond_radius_m.value, pi * cfg.box.radius_min * cfg.box.radius_min);
  t += formatted("%zu shear tests run, %zu taken from the probe journal; protocol.profile %s\n", run.tests_run,
                 run.tests_from_journal, cfg.box.protocol_profile.c_str());
  return t;
}

}  // namespace dem::runs

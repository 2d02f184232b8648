#include "runs/diagnosis_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/measured_data.hpp"
#include "io/probe_journal.hpp"
#include "io/toml_config.hpp"
#include "runner/test_runner.hpp"
#include "runs/gnuplot.hpp"
#include "runs/run_folder.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace dem::runs {

namespace {
// parameter {name, value, ci95, ci_method, ci95_fit, packing_sd_log} (diagnosis.hpp: how ci95 is made).
json parameter_json(const std::string& name, double v, double lo, double hi, double fit_lo, double fit_hi, double sd_log) {
  if (name.empty() || name == "none")
    return {{"name", "none"}, {"value", nullptr}, {"ci95", nullptr}, {"ci_method", nullptr}};
  return {{"name", name},           {"value", v},
          {"ci95", {lo, hi}},       {"ci_method", diagnosis::ci_method},
          {"ci95_fit", {fit_lo, fit_hi}}, {"packing_sd_log", sd_log}};
}

}  // namespace

DiagnosisRun run_diagnosis(const DiagnoseOptions& o, const std::atomic<bool>* stop, const Say& say) {
  io::SeriesConfig cfg;
  calibration::Measured train, check;
  before_any_work([&] {
    if (fs::is_directory(o.json_out))
      throw io::ConfigError("--json " + o.json_out + " is a folder; give the name of the JSON file to write");
    if (const fs::path parent = fs::absolute(o.json_out).parent_path(); !fs::is_directory(parent))
      throw io::ConfigError("--json " + o.json_out + ": the folder " + parent.string() + " does not exist");
    if (o.protocol != "paper" && o.protocol != "fast")
      throw io::ConfigError("--protocol " + o.protocol + " is not allowed: paper or fast");
    std::vector<std::string> sets = o.sets;  // --protocol first, so that a --set of protocol.profile wins
    sets.insert(sets.begin(), "protocol.profile=" + o.protocol);
    cfg = io::load_series(o.config, sets);
    const auto train_data = io::read_measured(o.measured, 2, io::shear_area(cfg));  // stresses on the series' area
    io::check_measured(train_data, cfg, io::joined(o.measured));
    train = io::to_measured(train_data);
    if (!o.check.empty()) {
      const auto check_data = io::read_measured(o.check, 1, io::shear_area(cfg));  // held out: predicted, never fitted
      io::check_measured(check_data, cfg, o.check);
      check = io::to_measured(check_data);
    }
    if (o.packings < 2 || o.packings > 20)
      throw io::ConfigError("--packings " + std::to_string(o.packings) + " is not allowed: 2 ... 20");
    if (!(o.threshold >= -100.0 && o.threshold <= -2.0))
      throw io::ConfigError("--threshold " + (std::ostringstream{} << o.threshold).str() +
                            " is not allowed: a delta_BIC from -100 to -2 (-2 ... -6 is 'positive', below -10 'very strong' "
                            "evidence on the Kass & Raftery scale)");
    if (!check.normal_loads_N.empty() && check.curves.empty())
      throw io::ConfigError("--check " + o.check + ": held-out data must be curves, not peaks");
    io::SeriesConfig probe = cfg;  // one probe's tests: every training and held-out load on every packing
    probe.normal_loads = train.normal_loads_N;
    for (double l : check.normal_loads_N)
      if (std::find(probe.normal_loads.begin(), probe.normal_loads.end(), l) == probe.normal_loads.end())
        probe.normal_loads.push_back(l);
    probe.seeds = o.packings;
    io::check_run_size(probe, o.force);
  });
  diagnosis::Options opt;
  opt.dilation = o.dilation;
  opt.delta_bic_threshold = o.threshold;
  opt.seeds.clear();
  for (int k = 0; k < o.packings; ++k) opt.seeds.push_back(cfg.box.seed + 100 + static_cast<unsigned>(k));
  const fs::path work = o.work.empty() ? fs::path(o.json_out + ".d") : fs::path(o.work);
  std::optional<RunFolder> folder;
  before_any_work([&] { folder.emplace(work, RunFolder::Mode::cache, false, "--work"); });
  runner::TestRunner dem_sim(cfg.threads, stop);
  dem_sim.set_progress([](std::size_t done, std::size_t batch, double t, std::size_t before) {
    io::print_test_progress("diagnose", done, batch, t, before);
  });
  io::ProbeJournal journal(dem_sim, work / "probes", cfg);
  say("shearbox diagnose: " + std::to_string(train.normal_loads_N.size()) + " training load(s), " +
      (check.normal_loads_N.empty() ? std::string("leave-one-load-out") : std::to_string(check.normal_loads_N.size()) + " held-out load(s)") +
      ", " + std::to_string(o.packings) + " packings of the frozen base model, protocol " + cfg.box.protocol_profile);
  calibration::Simulator& sim = dem_sim;
  diagnosis::Result r;
  try {
    r = diagnosis::diagnose(train, check, cfg.box, opt, sim);
  } catch (const Interrupted&) {
    throw Interrupted("interrupted; the finished tests are in \"" + (work / "probes").string() +
                      "\"; run the same command again to continue");
  } catch (const std::exception& e) {
    throw RunFailed(e.what());
  }

  json j;
  j["effect"] = r.effect;
  j["protocol_profile"] = cfg.box.protocol_profile;
  j["parameter"] = parameter_json(r.effect, r.value, r.ci_lo, r.ci_hi, r.fit_lo, r.fit_hi, r.packing_sd_log);
  j["candidates"] = json::array();
  for (const auto& c : r.candidates)
    j["candidates"].push_back({{"effect", c.effect}, {"delta_bic", c.delta_bic},
                               {"parameter", parameter_json(c.effect, c.value, c.ci_lo, c.ci_hi, c.fit_lo, c.fit_hi, c.packing_sd_log)},
                               {"null_delta_bic", c.null_delta_bic}, {"threshold", c.threshold}});
  // Effect sets, best first: {names, parameters [{name, value}], delta_bic, chosen}; effect_set: the chosen names.
  j["effects"] = json::array();
  for (const auto& e : r.effect_sets) {
    json ps = json::array();
    for (std::size_t k = 0; k < e.names.size(); ++k) ps.push_back({{"name", e.names[k]}, {"value", e.values[k]}});
    j["effects"].push_back({{"names", e.names}, {"parameters", ps}, {"delta_bic", e.delta_bic}, {"chosen", e.chosen}});
  }
  j["effect_set"] = r.effect_set;
  j["gain"] = {{"rmse_before_N", r.rmse_before_N}, {"rmse_after_N", r.rmse_after_N}, {"on", r.gain_on}};
  j["rule"] = "name the effect with the lowest delta_BIC among those at or below their threshold: " +
              std::to_string(opt.delta_bic_threshold) +
              (opt.packing_null && opt.seeds.size() >= 3 ? ", and below the effect's delta_BIC with each base packing as the data (null_delta_bic)"
                                                         : std::string()) +
              "; BIC = chi2 n_eff / n + k ln n_eff, n_eff = n (1 - rho) / (1 + rho)";
  j["noise_model"] = {{"points", r.n_points}, {"n_eff", r.n_eff}, {"lag1_correlation", r.rho},
                      {"data_noise_N", r.noise_N}, {"packings", opt.seeds},
                      {"channels", r.dilation_channel ? json{"shear_force", "dilation"} : json{"shear_force"}},
                      {"dilation_lag1_correlation", r.dilation_channel ? json(r.rho_dilation) : json(nullptr)},
                      {"packing_strength_sd", r.strength_sd}, {"packing_stiffness_sd", r.stiffness_sd}};
  j["residuals"] = json::array();
  for (const auto& lr : r.residuals)
    j["residuals"].push_back({{"normal_load_N", lr.normal_load_N}, {"rmse_N", lr.rmse_N}, {"mean_N", lr.mean_N},
                              {"noise_floor_N", lr.noise_floor_N},
                              {"mean_by_range_N", {{"first_third", lr.early_N}, {"second_third", lr.middle_N},
                                                   {"last_third", lr.late_N}}}});
  // JSON has no NaN: a part that cannot be compared is null.
  auto num = [](double v) { return std::isnan(v) ? json() : json(v); };
  j["curve_parts"] = json::array();
  for (const auto& c : r.curve_parts)
    j["curve_parts"].push_back(
        {{"normal_load_N", c.normal_load_N},
         {"initial_stiffness", {{"measured_N_m", num(c.gradient_measured_N_m)}, {"base_N_m", num(c.gradient_base_N_m)},
                                {"relative_error", num(c.gradient_base_N_m / c.gradient_measured_N_m - 1.0)},
                                {"range_m", opt.gradient_range_m}}},
         {"peak", {{"measured_N", c.peak_measured_N}, {"base_N", c.peak_base_N},
                   {"relative_error", c.peak_base_N / c.peak_measured_N - 1.0},
                   {"at_measured_m", c.peak_at_measured_m}, {"at_base_m", c.peak_at_base_m}}},
         {"post_peak", {{"mean_residual_N", num(c.post_peak_mean_N)}}},
         {"dilation", {{"measured_m", num(c.dilation_measured_m)}, {"base_m", num(c.dilation_base_m)}}}});
  j["log"] = r.log;
  j["tests"] = {{"run", dem_sim.tests_run()}, {"from_journal", journal.reused()}};

  // The human-readable report and the residual plot beside the JSON.
  fs::path stem = fs::path(o.json_out);
  stem.replace_extension("");
  std::ostringstream rep;
  rep << "shearbox diagnose --measured " << io::joined(o.measured) << (o.check.empty() ? "" : " --check " + o.check)
      << " (protocol.profile " << cfg.box.protocol_profile << ")\n\n";
  rep << "Base model against the data (residual = measured - base mean of " << opt.seeds.size() << " packings)\n";
  rep << "   N [N]   rmse [N]   mean [N]   floor [N]   by range: first / second / last third [N]\n";
  char line[256];
  for (const auto& lr : r.residuals) {
    std::snprintf(line, sizeof line, "%8.1f %10.3f %10.3f %11.3f   %8.3f / %8.3f / %8.3f\n", lr.normal_load_N, lr.rmse_N,
                  lr.mean_N, lr.noise_floor_N, lr.early_N, lr.middle_N, lr.late_N);
    rep << line;
  }
  rep << "\nWhere the base model misses (base against measured, by part of the curve)\n";
  rep << "   N [N]   initial stiffness [N/mm]        peak [N] (at [mm])                 post-peak    dilation at the end [mm]\n";
  for (const auto& c : r.curve_parts) {
    char post[32], dil[64], stiff[64];
    if (std::isnan(c.gradient_measured_N_m))
      std::snprintf(stiff, sizeof stiff, "%-30s", "   too few points in range");
    else
      std::snprintf(stiff, sizeof stiff, "%8.2f vs %8.2f (%+6.1f %%)", 1e-3 * c.gradient_base_N_m,
                    1e-3 * c.gradient_measured_N_m, 100.0 * (c.gradient_base_N_m / c.gradient_measured_N_m - 1.0));
    if (std::isnan(c.post_peak_mean_N))
      std::snprintf(post, sizeof post, "%12s", "none");
    else
      std::snprintf(post, sizeof post, "%+10.2f N", c.post_peak_mean_N);
    if (std::isnan(c.dilation_measured_m))
      std::snprintf(dil, sizeof dil, "%s", "not measured");
    else
      std::snprintf(dil, sizeof dil, "%.3f vs %.3f", 1e3 * c.dilation_base_m, 1e3 * c.dilation_measured_m);
    std::snprintf(line, sizeof line, "%8.1f   %s   %7.2f vs %7.2f (%+6.1f %%, %.2f vs %.2f)  %s    %s\n",
                  c.normal_load_N, stiff, c.peak_base_N, c.peak_measured_N,
                  100.0 * (c.peak_base_N / c.peak_measured_N - 1.0), 1e3 * c.peak_at_base_m, 1e3 * c.peak_at_measured_m,
                  post, dil);
    rep << line;
  }
  rep << "  (post-peak: mean of measured - base after the measured peak; none when the data peak in the last tenth)\n";
  rep << "\nCandidates (delta_BIC < 0 favours the effect; named when <= its threshold: " << opt.delta_bic_threshold
      << ", or the lowest delta_BIC a base packing reached for it as the data)\n";
  for (const auto& c : r.candidates) {
    std::snprintf(line, sizeof line, "  %-20s delta_BIC %10.2f   threshold %9.2f   value %.4g  ci95 [%.4g, %.4g] (fit alone [%.4g, %.4g])\n",
                  c.effect.c_str(), c.delta_bic, c.threshold, c.value, c.ci_lo, c.ci_hi, c.fit_lo, c.fit_hi);
    rep << line;
  }
  rep << "\nEffect sets, best first (a pair is chosen when its delta_BIC is " << -opt.delta_bic_threshold
      << " below the single choice's)\n";
  for (const auto& e : r.effect_sets) {
    std::string names = e.names.empty() ? "none" : "";
    for (std::size_t k = 0; k < e.names.size(); ++k)
      names += (k ? " + " : "") + e.names[k] + " = " + io::format_number(e.values[k]);
    std::snprintf(line, sizeof line, "  %s delta_BIC %10.2f   %s\n", e.chosen ? "*" : " ", e.delta_bic, names.c_str());
    rep << line;
  }
  rep << "\nNamed: " << r.effect;
  if (r.effect != "none") rep << " = " << r.value << " [" << r.ci_lo << ", " << r.ci_hi << "]";
  std::snprintf(line, sizeof line, "\nGain on %s: RMSE %.3f N -> %.3f N\n", r.gain_on.c_str(), r.rmse_before_N,
                r.rmse_after_N);
  rep << line << "\nLog\n";
  for (const auto& l : r.log) rep << "  " << l << "\n";
  std::ostringstream pts;
  pts << "normal_load_N,displacement_m,measured_N,base_N,extended_N,noise_sd_N\n";
  for (std::size_t l = 0; l < r.training_points.size(); ++l) {
    for (const auto& p : r.training_points[l])
      pts << r.residuals[l].normal_load_N << ',' << p.x << ',' << p.measured << ',' << p.base << ',' << p.extended
          << ',' << p.sd << '\n';
    pts << "\n\n";  // gnuplot data blocks, one per load
  }
  try {
    io::write_all_atomic({{o.json_out, j.dump(2) + "\n"},
                          {stem.string() + "_report.txt", rep.str()},
                          {stem.string() + "_residuals.csv", pts.str()}});
  } catch (const std::exception& e) {
    throw RunFailed(e.what());
  }
  // The residual plot, run beside the JSON (the script names its files relative to that folder).
  const fs::path folder_of_json = stem.has_parent_path() ? stem.parent_path() : fs::path(".");
  const std::string name = stem.filename().string();
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1000,700\nset output '" << name << "_residuals.png'\n"
     << "set datafile separator ','\nset key top left\nset xlabel 'recorded displacement [mm]'\n"
     << "set ylabel 'residual measured - model [N]'\nset title 'diagnose: residuals by load (band: noise floor)'\n"
     << "plot for [b=0:" << (r.training_points.size() - 1) << "] '" << name
     << "_residuals.csv' index b using ($2*1000):($3-$4) with lines title sprintf('base, load %d', b+1), \\\n"
     << "     for [b=0:" << (r.training_points.size() - 1) << "] '' index b using ($2*1000):($3-$5) with lines dt 2 "
     << "title sprintf('extended, load %d', b+1), \\\n"
     << "     '' index 0 using ($2*1000):6 with lines lc 'grey' title 'noise floor (load 1)', '' index 0 using "
        "($2*1000):(-$6) with lines lc 'grey' notitle\n";
  plot_with_gnuplot(folder_of_json, name + "_residuals.gp", gp.str(), "shearbox diagnose");
  DiagnosisRun run;
  run.result = r;
  run.report = rep.str();
  run.files = o.json_out + ", " + stem.string() + "_report.txt, _residuals.csv/.png";
  return run;
}

}  // namespace dem::runs

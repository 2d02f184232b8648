#include "runs/series.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iterator>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/text.hpp"
#include "io/parameters.hpp"
#include "io/state_codec.hpp"
#include "io/lammps_data.hpp"
#include "io/toml_config.hpp"
#include "io/vtk.hpp"
#include "paper_reference.hpp"
#include "runner/test_runner.hpp"
#include "runs/gnuplot.hpp"
#include "runs/run_folder.hpp"
#include "version.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace dem::runs {

namespace {

std::string load_name(double load) {
  std::ostringstream o;
  o << load;
  return o.str();
}

std::string timeseries_csv(const ShearResult& r) {
  std::ostringstream o;
  o.precision(10);
  o << "time_s,shear_displacement_m,shear_force_N,normal_force_N,dilation_m,intact_bonds,disk_height_m,"
       "fixed_part_force_N,force_ring_N,force_rim_N,force_disk_N,bond_shear_N,contacts,wall_contacts,"
       "kinetic_energy_J,escaped,max_overlap_ratio\n";
  for (const auto& q : r.records)
    o << q.time_s << ',' << q.shear_displacement_m << ',' << q.shear_force_N << ',' << q.normal_force_N << ','
      << q.dilation_m << ',' << q.intact_bonds << ',' << q.disk_height_m << ',' << q.fixed_part_force_N << ','
      << q.force_ring_N << ',' << q.force_rim_N << ',' << q.force_disk_N << ',' << q.bond_shear_N << ',' << q.contacts
      << ',' << q.wall_contacts << ',' << q.kinetic_energy_J << ',' << q.escaped << ',' << q.max_overlap_ratio << '\n';
  return o.str();
}

std::string breaks_csv(const ShearResult& r) {
  std::ostringstream o;
  o.precision(10);
  o << "time_s,i,j,criterion,sigma_Pa,tau_Pa,x_m,y_m,z_m\n";
  for (const auto& b : r.breaks)
    o << b.time << ',' << b.i << ',' << b.j << ',' << failure_name(b.mode) << ',' << b.sigma << ',' << b.tau << ','
      << b.position.x() << ',' << b.position.y() << ',' << b.position.z() << '\n';
  return o.str();
}

json finite(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

bool on_paper_rig(const io::SeriesConfig& cfg) {
  return cfg.box.box_radius == ShearBoxConfig{}.box_radius && cfg.box.ring_height == ShearBoxConfig{}.ring_height;
}

// The figures (gnuplot, run inside the run folder): every packing's curve in the shear-force and
// dilation figures (one colour per load); the Mohr-Coulomb figure with the mean peaks and their sd over
// packings as error bars, c, phi and R^2 in the legend, and the fitted line only where a fit exists
// (two loads or more); the paper's points and lines only on the paper's rig.
std::string figures_script(const io::SeriesConfig& cfg, const analysis::SeriesPeaks& pk) {
  const auto& loads = cfg.normal_loads;
  // Forces in N, or (figure_axes = "stress") stresses in kPa on the Mohr-Coulomb area: k = 1e-3 / A.
  const bool stress = cfg.figure_axes == "stress";
  const double k_force = stress ? 1e-3 / io::shear_area(cfg) : 1.0;
  const std::string force_unit = stress ? "[kPa]" : "[N]";
  const std::string scaled_force = stress ? "($3*" + io::format_number(k_force) + ")" : "3";
  auto curves = [&](const char* column) {
    std::ostringstream o;
    for (std::size_t k = 0; k < loads.size(); ++k)
      for (int s = 0; s < cfg.seeds; ++s) {
        fs::path file = fs::path(load_name(loads[k]));
        if (s > 0) file /= "seed_" + std::to_string(cfg.box.seed + static_cast<unsigned>(s));
        o << (k || s ? ", " : "") << "'" << (file / "timeseries.csv").string() << "' skip 1 using ($2*1000):" << column
          << " with lines lw " << (s ? 1 : 2) << " lc " << k + 1
          << (s ? std::string(" notitle") : " title '" + load_name(loads[k]) + " N" +
                                                (cfg.seeds > 1 ? " (" + std::to_string(cfg.seeds) + " packings)" : "") + "'");
      }
    return o.str();
  };
  std::ostringstream g;
  g << "set terminal pngcairo size 900,600\nset datafile separator ','\nset key top left\nset grid\n";
  g << "set output 'shear_force.png'\nset xlabel 'shear displacement [mm]'\n"
    << "set ylabel '" << (stress ? "shear stress " : "shear force ") << force_unit
    << "'\nset title 'Shear " << (stress ? "stress" : "force") << " against displacement (cf. the paper, Fig. 4)'\nplot "
    << curves(scaled_force.c_str());
  g << "\nset output 'dilation.png'\nset ylabel 'dilation of the disk [mm]'\n"
    << "set title 'Dilation (disk height change) against displacement'\nplot " << curves("($5*1000)");
  const bool paper_rig = on_paper_rig(cfg);
  const double max_load = *std::max_element(loads.begin(), loads.end());
  const double x_max = 1.15 * (paper_rig ? std::max(max_load, paper::loads_N.back()) : max_load) * k_force;
  const std::string k = io::format_number(k_force);
  g << "\nset output 'mohr_coulomb.png'\nset xlabel '" << (stress ? "normal stress " : "normal load ") << force_unit
    << "'\nset ylabel '" << (stress ? "peak shear stress " : "peak shear force ") << force_unit << "'\n"
    << "set title 'Mohr-Coulomb (cf. the paper, Fig. 5); error bars: sd over packings'\nset xrange [0:" << x_max
    << "]\nset yrange [0:*]\nplot ";
  if (pk.fitted) {
    const auto& mc = pk.envelope;
    char legend[160];
    std::snprintf(legend, sizeof legend, "ours: c = %.4g kPa, phi = %.2f deg, R^2 = %.3f", mc.cohesion_Pa * 1e-3,
                  mc.friction_angle_deg, mc.r_squared);
    g << mc.intercept_N * k_force << " + " << mc.slope << "*x lw 2 lc 1 title '" << legend << "', ";
  }
  g << "'peaks.csv' skip 1 using ($1*" << k << "):($2*" << k << "):($3*" << k
    << ") with yerrorbars pt 9 ps 1.5 lc 1 title 'our peaks'";
  if (paper_rig) {
    const std::vector<double> paper_loads(paper::loads_N.begin(), paper::loads_N.end());
    // Intercept and slope do not depend on the area.
    const auto model =
        analysis::fit_mohr_coulomb(paper_loads, {paper::simulated_peak_N.begin(), paper::simulated_peak_N.end()}, 1.0);
    const auto soil =
        analysis::fit_mohr_coulomb(paper_loads, {paper::measured_peak_N.begin(), paper::measured_peak_N.end()}, 1.0);
    g << ", " << model.intercept_N * k_force << " + " << model.slope << "*x lw 2 dt 2 lc 2 title 'paper model (OLS of Table 2)', "
      << soil.intercept_N * k_force << " + " << soil.slope << "*x lw 2 dt 3 lc 3 title 'measurement (OLS of Table 2)', "
      << "'-' using 1:2 with points pt 7 lc 2 title 'paper model peaks', '-' using 1:2 with points pt 5 lc 3 "
      << "title 'measured peaks'\n";
    for (const auto* column : {&paper::simulated_peak_N, &paper::measured_peak_N}) {
      for (std::size_t l = 0; l < paper_loads.size(); ++l) g << paper_loads[l] * k_force << "," << (*column)[l] * k_force << "\n";
      g << "e\n";
    }
  } else {
    g << "\n";
  }
  return g.str();
}

// summary.json: what was run (version, law, protocol, threads), the peaks and the envelope, the
// samples, and the warnings a reader must see.
json summary_json(const io::SeriesConfig& cfg, const std::vector<Sample>& samples, const std::vector<ShearResult>& results,
                  const analysis::SeriesPeaks& pk, int threads, int side_by_side, int team) {
  const int nseed = cfg.seeds, nload = static_cast<int>(cfg.normal_loads.size());
  json loads = json::array();
  for (int l = 0; l < nload; ++l) {
    const auto& r0 = results[l];
    const auto& p0 = pk.per_test[0][l];
    const bool peaked = p0.smoothed_at < 0.9 * cfg.box.shear_distance;
    std::size_t at = 0;
    for (std::size_t k = 0; k < r0.records.size(); ++k)
      if (r0.records[k].shear_displacement_m <= p0.smoothed_at) at = k;
    const auto& q = r0.records[at];
    std::vector<double> nf;
    for (int s = 0; s < nseed; ++s) nf.push_back(results[s * nload + l].mean_normal_force_N);
    const ShearBoxConfig t = test_protocol(cfg.box, cfg.normal_loads[l]);
    loads.push_back({{"normal_load_N", cfg.normal_loads[l]},
                     {"protocol", {{"test_dt_s", test_step(t)}, {"shear_speed_m_s", t.shear_speed},
                                   {"record_interval_s", t.record_interval},
                                   {"inertial_number", inertial_number(t, t.shear_speed, cfg.normal_loads[l])}}},
                     {"peak_shear_force_N", pk.mean_N[l]},
                     {"peak_shear_force_sd_N", pk.sd_N[l]},
                     {"peak_per_seed_N", pk.per_packing_N[l]},
                     {"peak_raw_N", p0.raw},
                     {"peak_at_m", p0.smoothed_at},
                     {"peaked_before_end", peaked},
                     {"mean_normal_force_N", analysis::mean_of(nf)},
                     {"bed_height_loaded_m", r0.bed_height_loaded_m},
                     {"bonds_at_shear_start", r0.bonds_at_shear_start},
                     {"bonds_crossing_shear_plane", r0.bonds_crossing_plane},
                     {"bonds_broken_in_shear", r0.breaks.size()},
                     {"max_escaped_particles", r0.max_escaped},
                     {"max_overlap_ratio", r0.max_overlap_ratio},
                     {"at_peak", {{"force_ring_N", q.force_ring_N}, {"force_rim_N", q.force_rim_N},
                                  {"force_disk_N", q.force_disk_N}, {"bond_shear_N", q.bond_shear_N},
                                  {"dilation_m", q.dilation_m}}}});
  }
  json summary;
  summary["version"] = build::version;
  summary["commit"] = build::commit;
  summary["law"] = cfg.box.law;
  summary["protocol"] = {{"profile", cfg.box.protocol_profile}, {"dt_s", cfg.box.dt},
                         {"test_dt_s", test_step(test_protocol(cfg.box, cfg.normal_loads.front()))}, {"shear_speed_m_s", cfg.box.shear_speed},
                         {"shear_distance_m", cfg.box.shear_distance}, {"record_interval_s", cfg.box.record_interval},
                         {"bond_stage", cfg.box.bond_stage}, {"disk_moves_with_ring", cfg.box.disk_moves_with_ring}};
  json warnings = json::array();
  for (int s = 0; s < nseed; ++s)
    if (!samples[s].report.settled)
      warnings.push_back("sample seed " + std::to_string(cfg.box.seed + s) + " did not reach protocol.settle_speed (largest speed " +
                         io::format_number(samples[s].report.final_max_speed) + " m/s)");
  for (const auto& l : loads)
    if (!l["peaked_before_end"].get<bool>())
      warnings.push_back("no peak before the end of the shear at " + io::format_number(l["normal_load_N"].get<double>()) +
                         " N: the peak is the force at the end");
  summary["warnings"] = warnings;
  summary["loads"] = loads;
  summary["peak_definition"] = "maximum of the centred moving average of " + std::to_string(cfg.peak_window) +
                               " records of the shear force (raw maximum as peak_raw_N)";
  if (pk.fitted) {
    const auto& mc = pk.envelope;
    summary["mohr_coulomb"] = {{"cohesion_Pa", mc.cohesion_Pa},
                               {"friction_angle_deg", mc.friction_angle_deg},
                               {"r_squared", mc.r_squared},
                               {"area_m2", mc.area_m2},
                               {"cohesion_se_Pa", finite(mc.cohesion_se_Pa)},
                               {"friction_angle_se_deg", finite(mc.friction_angle_se_deg)},
                               {"intercept_N", mc.intercept_N},
                               {"slope", mc.slope},
                               {"cohesion_sd_over_seeds_Pa", analysis::sample_sd(pk.cohesion_per_packing_Pa)},
                               {"friction_angle_sd_over_seeds_deg", analysis::sample_sd(pk.friction_angle_per_packing_deg)}};
  }
  json samp = json::array();
  for (int s = 0; s < nseed; ++s) {
    const auto& r = samples[s].report;
    samp.push_back({{"seed", cfg.box.seed + s}, {"particles", r.particles}, {"porosity", r.porosity},
                    {"porosity_in_rings", r.porosity_in_rings}, {"porosity_lower_ring", r.porosity_lower_ring},
                    {"preparation", cfg.box.preparation},
                    {"friction_restored_settling_s", r.friction_restored_settle_s},
                    {"top_ups", r.top_ups},
                    {"bed_height_m", r.bed_height_m}, {"settled", r.settled}, {"settled_by_gravity", r.settled_by_gravity},
                    {"gravity_settling_s", r.settle_time_s}, {"damped_settling_s", r.damped_time_s},
                    {"final_max_speed_m_s", r.final_max_speed}, {"bonds_formed", r.bonds_formed}});
  }
  summary["samples"] = samp;
  summary["threads"] = {{"configured", threads}, {"tests_side_by_side_max", side_by_side},
                        {"openmp_threads_per_test_max", team}};
  summary["rayleigh_time_s"] = rayleigh_time(cfg.box.soil, cfg.box.radius_min);
  summary["dt_over_rayleigh"] = cfg.box.dt / rayleigh_time(cfg.box.soil, cfg.box.radius_min);
  return summary;
}

// Refuses a saved sample or checkpoint whose configuration differs from this run's in the keys that
// matter (`stages`; all when empty), naming each key with both values.
void require_same(const std::string& file, const std::string& made_with, const io::SeriesConfig& run,
                  const std::vector<io::Stage>& stages, const std::string& why) {
  io::SeriesConfig saved;
  try {
    saved = io::read_series(io::parse_toml(made_with, true));
  } catch (const std::exception& e) {
    throw io::ConfigError(file + ": its stored configuration is not readable by this build (" + e.what() + ")");
  }
  const auto diff = io::differing_keys(saved, run, stages);
  if (diff.empty()) return;
  std::string list;
  for (const auto& d : diff) list += "\n  " + d;
  throw io::ConfigError(file + " was made with other values of " + std::to_string(diff.size()) + " key(s) " + why + ":" +
                        list);
}

const char* sample_keys = "that shape the sample (docs/configuration.md, 'shapes'); make a new sample for them";

// Each test's checkpoint: written every checkpoint_every seconds and when it finishes (phase done),
// so that --resume continues a running test and never recomputes a finished one.
const char* checkpoint_file = "checkpoint.state";

std::string local_time() {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y-%m-%d %H:%M:%S %Z", std::localtime(&now));
  return stamp;
}

// command.json: the command as given (paths made absolute), and the build that ran it.
json command_json(const SeriesOptions& o) {
  auto absolute = [](const std::string& path) { return path.empty() ? std::string() : fs::absolute(path).string(); };
  return {{"command", "series"},
          {"out", absolute(o.out)},
          {"config", absolute(o.config)},
          {"set", o.sets},
          {"seeds", o.seeds},
          {"sample", absolute(o.sample)},
          {"checkpoint_every_s", o.checkpoint_every},
          {"quiet", o.quiet},
          {"overwrite", o.overwrite},
          {"force", o.force},
          {"working_directory", fs::current_path().string()},
          {"started", local_time()},
          {"version", build::version},
          {"commit", build::commit}};
}

// The options checked and the configuration resolved, before any work.
struct Plan {
  io::SeriesConfig cfg;
  std::optional<Sample> given;  // --sample
  bool resume = false;
};

bool is_packing_file(const std::string& f) {
  const std::string ext = fs::path(f).extension().string();
  return ext == ".data" || ext == ".csv";
}

Plan plan(const SeriesOptions& o) {
  Plan p;
  p.resume = !o.resume.empty();
  if (p.resume && (!o.config.empty() || !o.sets.empty() || o.seeds > 0 || !o.sample.empty() || !o.out.empty() || o.overwrite))
    throw io::ConfigError("--resume " + o.resume + " continues that run with its own config.toml; it cannot go "
                          "with --config, --set, --seeds, --sample, --out or --overwrite");
  if (p.resume && !fs::exists(fs::path(o.resume) / "config.toml"))
    throw io::ConfigError("--resume " + o.resume + ": no config.toml there; is it a run folder of shearbox series?");
  if (!(o.checkpoint_every > 0.0))
    throw io::ConfigError("--checkpoint-every " + std::to_string(o.checkpoint_every) +
                          " is not allowed: a positive number of seconds");
  p.cfg = io::load_series(p.resume ? (fs::path(o.resume) / "config.toml").string() : o.config, o.sets);
  if (o.seeds > 0) {
    if (o.seeds > 100) throw io::ConfigError("--seeds " + std::to_string(o.seeds) + " is not allowed: 1 ... 100");
    p.cfg.seeds = o.seeds;
  }
  if (!o.sample.empty() && p.cfg.seeds != 1)
    throw io::ConfigError("--sample reuses one packing; it cannot go with " + std::to_string(p.cfg.seeds) + " seeds");
  if (!o.sample.empty() && !fs::is_regular_file(o.sample)) throw io::ConfigError("--sample " + o.sample + ": no such file");
  io::check_run_size(p.cfg, o.force);
  if (p.resume)  // every checkpoint of the run is read and checked before any work
    for (const auto& e : fs::recursive_directory_iterator(o.resume))
      if (e.path().filename() == checkpoint_file) {
        try {
          (void)io::load_shear_state(e.path().string(), nullptr);
        } catch (const std::exception& err) {
          throw io::ConfigError(std::string(err.what()) + "; remove it to recompute that test from its start");
        }
      }
  if (!o.sample.empty() && is_packing_file(o.sample)) {
    // A packing from another code or an export: placed, settled with this code's law and bonded here,
    // before any output is written (a sphere outside the rig is a refusal).
    const Packing packing = io::read_packing(o.sample, p.cfg.box.soil.density);
    try {
      p.given = prepare_sample_from(p.cfg.box, packing);
    } catch (const std::invalid_argument& e) {
      throw io::ConfigError("--sample " + o.sample + ": " + e.what());
    }
  } else if (!o.sample.empty()) {  // read and checked before any work
    std::string made_with;
    p.given = io::load_sample(o.sample, &made_with);
    require_same(o.sample, made_with, p.cfg, {io::Stage::sample}, sample_keys);
  }
  return p;
}

// A ParaView time series of particles, bonds and walls: each frame's three files under `folder`
// (stem relative to it), then the three .pvd files `<prefix>particles.pvd`, ... rewritten, so that a
// stopped run leaves series that open. A frame at the time of the previous one replaces it (the
// finished sample, bonded, after its last settling frame).
struct VtkSeries {
  fs::path folder;
  std::string prefix;
  std::vector<std::pair<double, std::string>> frames;  // (time, stem)
  void add(const System& sys, double t, std::string stem) {
    if (!frames.empty() && frames.back().first == t) {
      stem = frames.back().second;
      frames.pop_back();
    }
    fs::create_directories((folder / stem).parent_path());
    io::write_particles_vtp((folder / (stem + "_particles.vtp")).string(), sys);
    io::write_bonds_vtp((folder / (stem + "_bonds.vtp")).string(), sys);
    io::write_walls_vtp((folder / (stem + "_walls.vtp")).string(), sys);
    frames.emplace_back(t, stem);
    for (const std::string kind : {"particles", "bonds", "walls"}) {
      std::vector<std::pair<double, std::string>> series;
      for (const auto& [time, f] : frames) series.emplace_back(time, f + "_" + kind + ".vtp");
      io::write_pvd((folder / (prefix + kind + ".pvd")).string(), series);
    }
  }
};

std::uint64_t steps_of(double seconds, double dt) { return static_cast<std::uint64_t>(seconds / dt); }

// The configuration of packing s (seed base + s) and its resolved TOML.
io::SeriesConfig packing(const io::SeriesConfig& cfg, int s) {
  io::SeriesConfig one = cfg;
  one.box.seed = cfg.box.seed + static_cast<unsigned>(s);
  return one;
}

SeriesOutcome run_in_folder(const SeriesOptions& o, Plan& p, const fs::path& target, RunFolder& folder, const Say& say,
                            const std::string& log_text, const std::atomic<bool>* stop,
                            std::chrono::steady_clock::time_point t_start) {
  using clock = std::chrono::steady_clock;
  const io::SeriesConfig& cfg = p.cfg;
  const bool resume = p.resume;
  const fs::path dir = folder.path();
  if (folder.staging())
    say("shearbox: --overwrite: the new run works in " + dir.string() + " and replaces " + target.string() +
        " when it has finished");
  if (!resume) {
    io::write_atomic((dir / "config.toml").string(), io::to_toml(cfg));
    io::write_atomic((dir / "command.json").string(), command_json(o).dump(2) + "\n");
  }
  {
    std::string line = "shearbox: direct shear series, loads";
    for (double L : cfg.normal_loads) line.append(" ").append(load_name(L));
    say(line + " N, " + std::to_string(cfg.seeds) + " packing(s), output in " + dir.string() + (resume ? " (resumed)" : ""));
  }

  const int nseed = cfg.seeds, nload = static_cast<int>(cfg.normal_loads.size());
  // series.threads is every thread the run uses: up to that many tests run side by side, each on one
  // thread (no OpenMP team of its own: teams spin against each other and against anything else on a
  // loaded machine; docs/benchmarks.md, idle cores). Results do not depend on it.
  const int threads = std::max(1, cfg.threads);
  runner::TestRunner runner(threads, stop);
  std::mutex print;
  std::vector<clock::time_point> last_print(nseed * nload, clock::now());
  std::vector<std::string> errors;
  bool interrupted = false;
  int side_by_side = 0;
  std::atomic<int> team{0};  // what the shear tests ran on (summary.json "threads")
  auto collect = [&](const std::vector<std::exception_ptr>& failures) {
    for (const auto& e : failures) {
      if (!e) continue;
      try {
        std::rethrow_exception(e);
      } catch (const Interrupted&) {
        interrupted = true;
      } catch (const std::exception& err) {
        errors.push_back(err.what());
      } catch (...) {
        errors.push_back("a test failed with an unknown error");
      }
    }
    // Every job ran to its end (one failing test does not stop the others); a stop request or an
    // error is reported after all of them.
    if (!errors.empty()) throw RunFailed(errors.front());
    if (interrupted)
      throw Interrupted("interrupted; every running test wrote its checkpoint. Continue with\n  shearbox series --resume " +
                        dir.string());
  };

  // Phase 1: one settled sample per packing (side by side): --sample's, the run's own saved one when
  // resuming, or prepared and saved.
  fs::create_directories(dir / "samples");
  std::vector<Sample> samples(nseed);
  side_by_side = std::max(1, std::min(runner.side_by_side(), nseed));
  collect(runner.for_each(static_cast<std::size_t>(nseed), [&](std::size_t k) {
    const int s = static_cast<int>(k);
    team = std::max(team.load(), omp_get_max_threads());
    const io::SeriesConfig one = packing(cfg, s);
    const fs::path saved = dir / "samples" / ("seed_" + std::to_string(one.box.seed) + ".sample");
    bool reused = true;
    if (p.given) {  // kept in the run folder, so that --resume continues on it
      samples[s] = std::move(*p.given);
      io::save_sample(saved.string(), samples[s], io::to_toml(one));
    } else if (resume && fs::exists(saved)) {
      std::string made_with;
      samples[s] = io::load_sample(saved.string(), &made_with);
      require_same(saved.string(), made_with, one, {io::Stage::sample}, sample_keys);
    } else {
      VtkSeries settling{dir / "samples", "seed_" + std::to_string(one.box.seed) + "_", {}};
      const bool frames = cfg.vtk_interval > 0.0 && cfg.vtk_phases == "all";
      const SnapshotFn snapshot = [&](const System& sys, double t) {
        settling.add(sys, t, "vtk_seed_" + std::to_string(one.box.seed) + "/step_" + std::to_string(settling.frames.size()));
      };
      samples[s] = runner.backend().prepare(one.box, stop, frames ? snapshot : SnapshotFn{}, cfg.vtk_interval);
      io::save_sample(saved.string(), samples[s], io::to_toml(one));
      reused = false;
    }
    const auto& r = samples[s].report;
    std::lock_guard<std::mutex> lk(print);
    say(formatted("  sample seed %u%s: %zu spheres, bed %.2f mm, porosity %.3f (%.3f in the rings), settled %s after %.2f s gravity + %.2f s "
                  "damped (max speed %.1e m/s), %zu bonds",
                  one.box.seed, reused ? " (reused)" : "", r.particles, r.bed_height_m * 1e3, r.porosity,
                  r.porosity_in_rings, r.settled ? "yes" : "NO", r.settle_time_s, r.damped_time_s, r.final_max_speed, r.bonds_formed));
  }));

  // Phase 2: every (packing, load) test; each writes its own folder as soon as it finishes.
  std::vector<ShearResult> results(nseed * nload);
  // Overall progress in steps (load and shear phases of every test), for the series' ETA: the steps
  // done by this run over the steps it has left, at the rate measured since this phase began.
  // Per load: the fast protocol's step and shear speed depend on the load (test_protocol).
  std::vector<double> load_steps_of(nload), shear_steps_of(nload);
  double all_steps = 0.0;
  for (int l = 0; l < nload; ++l) {
    const ShearBoxConfig t = test_protocol(cfg.box, cfg.normal_loads[l]);
    const double dt = test_step(t);
    load_steps_of[l] = double(steps_of(t.load_ramp_time, dt) + steps_of(t.load_hold_time, dt));
    shear_steps_of[l] = std::round(t.shear_distance / t.shear_speed / dt);
    all_steps += double(nseed) * (load_steps_of[l] + shear_steps_of[l]);
  }
  std::vector<double> steps_done(nseed * nload, 0.0);
  double steps_before = 0.0;  // done before this run (resumed tests)
  const auto tests_start = clock::now();
  side_by_side = std::max(side_by_side, std::max(1, std::min(runner.side_by_side(), nseed * nload)));
  collect(runner.for_each(static_cast<std::size_t>(nseed * nload), [&](std::size_t job_index) {
    const int job = static_cast<int>(job_index);
    team = std::max(team.load(), omp_get_max_threads());
    const int s = job / nload, l = job % nload;
    const io::SeriesConfig one = packing(cfg, s);
    const std::string config_text = io::to_toml(one);
    const double load = cfg.normal_loads[l];
    const ShearBoxConfig c = test_protocol(one.box, load);  // the step and speed this test runs with
    const double load_steps = load_steps_of[l], shear_steps = shear_steps_of[l], test_steps = load_steps + shear_steps;
    fs::path test_dir = dir / load_name(load);
    if (s > 0) test_dir /= "seed_" + std::to_string(c.seed);
    fs::create_directories(test_dir);
    const fs::path ckpt = test_dir / checkpoint_file;

    ShearTestState st;
    if (resume && fs::exists(ckpt)) {
      std::string made_with;
      st = io::load_shear_state(ckpt.string(), &made_with);
      require_same(ckpt.string(), made_with, one, {}, "than this run");
      if (st.normal_load_N != load)
        throw io::ConfigError(ckpt.string() + " is the checkpoint of a test at " + io::format_number(st.normal_load_N) +
                              " N, not " + io::format_number(load) + " N");
      std::lock_guard<std::mutex> lk(print);
      say(formatted("  [%g N, seed %u] %s", load, c.seed,
                  st.phase == ShearTestState::Phase::done ? "finished before; not recomputed" : "resumed from its checkpoint"));
    } else {
      st = start_shear_test(samples[s], c, load);
    }
    {
      std::lock_guard<std::mutex> lk(print);
      steps_done[job] = st.phase == ShearTestState::Phase::done   ? test_steps
                        : st.phase == ShearTestState::Phase::load ? double(st.step)
                                                                  : load_steps + double(st.step);
      steps_before += steps_done[job];
    }

    ShearHooks hooks;
    hooks.progress = [&, job, load, seed = c.seed](const Progress& pr) {
      std::lock_guard<std::mutex> lk(print);
      steps_done[job] = std::string_view(pr.phase) == "load" ? pr.fraction * load_steps : load_steps + pr.fraction * shear_steps;
      if (o.quiet || !(pr.steps_per_s > 0.0)) return;  // nothing measured yet at the start of a phase
      const auto now = clock::now();
      if (std::chrono::duration<double>(now - last_print[job]).count() < 10.0) return;
      last_print[job] = now;
      double done = -steps_before;
      for (double d : steps_done) done += d;
      const double left = all_steps - steps_before - done;
      const double elapsed = std::chrono::duration<double>(now - tests_start).count();
      say(formatted("  [%g N, seed %u] %s %3.0f%%  %.0f steps/s  ETA %.0f s  shear %.1f N  normal %.1f N  (series %.0f%%, ETA %.0f s)",
                    load, seed, pr.phase, 100.0 * pr.fraction, pr.steps_per_s, pr.eta_s, pr.shear_force_N,
                    pr.normal_force_N, 100.0 * (done + steps_before) / all_steps,
                    done > 0.0 ? elapsed * left / done : 0.0));
    };
    // VTK frames: numbered by shear step, so a resumed run continues the numbering.
    const auto snap_every = cfg.vtk_interval > 0.0
                                ? std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(cfg.vtk_interval / test_step(c))))
                                : 1;
    // Three time series that open together in ParaView: particles.pvd, bonds.pvd, walls.pvd; the load
    // frames (vtk/load_<m>, at negative times) before the shear frames (vtk/step_<m>). A resumed test
    // lists the frames written before its checkpoint and rewrites the ones after it.
    VtkSeries vtk{test_dir, "", {}};
    const bool load_frames = cfg.vtk_phases != "shear";
    const auto load_total = steps_of(c.load_ramp_time, test_step(c)) + steps_of(c.load_hold_time, test_step(c));
    std::size_t load_count = 0, shear_count = 0;
    if (load_frames && cfg.vtk_interval > 0.0) {
      const std::uint64_t load_done = st.phase == ShearTestState::Phase::load ? st.step : load_total;
      for (std::uint64_t m = 0; m * snap_every < load_done; ++m, ++load_count)
        vtk.frames.emplace_back((double(m * snap_every) - double(load_total)) * test_step(c), "vtk/load_" + std::to_string(m));
    }
    if (st.phase == ShearTestState::Phase::shear)
      for (std::uint64_t m = 0; m * snap_every < st.step; ++m, ++shear_count)
        vtk.frames.emplace_back(double(m * snap_every) * test_step(c), "vtk/step_" + std::to_string(m));
    hooks.snapshot = [&](const System& sys, double t) { vtk.add(sys, t, "vtk/step_" + std::to_string(shear_count++)); };
    if (load_frames)
      hooks.load_snapshot = [&](const System& sys, double t) { vtk.add(sys, t, "vtk/load_" + std::to_string(load_count++)); };
    hooks.snapshot_interval = cfg.vtk_interval;
    const auto every = std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(o.checkpoint_every));
    auto next_checkpoint = clock::now() + every;
    std::uint64_t calls = 0;
    hooks.checkpoint_due = [&] {
      if (++calls % 256 != 0 || clock::now() < next_checkpoint) return false;
      next_checkpoint = clock::now() + every;
      return true;
    };
    hooks.checkpoint = [&](const ShearTestState& state) { io::save_shear_state(ckpt.string(), state, config_text); };
    hooks.stop = stop;
    try {
      if (st.phase != ShearTestState::Phase::done) {
        runner.backend().run(st, c, hooks, o.checkpoint_every);
        io::save_shear_state(ckpt.string(), st, config_text);
      }
    } catch (const SimulationError& e) {
      // Keep what was computed: the records up to the stop, and the reason beside them.
      io::write_atomic((test_dir / "timeseries.csv").string(), timeseries_csv(st.result));
      io::write_atomic((test_dir / "error.txt").string(), std::string(e.what()) + "\n");
      throw;
    }
    results[job] = st.result;
    {
      std::lock_guard<std::mutex> lk(print);
      steps_done[job] = test_steps;
    }
    io::write_atomic((test_dir / "timeseries.csv").string(), timeseries_csv(results[job]));
    io::write_atomic((test_dir / "breaks.csv").string(), breaks_csv(results[job]));
    if (fs::exists(test_dir / "error.txt")) fs::remove(test_dir / "error.txt");
  }));

  // Analysis: peaks per load (the moving-average peak), Mohr-Coulomb per packing and on the means.
  SeriesOutcome out;
  out.config = cfg;
  out.area_m2 = io::shear_area(cfg);
  out.peaks = analysis::series_peaks(cfg.normal_loads, results, static_cast<std::size_t>(cfg.peak_window), out.area_m2);
  std::ostringstream peaks_csv;
  peaks_csv << "normal_load_N,peak_shear_force_N,peak_sd_N\n";
  for (int l = 0; l < nload; ++l) peaks_csv << cfg.normal_loads[l] << ',' << out.peaks.mean_N[l] << ',' << out.peaks.sd_N[l] << '\n';
  json summary = summary_json(cfg, samples, results, out.peaks, threads, side_by_side, team.load());
  out.run_time_s = std::chrono::duration<double>(clock::now() - t_start).count();
  summary["run_time_s"] = out.run_time_s;
  io::write_all_atomic({{(dir / "peaks.csv").string(), peaks_csv.str()},
                        {(dir / "summary.json").string(), summary.dump(2) + "\n"},
                        {(dir / "log.txt").string(), log_text + paper_comparison(out)}});
  plot_with_gnuplot(dir, "plots.gp", figures_script(cfg, out.peaks), "shearbox");  // reads peaks.csv
  folder.commit();
  out.folder = target;
  return out;
}
}  // namespace

SeriesOutcome run_series(const SeriesOptions& o, const std::atomic<bool>* stop, const Say& console) {
  using clock = std::chrono::steady_clock;
  const auto t_start = clock::now();
  Plan p = before_any_work([&] { return plan(o); });
  const bool resume = p.resume;
  fs::path target = resume ? o.resume : o.out;
  if (target.empty()) {
    char stamp[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
    target = fs::path("runs") / stamp;
  }
  std::optional<RunFolder> folder;
  before_any_work([&] {
    folder.emplace(target, resume ? RunFolder::Mode::resume : RunFolder::Mode::fresh, o.overwrite,
                   resume ? "--resume" : "--out");
  });
  const fs::path dir = folder->path();
  // log.txt: everything the run prints, continued by a resumed run; written at the end, and when the
  // run fails or is interrupted (with the reason).
  std::string log_text;
  std::mutex log_mutex;
  if (resume && fs::exists(dir / "log.txt")) {
    std::ifstream in(dir / "log.txt");
    log_text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    log_text += "--- resumed " + local_time() + " ---\n";
  }
  const Say say = [&](const std::string& line) {
    {
      const std::lock_guard<std::mutex> lk(log_mutex);
      log_text += line + "\n";
    }
    console(line);
  };
  try {
    return run_in_folder(o, p, target, *folder, say, log_text, stop, t_start);
  } catch (const std::exception& e) {
    const std::lock_guard<std::mutex> lk(log_mutex);
    try {
      io::write_atomic((dir / "log.txt").string(), log_text + "shearbox series: " + e.what() + "\n");
    } catch (const std::exception&) {  // the disk that failed the run may fail this write too
    }
    throw;
  }
}

std::string paper_comparison(const SeriesOutcome& r) {
  const auto& cfg = r.config;
  const auto& pk = r.peaks;
  const int nseed = cfg.seeds, nload = static_cast<int>(cfg.normal_loads.size());
  auto ours = [&](int l) {  // the mean, and its sd over packings when there are several
    return nseed > 1 ? formatted("%.2f+-%.2f", pk.mean_N[l], pk.sd_N[l]) : formatted("%.2f", pk.mean_N[l]);
  };
  std::string t = formatted("\nTable 2: peak shear force [N] (ours: %d packing(s), mean%s)\n", nseed, nseed > 1 ? " +- sd" : "");
  t += formatted("%8s %12s %12s %16s %12s %12s\n", "N [N]", "paper sim", "measured", "ours", "vs sim", "vs meas");
  for (int l = 0; l < nload; ++l) {
    int ref = -1;
    for (std::size_t k = 0; k < paper::loads_N.size(); ++k)
      if (paper::loads_N[k] == cfg.normal_loads[l]) ref = static_cast<int>(k);
    if (ref < 0) {
      t += formatted("%8g %12s %12s %16s\n", cfg.normal_loads[l], "-", "-", ours(l).c_str());
      continue;
    }
    t += formatted("%8g %12.2f %12.2f %16s %11.1f%% %11.1f%%\n", cfg.normal_loads[l], paper::simulated_peak_N[ref],
                 paper::measured_peak_N[ref], ours(l).c_str(), 100.0 * (pk.mean_N[l] / paper::simulated_peak_N[ref] - 1.0),
                 100.0 * (pk.mean_N[l] / paper::measured_peak_N[ref] - 1.0));
  }
  if (pk.fitted) {
    const auto& mc = pk.envelope;
    t += formatted("\nTable 3: Mohr-Coulomb (area %.4e m^2, %s box)\n", r.area_m2,
                 cfg.area == "d60" ? "60 mm" : cfg.area == "box" ? "rig's" : "64 mm");
    t += formatted("%-22s %12s %12s %12s\n", "", "paper sim", "measured", "ours");
    t += formatted("%-22s %12.4g %12.4g %12.4g   (R^2 %.3f)\n", "cohesion [Pa]", paper::simulated_cohesion_Pa,
                 paper::measured_cohesion_Pa, mc.cohesion_Pa, mc.r_squared);
    t += formatted("%-22s %12.2f %12.2f %12.2f\n", "friction angle [deg]", paper::simulated_phi_deg, paper::measured_phi_deg,
                 mc.friction_angle_deg);
    t += "(the paper's cohesions follow from its Table 2 only with a 60 mm box; see docs/validation.md)\n";
  }
  return t;
}

}  // namespace dem::runs

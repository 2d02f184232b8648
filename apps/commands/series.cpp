// `shearbox series` (and plain `shearbox`): the paper's direct shear series, its outputs and the
// comparison with Tables 2 and 3. `shearbox config --dump` and `shearbox check CONFIG` live here too.
#include <omp.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "analysis/mohr_coulomb.hpp"
#include "commands/commands.hpp"
#include "experiments/shear_box.hpp"
#include "commands/run_folder.hpp"
#include "core/parallel.hpp"
#include "io/parameters.hpp"
#include "io/shear_config.hpp"
#include "io/toml_config.hpp"
#include "io/vtk.hpp"
#include "io/state_codec.hpp"
#include "paper_reference.hpp"
#include "version.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace shearbox {

namespace {


std::string load_name(double load) {
  std::ostringstream o;
  o << load;
  return o.str();
}

std::string timeseries_csv(const dem::ShearResult& r) {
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

std::string breaks_csv(const dem::ShearResult& r) {
  std::ostringstream o;
  o.precision(10);
  o << "time_s,i,j,criterion,sigma_Pa,tau_Pa,x_m,y_m,z_m\n";
  for (const auto& b : r.breaks)
    o << b.time << ',' << b.i << ',' << b.j << ',' << dem::failure_name(b.mode) << ',' << b.sigma << ',' << b.tau << ','
      << b.position.x() << ',' << b.position.y() << ',' << b.position.z() << '\n';
  return o.str();
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x / v.size();
  return s;
}
double sdev(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}
json finite(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

// The figures (gnuplot, run inside the run folder): every packing's curve in the shear-force and
// dilation figures (one colour per load); the Mohr-Coulomb figure with the mean peaks and their sd over
// packings as error bars, c, phi and R^2 in the legend, and the fitted line only where a fit exists
// (two loads or more); the paper's points and lines only on the paper's rig.
void plot(const fs::path& dir, const dem::io::SeriesConfig& cfg, bool have_fit, const dem::analysis::MohrCoulomb& mc) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    std::cerr << "shearbox: gnuplot not found; no PNG plots written\n";
    return;
  }
  const auto& loads = cfg.normal_loads;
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
    << "set ylabel 'shear force [N]'\nset title 'Shear force against displacement (cf. the paper, Fig. 4)'\nplot "
    << curves("3");
  g << "\nset output 'dilation.png'\nset ylabel 'dilation of the disk [mm]'\n"
    << "set title 'Dilation (disk height change) against displacement'\nplot " << curves("($5*1000)");
  const bool paper_rig = cfg.box.box_radius == dem::ShearBoxConfig{}.box_radius &&
                         cfg.box.ring_height == dem::ShearBoxConfig{}.ring_height;
  const double max_load = *std::max_element(loads.begin(), loads.end());
  const double x_max = 1.15 * (paper_rig ? std::max(max_load, dem::paper::loads_N.back()) : max_load);
  g << "\nset output 'mohr_coulomb.png'\nset xlabel 'normal load [N]'\nset ylabel 'peak shear force [N]'\n"
    << "set title 'Mohr-Coulomb (cf. the paper, Fig. 5); error bars: sd over packings'\nset xrange [0:" << x_max
    << "]\nset yrange [0:*]\nplot ";
  char legend[160];
  if (have_fit) {
    std::snprintf(legend, sizeof legend, "ours: c = %.3g Pa, phi = %.2f deg, R^2 = %.3f", mc.cohesion_Pa,
                  mc.friction_angle_deg, mc.r_squared);
    g << mc.intercept_N << " + " << mc.slope << "*x lw 2 lc 1 title '" << legend << "', ";
  }
  g << "'peaks.csv' skip 1 using 1:2:3 with yerrorbars pt 9 ps 1.5 lc 1 title 'our peaks'";
  if (paper_rig) {
    const std::vector<double> paper_loads(dem::paper::loads_N.begin(), dem::paper::loads_N.end());
    // Intercept and slope do not depend on the area.
    const auto model = dem::analysis::fit_mohr_coulomb(
        paper_loads, {dem::paper::simulated_peak_N.begin(), dem::paper::simulated_peak_N.end()}, 1.0);
    const auto soil = dem::analysis::fit_mohr_coulomb(
        paper_loads, {dem::paper::measured_peak_N.begin(), dem::paper::measured_peak_N.end()}, 1.0);
    g << ", " << model.intercept_N << " + " << model.slope << "*x lw 2 dt 2 lc 2 title 'paper model (OLS of Table 2)', "
      << soil.intercept_N << " + " << soil.slope << "*x lw 2 dt 3 lc 3 title 'measurement (OLS of Table 2)', "
      << "'-' using 1:2 with points pt 7 lc 2 title 'paper model peaks', '-' using 1:2 with points pt 5 lc 3 "
      << "title 'measured peaks'\n";
    for (const auto* column : {&dem::paper::simulated_peak_N, &dem::paper::measured_peak_N}) {
      for (std::size_t k = 0; k < paper_loads.size(); ++k) g << paper_loads[k] << "," << (*column)[k] << "\n";
      g << "e\n";
    }
  } else {
    g << "\n";
  }
  const fs::path script = dir / "plots.gp";
  dem::io::write_atomic(script.string(), g.str());
  if (std::system(("cd '" + dir.string() + "' && gnuplot plots.gp 2> /dev/null").c_str()) != 0)
    std::cerr << "shearbox: gnuplot failed; see " << script << "\n";
}

// Refuses a saved sample or checkpoint whose configuration differs from this run's in the keys that
// matter (`stages`; all when empty), naming each key with both values.
void require_same(const std::string& file, const std::string& made_with, const dem::io::SeriesConfig& run,
                  const std::vector<dem::io::Stage>& stages, const std::string& why) {
  dem::io::SeriesConfig saved;
  try {
    saved = dem::io::read_series(dem::io::parse_toml(made_with, true));
  } catch (const std::exception& e) {
    throw dem::io::ConfigError(file + ": its stored configuration is not readable by this build (" + e.what() + ")");
  }
  const auto diff = dem::io::differing_keys(saved, run, stages);
  if (diff.empty()) return;
  std::string list;
  for (const auto& d : diff) list += "\n  " + d;
  throw dem::io::ConfigError(file + " was made with other values of " + std::to_string(diff.size()) + " key(s) " + why +
                             ":" + list);
}

struct SeriesOptions {
  std::string out, config, sample, resume;
  std::vector<std::string> sets;
  int seeds = 0;                   // 0: not given (series.seeds applies)
  double checkpoint_every = 60.0;  // [s] of wall time between checkpoints of each running test
  bool quiet = false, overwrite = false, force = false;
};

// SIGINT / SIGTERM ask every running test to write its checkpoint and stop (a lock-free atomic is
// safe to set from a signal handler).
std::atomic<bool> stop_requested{false};
extern "C" void request_stop(int) { stop_requested.store(true); }

// Each test's checkpoint: written every checkpoint_every seconds and when it finishes (phase done),
// so that --resume continues a running test and never recomputes a finished one.
const char* checkpoint_file = "checkpoint.state";

int run_series(const SeriesOptions& o) {
  using clock = std::chrono::steady_clock;
  const auto t_start = clock::now();
  dem::io::SeriesConfig cfg;
  std::optional<dem::Sample> given;  // --sample
  const char* sample_keys = "that shape the sample (docs/configuration.md, 'shapes'); make a new sample for them";
  const bool resume = !o.resume.empty();
  try {
    if (resume && (!o.config.empty() || !o.sets.empty() || o.seeds > 0 || !o.sample.empty() || !o.out.empty() || o.overwrite))
      throw dem::io::ConfigError("--resume " + o.resume + " continues that run with its own config.toml; it cannot go "
                                 "with --config, --set, --seeds, --sample, --out or --overwrite");
    if (resume && !fs::exists(fs::path(o.resume) / "config.toml"))
      throw dem::io::ConfigError("--resume " + o.resume + ": no config.toml there; is it a run folder of shearbox series?");
    if (!(o.checkpoint_every > 0.0))
      throw dem::io::ConfigError("--checkpoint-every " + std::to_string(o.checkpoint_every) +
                                 " is not allowed: a positive number of seconds");
    cfg = dem::io::load_series(resume ? (fs::path(o.resume) / "config.toml").string() : o.config, o.sets);
    if (o.seeds > 0) {
      if (o.seeds > 100) throw dem::io::ConfigError("--seeds " + std::to_string(o.seeds) + " is not allowed: 1 ... 100");
      cfg.seeds = o.seeds;
    }
    if (!o.sample.empty() && cfg.seeds != 1)
      throw dem::io::ConfigError("--sample reuses one packing; it cannot go with " + std::to_string(cfg.seeds) + " seeds");
    if (!o.sample.empty() && !fs::is_regular_file(o.sample))
      throw dem::io::ConfigError("--sample " + o.sample + ": no such file");
    dem::io::check_run_size(cfg, o.force);
    if (resume)  // every checkpoint of the run is read and checked before any work
      for (const auto& e : fs::recursive_directory_iterator(o.resume))
        if (e.path().filename() == checkpoint_file) {
          try {
            (void)dem::io::load_shear_state(e.path().string(), nullptr);
          } catch (const std::exception& err) {
            throw dem::io::ConfigError(std::string(err.what()) + "; remove it to recompute that test from its start");
          }
        }
    if (!o.sample.empty()) {  // read and checked before any work
      std::string made_with;
      given = dem::io::load_sample(o.sample, &made_with);
      require_same(o.sample, made_with, cfg, {dem::io::Stage::sample}, sample_keys);
    }
  } catch (const std::exception& e) {
    std::cerr << "shearbox series: " << e.what() << "\n";
    return 2;
  }
  fs::path target = resume ? o.resume : o.out;
  if (target.empty()) {
    char stamp[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
    target = fs::path("runs") / stamp;
  }
  std::unique_ptr<RunFolder> folder;
  try {
    folder = std::make_unique<RunFolder>(target, resume ? RunFolder::Mode::resume : RunFolder::Mode::fresh, o.overwrite,
                                         resume ? "--resume" : "--out");
  } catch (const std::exception& e) {
    std::cerr << "shearbox series: " << e.what() << "\n";
    return 2;
  }
  const fs::path dir = folder->path();
  if (folder->staging())
    std::cout << "shearbox: --overwrite: the new run works in " << dir.string() << " and replaces " << target.string()
              << " when it has finished\n";
  if (!resume) dem::io::write_atomic((dir / "config.toml").string(), dem::io::to_toml(cfg));
  std::cout << "shearbox: direct shear series, loads";
  for (double L : cfg.normal_loads) std::cout << " " << L;
  std::cout << " N, " << cfg.seeds << " packing(s), output in " << dir.string() << (resume ? " (resumed)" : "") << "\n";
  stop_requested.store(false);
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);

  const int nseed = cfg.seeds, nload = static_cast<int>(cfg.normal_loads.size());
  // series.threads is every thread the run uses: up to that many tests run side by side, each on one
  // thread (no OpenMP team of its own: teams of concurrent tests spin against each other on a loaded
  // machine). Results do not depend on it.
  const int threads = std::max(1, cfg.threads);
  std::mutex print;
  auto last_print = std::make_shared<std::vector<clock::time_point>>(nseed * nload, clock::now());

  // Phase 1: one settled sample per seed (in parallel over seeds).
  std::vector<dem::Sample> samples(nseed);
  std::vector<std::string> errors;
  std::atomic<bool> interrupted{false};
  std::atomic<int> workers_seen{0}, team_seen{0};  // what the shear tests ran on (summary.json "threads")
  // Every job runs to its end (one failing test does not stop the others); a stop request or an error
  // is reported after all of them.
  auto pool = [&](int jobs, const std::function<void(int)>& job) {
    workers_seen = std::max(workers_seen.load(), std::max(1, std::min(threads, jobs)));
    const auto failures = dem::run_jobs(threads, static_cast<std::size_t>(jobs), [&](std::size_t k) {
      team_seen = std::max(team_seen.load(), omp_get_max_threads());
      job(static_cast<int>(k));
    });
    for (const auto& e : failures) {
      if (!e) continue;
      try {
        std::rethrow_exception(e);
      } catch (const dem::Interrupted&) {
        interrupted = true;
      } catch (const std::exception& err) {
        errors.push_back(err.what());
      } catch (...) {
        errors.push_back("a test failed with an unknown error");
      }
    }
  };
  auto stopped = [&] {
    if (!errors.empty()) {
      std::cerr << "shearbox series: " << errors.front() << "\n";
      return 1;
    }
    if (interrupted) {
      std::cerr << "shearbox series: interrupted; every running test wrote its checkpoint. Continue with\n"
                << "  shearbox series --resume " << dir.string() << "\n";
      return 130;
    }
    return 0;
  };
  fs::create_directories(dir / "samples");
  pool(nseed, [&](int s) {
    dem::ShearBoxConfig c = cfg.box;
    c.seed = cfg.box.seed + static_cast<unsigned>(s);
    dem::io::SeriesConfig one = cfg;
    one.box.seed = c.seed;
    const fs::path saved = dir / "samples" / ("seed_" + std::to_string(c.seed) + ".sample");
    const std::string reuse = given ? o.sample : (resume && fs::exists(saved) ? saved.string() : "");
    if (given) {
      samples[s] = std::move(*given);
    } else if (!reuse.empty()) {
      std::string made_with;
      samples[s] = dem::io::load_sample(reuse, &made_with);
      require_same(reuse, made_with, one, {dem::io::Stage::sample}, sample_keys);
    } else {
      samples[s] = dem::prepare_sample(c, &stop_requested);
      dem::io::save_sample(saved.string(), samples[s], dem::io::to_toml(one));
    }
    std::lock_guard<std::mutex> l(print);
    const auto& r = samples[s].report;
    std::printf("  sample seed %u%s: %zu spheres, bed %.2f mm, porosity %.3f, settled %s after %.2f s gravity + %.2f s "
                "damped (max speed %.1e m/s), %zu bonds\n",
                c.seed, reuse.empty() ? "" : " (reused)", r.particles, r.bed_height_m * 1e3, r.porosity,
                r.settled ? "yes" : "NO", r.settle_time_s, r.damped_time_s, r.final_max_speed, r.bonds_formed);
    std::fflush(stdout);
  });
  if (const int code = stopped()) return code;

  // Phase 2: every (seed, load) test; each writes its own folder as soon as it finishes.
  std::vector<dem::ShearResult> results(nseed * nload);
  pool(nseed * nload, [&](int job) {
    const int s = job / nload, l = job % nload;
    dem::ShearBoxConfig c = cfg.box;
    c.seed = cfg.box.seed + static_cast<unsigned>(s);
    dem::io::SeriesConfig one = cfg;
    one.box.seed = c.seed;
    const std::string config_text = dem::io::to_toml(one);
    const double load = cfg.normal_loads[l];
    fs::path folder = dir / load_name(load);
    if (s > 0) folder /= "seed_" + std::to_string(c.seed);
    fs::create_directories(folder);
    const fs::path ckpt = folder / checkpoint_file;

    dem::ShearTestState st;
    if (resume && fs::exists(ckpt)) {
      std::string made_with;
      st = dem::io::load_shear_state(ckpt.string(), &made_with);
      require_same(ckpt.string(), made_with, one, {}, "than this run");
      if (st.normal_load_N != load)
        throw dem::io::ConfigError(ckpt.string() + " is the checkpoint of a test at " + dem::io::format_number(st.normal_load_N) +
                                   " N, not " + dem::io::format_number(load) + " N");
      std::lock_guard<std::mutex> lk(print);
      std::printf("  [%g N, seed %u] %s\n", load, c.seed,
                  st.phase == dem::ShearTestState::Phase::done ? "finished before; not recomputed"
                                                               : "resumed from its checkpoint");
    } else {
      st = dem::start_shear_test(samples[s], c, load);
    }

    dem::ShearHooks hooks;
    hooks.progress = [&, job, load, seed = c.seed](const dem::Progress& p) {
      if (o.quiet || !(p.steps_per_s > 0.0)) return;  // nothing measured yet at the start of a phase
      std::lock_guard<std::mutex> lk(print);
      const auto now = clock::now();
      if (std::chrono::duration<double>(now - (*last_print)[job]).count() < 10.0) return;
      (*last_print)[job] = now;
      std::printf("  [%g N, seed %u] %s %3.0f%%  %.0f steps/s  ETA %.0f s  shear %.1f N  normal %.1f N\n", load, seed,
                  p.phase, 100.0 * p.fraction, p.steps_per_s, p.eta_s, p.shear_force_N, p.normal_force_N);
      std::fflush(stdout);
    };
    // VTK frames: numbered by shear step, so a resumed run continues the numbering.
    const auto snap_every = cfg.vtk_interval > 0.0
                                ? std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(cfg.vtk_interval / c.dt)))
                                : 1;
    std::vector<std::pair<double, std::string>> frames;
    if (st.phase == dem::ShearTestState::Phase::shear)
      for (std::uint64_t m = 0; m * snap_every < st.step; ++m)
        frames.emplace_back(double(m * snap_every) * c.dt, "vtk/step_" + std::to_string(m) + "_particles.vtp");
    hooks.snapshot = [&](const dem::System& sys, double t) {
      fs::create_directories(folder / "vtk");
      const std::string stem = "step_" + std::to_string(frames.size());
      dem::io::write_particles_vtp((folder / "vtk" / (stem + "_particles.vtp")).string(), sys);
      dem::io::write_bonds_vtp((folder / "vtk" / (stem + "_bonds.vtp")).string(), sys);
      dem::io::write_walls_vtp((folder / "vtk" / (stem + "_walls.vtp")).string(), sys);
      frames.emplace_back(t, "vtk/" + stem + "_particles.vtp");
      dem::io::write_pvd((folder / "particles.pvd").string(), frames);
    };
    hooks.snapshot_interval = cfg.vtk_interval;
    auto next_checkpoint = clock::now() + std::chrono::duration_cast<clock::duration>(
                                              std::chrono::duration<double>(o.checkpoint_every));
    std::uint64_t calls = 0;
    hooks.checkpoint_due = [&] {
      if (++calls % 256 != 0 || clock::now() < next_checkpoint) return false;
      next_checkpoint = clock::now() + std::chrono::duration_cast<clock::duration>(
                                           std::chrono::duration<double>(o.checkpoint_every));
      return true;
    };
    hooks.checkpoint = [&](const dem::ShearTestState& state) {
      dem::io::save_shear_state(ckpt.string(), state, config_text);
    };
    hooks.stop = &stop_requested;
    try {
      if (st.phase != dem::ShearTestState::Phase::done) {
        dem::continue_shear_test(st, c, hooks);
        dem::io::save_shear_state(ckpt.string(), st, config_text);
      }
    } catch (const dem::SimulationError& e) {
      // Keep what was computed: the records up to the stop, and the reason beside them.
      dem::io::write_atomic((folder / "timeseries.csv").string(), timeseries_csv(st.result));
      dem::io::write_atomic((folder / "error.txt").string(), std::string(e.what()) + "\n");
      throw;
    }
    results[job] = st.result;
    dem::io::write_atomic((folder / "timeseries.csv").string(), timeseries_csv(results[job]));
    dem::io::write_atomic((folder / "breaks.csv").string(), breaks_csv(results[job]));
    if (fs::exists(folder / "error.txt")) fs::remove(folder / "error.txt");
  });
  if (const int code = stopped()) return code;

  // Analysis: peaks per load (primary: the moving-average peak), Mohr-Coulomb per seed and on the means.
  const double area = dem::io::shear_area(cfg);
  json loads = json::array();
  std::vector<double> peak_mean(nload);
  std::vector<std::vector<double>> peaks(nload);
  std::vector<double> cs, phis;
  for (int s = 0; s < nseed; ++s) {
    std::vector<double> p_s;
    for (int l = 0; l < nload; ++l) {
      const auto& rec = results[s * nload + l].records;
      std::vector<double> x, y;
      for (const auto& q : rec) {
        x.push_back(q.shear_displacement_m);
        y.push_back(q.shear_force_N);
      }
      const auto pk = dem::analysis::find_peak(x, y, static_cast<std::size_t>(cfg.peak_window));
      peaks[l].push_back(pk.smoothed);
      p_s.push_back(pk.smoothed);
    }
    if (nload >= 2) {
      const auto mc = dem::analysis::fit_mohr_coulomb(cfg.normal_loads, p_s, area);
      cs.push_back(mc.cohesion_Pa);
      phis.push_back(mc.friction_angle_deg);
    }
  }
  std::ostringstream peaks_csv;
  peaks_csv << "normal_load_N,peak_shear_force_N,peak_sd_N\n";
  for (int l = 0; l < nload; ++l) {
    peak_mean[l] = mean(peaks[l]);
    const auto& r0 = results[l];
    std::vector<double> x, y;
    for (const auto& q : r0.records) {
      x.push_back(q.shear_displacement_m);
      y.push_back(q.shear_force_N);
    }
    const auto pk = dem::analysis::find_peak(x, y, static_cast<std::size_t>(cfg.peak_window));
    const bool peaked = pk.smoothed_at < 0.9 * cfg.box.shear_distance;
    std::size_t at = 0;
    for (std::size_t k = 0; k < x.size(); ++k)
      if (x[k] <= pk.smoothed_at) at = k;
    const auto& q = r0.records[at];
    std::vector<double> nf;
    for (int s = 0; s < nseed; ++s) nf.push_back(results[s * nload + l].mean_normal_force_N);
    loads.push_back({{"normal_load_N", cfg.normal_loads[l]},
                     {"peak_shear_force_N", peak_mean[l]},
                     {"peak_shear_force_sd_N", sdev(peaks[l])},
                     {"peak_per_seed_N", peaks[l]},
                     {"peak_raw_N", pk.raw},
                     {"peak_at_m", pk.smoothed_at},
                     {"peaked_before_end", peaked},
                     {"mean_normal_force_N", mean(nf)},
                     {"bed_height_loaded_m", r0.bed_height_loaded_m},
                     {"bonds_at_shear_start", r0.bonds_at_shear_start},
                     {"bonds_crossing_shear_plane", r0.bonds_crossing_plane},
                     {"bonds_broken_in_shear", r0.breaks.size()},
                     {"max_escaped_particles", r0.max_escaped},
                     {"max_overlap_ratio", r0.max_overlap_ratio},
                     {"at_peak", {{"force_ring_N", q.force_ring_N}, {"force_rim_N", q.force_rim_N},
                                  {"force_disk_N", q.force_disk_N}, {"bond_shear_N", q.bond_shear_N},
                                  {"dilation_m", q.dilation_m}}}});
    peaks_csv << cfg.normal_loads[l] << ',' << peak_mean[l] << ',' << sdev(peaks[l]) << '\n';
  }
  json summary;
  summary["version"] = dem::build::version;
  summary["commit"] = dem::build::commit;
  summary["law"] = cfg.box.law;
  summary["protocol"] = {{"dt_s", cfg.box.dt}, {"shear_speed_m_s", cfg.box.shear_speed},
                         {"shear_distance_m", cfg.box.shear_distance}, {"record_interval_s", cfg.box.record_interval},
                         {"bond_stage", cfg.box.bond_stage}, {"disk_moves_with_ring", cfg.box.disk_moves_with_ring}};
  json warnings = json::array();
  for (int s = 0; s < nseed; ++s)
    if (!samples[s].report.settled)
      warnings.push_back("sample seed " + std::to_string(cfg.box.seed + s) + " did not reach protocol.settle_speed (largest speed " +
                         dem::io::format_number(samples[s].report.final_max_speed) + " m/s)");
  for (const auto& l : loads)
    if (!l["peaked_before_end"].get<bool>())
      warnings.push_back("no peak before the end of the shear at " + dem::io::format_number(l["normal_load_N"].get<double>()) +
                         " N: the peak is the force at the end");
  summary["warnings"] = warnings;
  summary["loads"] = loads;
  summary["peak_definition"] = "maximum of the centred moving average of " + std::to_string(cfg.peak_window) +
                               " records of the shear force (raw maximum as peak_raw_N)";
  dem::analysis::MohrCoulomb mc;
  if (nload >= 2) {
    mc = dem::analysis::fit_mohr_coulomb(cfg.normal_loads, peak_mean, area);
    summary["mohr_coulomb"] = {{"cohesion_Pa", mc.cohesion_Pa},
                               {"friction_angle_deg", mc.friction_angle_deg},
                               {"r_squared", mc.r_squared},
                               {"area_m2", mc.area_m2},
                               {"cohesion_se_Pa", finite(mc.cohesion_se_Pa)},
                               {"friction_angle_se_deg", finite(mc.friction_angle_se_deg)},
                               {"intercept_N", mc.intercept_N},
                               {"slope", mc.slope},
                               {"cohesion_sd_over_seeds_Pa", sdev(cs)},
                               {"friction_angle_sd_over_seeds_deg", sdev(phis)}};
  }
  json samp = json::array();
  for (int s = 0; s < nseed; ++s) {
    const auto& r = samples[s].report;
    samp.push_back({{"seed", cfg.box.seed + s}, {"particles", r.particles}, {"porosity", r.porosity},
                    {"bed_height_m", r.bed_height_m}, {"settled", r.settled}, {"settled_by_gravity", r.settled_by_gravity},
                    {"gravity_settling_s", r.settle_time_s}, {"damped_settling_s", r.damped_time_s},
                    {"final_max_speed_m_s", r.final_max_speed}, {"bonds_formed", r.bonds_formed}});
  }
  summary["samples"] = samp;
  summary["threads"] = {{"configured", threads}, {"tests_side_by_side_max", workers_seen.load()},
                        {"openmp_threads_per_test_max", team_seen.load()}};
  summary["rayleigh_time_s"] = dem::rayleigh_time(cfg.box.soil, cfg.box.radius_min);
  summary["dt_over_rayleigh"] = cfg.box.dt / dem::rayleigh_time(cfg.box.soil, cfg.box.radius_min);
  summary["run_time_s"] = std::chrono::duration<double>(clock::now() - t_start).count();
  dem::io::write_all_atomic({{(dir / "peaks.csv").string(), peaks_csv.str()},
                             {(dir / "summary.json").string(), summary.dump(2) + "\n"}});

  // The comparison with the paper's Tables 2 and 3.
  auto ours = [&](int l) {  // the mean, and its sd over packings when there are several
    char b[48];
    if (nseed > 1)
      std::snprintf(b, sizeof b, "%.2f+-%.2f", peak_mean[l], sdev(peaks[l]));
    else
      std::snprintf(b, sizeof b, "%.2f", peak_mean[l]);
    return std::string(b);
  };
  std::printf("\nTable 2: peak shear force [N] (ours: %d packing(s), mean%s)\n", nseed, nseed > 1 ? " +- sd" : "");
  std::printf("%8s %12s %12s %16s %12s %12s\n", "N [N]", "paper sim", "measured", "ours", "vs sim", "vs meas");
  for (int l = 0; l < nload; ++l) {
    int ref = -1;
    for (std::size_t k = 0; k < dem::paper::loads_N.size(); ++k)
      if (dem::paper::loads_N[k] == cfg.normal_loads[l]) ref = static_cast<int>(k);
    if (ref < 0) {
      std::printf("%8g %12s %12s %16s\n", cfg.normal_loads[l], "-", "-", ours(l).c_str());
      continue;
    }
    std::printf("%8g %12.2f %12.2f %16s %11.1f%% %11.1f%%\n", cfg.normal_loads[l], dem::paper::simulated_peak_N[ref],
                dem::paper::measured_peak_N[ref], ours(l).c_str(),
                100.0 * (peak_mean[l] / dem::paper::simulated_peak_N[ref] - 1.0),
                100.0 * (peak_mean[l] / dem::paper::measured_peak_N[ref] - 1.0));
  }
  if (nload >= 2) {
    std::printf("\nTable 3: Mohr-Coulomb (area %.4e m^2, %s box)\n", area, cfg.area == "d60" ? "60 mm" : cfg.area == "box" ? "rig's" : "64 mm");
    std::printf("%-22s %12s %12s %12s\n", "", "paper sim", "measured", "ours");
    std::printf("%-22s %12.4g %12.4g %12.4g   (R^2 %.3f)\n", "cohesion [Pa]", dem::paper::simulated_cohesion_Pa,
                dem::paper::measured_cohesion_Pa, mc.cohesion_Pa, mc.r_squared);
    std::printf("%-22s %12.2f %12.2f %12.2f\n", "friction angle [deg]", dem::paper::simulated_phi_deg,
                dem::paper::measured_phi_deg, mc.friction_angle_deg);
    std::printf("(the paper's cohesions follow from its Table 2 only with a 60 mm box; see docs/validation.md)\n");
  }
  plot(dir, cfg, nload >= 2, mc);
  folder->commit();
  std::printf("\nwrote %s/summary.json, config.toml, <load>/timeseries.csv, plots; run time %.1f s\n", target.string().c_str(),
              summary["run_time_s"].get<double>());
  return 0;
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
  auto o = std::make_shared<SeriesOptions>();
  CLI::App* sub = app.add_subcommand("series", "Run the direct shear series (the paper's, by default) and compare");
  sub->add_option("--out", o->out, "Run folder (default: runs/<date-time>)");
  sub->add_option("--config", o->config, "TOML configuration (see `shearbox config --dump`)");
  sub->add_option("--set", o->sets, "Override a key, e.g. --set protocol.shear_distance=0.004 (repeatable)");
  sub->add_option("--seeds", o->seeds, "Packings per load (overrides series.seeds)")->check(CLI::Range(1, 100));
  sub->add_option("--sample", o->sample,
                  "Reuse a settled, bonded sample saved by an earlier run (RUNDIR/samples/seed_<s>.sample)");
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

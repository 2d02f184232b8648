#pragma once
// The shear-box TOML document, read and written through the parameter table (io/parameters.hpp):
// every key has a default (the paper's parameters), a unit, a range and a doc line; unknown keys are
// rejected; `shearbox config --dump` prints default_shear_toml().
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "experiments/shear_box.hpp"

namespace dem::io {

struct SeriesConfig {
  ShearBoxConfig box;
  std::vector<double> normal_loads{200.0, 400.0, 600.0};  // [N]
  std::vector<double> normal_stresses;  // [kPa] on the shear area, instead of the loads; read into them, then emptied
  int seeds = 1;                 // packings per load (seed, seed + 1, ...)
  std::string area = "d64";      // shear area for Mohr-Coulomb: "d64" (stated box), "d60" (what Table 3 implies), "box" (pi box_radius^2)
  int peak_window = 5;           // records in the centred moving average of the peak
  int threads = 2;               // threads in all: tests run in parallel, one thread each
  double vtk_interval = 0.0;     // [s] VTK snapshots (0 = none)
  std::string vtk_phases = "shear";  // phases with VTK frames: "shear", "load_and_shear" or "all" (settling too)
  std::string figure_axes = "force";  // figures in forces [N] ("force") or stresses on the shear area [kPa] ("stress")
};

std::string default_shear_toml();
SeriesConfig read_series(const toml::table& root);
// The file (or, when empty, the default configuration) with `--set key=value` overrides applied.
SeriesConfig load_series(const std::string& file, const std::vector<std::string>& sets);
// The resolved configuration as TOML (saved beside the results).
std::string to_toml(const SeriesConfig& c);
// The same without comments: a key for stored results that does not change when a doc line does.
std::string canonical_toml(const SeriesConfig& c);
// Refuses (ConfigError naming `what`) loads that are not finite and > 0, repeated, or more than the
// rig's loading disk can apply to its bed.
void check_loads(const SeriesConfig& c, const std::vector<double>& loads, const std::string& what);
double shear_area(const SeriesConfig& c);

// What a run will cost, from the configuration alone (shearbox check, and the guard below).
struct RunEstimate {
  double particles = 0, settle_steps = 0, test_steps = 0;  // steps of one settling, of one load + shear
  double memory_bytes = 0, run_time_s = 0;
};
// Cost per particle-step measured for this rig on the project's 2-core machine (docs/benchmarks.md).
inline constexpr double cost_per_particle_step_s = 0.6e-6;
// Limits of the guard: refused beyond them unless forced.
inline constexpr double max_memory_bytes = 8.0 * (1ull << 30), max_run_time_s = 30.0 * 86400.0;
RunEstimate estimate_run(const SeriesConfig& c);
// Refuses (ConfigError) a run whose estimate is beyond the limits above, unless force.
void check_run_size(const SeriesConfig& c, bool force);

// Writes a file atomically: a temporary file in the same folder, fsync, then rename.
// On failure the temporary file is removed and the message names the file and the cause.
void write_atomic(const std::string& path, const std::string& content);
// Several files committed together: all are written and synced as temporary files first, then
// renamed; if any write fails, none is renamed, the temporaries are removed and the old files stay.
void write_all_atomic(const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace dem::io

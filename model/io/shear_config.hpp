#pragma once
// The shear-box TOML document: every key has a default (the paper's parameters), a unit and a doc
// line; unknown keys are rejected; `shearbox config --dump` prints default_shear_toml().
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "experiments/shear_box.hpp"

namespace dem::io {

struct SeriesConfig {
  ShearBoxConfig box;
  std::vector<double> normal_loads{200.0, 400.0, 600.0};  // [N]
  int seeds = 1;                 // packings per load (seed, seed + 1, ...)
  std::string area = "d64";      // shear area for Mohr-Coulomb: "d64" (stated box), "d60" (what Table 3 implies), "box" (pi box_radius^2)
  int peak_window = 5;           // records in the centred moving average of the peak
  int threads = 2;               // loads run in parallel on this many threads
  double vtk_interval = 0.0;     // [s] VTK snapshots during the shear (0 = none)
};

std::string default_shear_toml();
SeriesConfig read_series(const toml::table& root);
// The file (or, when empty, the default configuration) with `--set key=value` overrides applied.
SeriesConfig load_series(const std::string& file, const std::vector<std::string>& sets);
// The resolved configuration as TOML (saved beside the results).
std::string to_toml(const SeriesConfig& c);
double shear_area(const SeriesConfig& c);

// Writes a file atomically: a temporary file in the same folder, fsync, then rename.
void write_atomic(const std::string& path, const std::string& content);

}  // namespace dem::io

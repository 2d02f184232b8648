#pragma once
// Measured direct shear data (the calibration and diagnosis inputs), as CSV with a header line:
//   peaks:  normal load, peak shear                      e.g. normal_load_N,peak_shear_force_N
//   curves: normal load, displacement, shear[, dilation]  e.g. normal_stress_kPa,displacement_mm,shear_stress_kPa
// Each column is named by its quantity and its unit (the list in measured_data.cpp, docs/user-guide.md,
// measured data): forces in N or kN, stresses in Pa or kPa (turned into forces with the box's shear
// area), displacements in m or mm; dilation or vertical_displacement (positive: the specimen grows). The
// columns may come in any order. One row per peak, or one row per sample of each curve with the rows of
// one load together. Loads are > 0 and increase (row by row for peaks, block by block for curves); at
// least two loads; every value is a finite number, none negative except the dilation (a contraction)
// and a curve's force (a load-cell zero or noise near 0). Blank lines and lines starting with '#' are
// skipped. Every rejection names the line and the problem. Values are kept in SI (N, m).
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace dem::io {

struct MeasuredDataError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct MeasuredCurve {
  double normal_load_N = 0.0;
  std::vector<double> displacement_m, shear_force_N, dilation_m;  // dilation empty when not given
};

struct MeasuredData {
  bool has_curves = false, has_dilation = false;
  std::vector<double> normal_loads_N;      // increasing
  std::vector<double> peak_shear_force_N;  // given, or the largest force of each curve
  std::vector<MeasuredCurve> curves;       // empty for peaks-only data
};

// name: what the messages call the input (a file name). min_loads: 2 for data that is fitted (a
// calibration, a Mohr-Coulomb fit, the diagnosis' training data); 1 for held-out data, only predicted.
// area_m2: the shear area that turns stress columns into forces (0: none known; a stress is refused).
MeasuredData parse_measured(std::string_view text, const std::string& name, std::size_t min_loads = 2,
                            double area_m2 = 0.0);
MeasuredData read_measured(const std::string& path, std::size_t min_loads = 2, double area_m2 = 0.0);
// Several files of one data set (e.g. one file per load): each read as above with at least one load, all
// with the same columns; their loads, each in one file only, together in increasing order, at least
// min_loads of them. One path is read_measured(path).
MeasuredData read_measured(const std::vector<std::string>& paths, std::size_t min_loads = 2, double area_m2 = 0.0);
// The paths as a command line gives them (space-separated), for messages and reports.
std::string joined(const std::vector<std::string>& paths);

}  // namespace dem::io

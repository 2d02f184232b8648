#pragma once
// Measured direct shear data (the calibration and diagnosis inputs), as CSV with a header line:
//   peaks:  normal_load_N,peak_shear_force_N
//   curves: normal_load_N,displacement_m,shear_force_N[,dilation_m]
// One row per peak, or one row per sample of each curve with the rows of one load together. Loads are
// > 0 and increase (row by row for peaks, block by block for curves); at least two loads; every value
// is a finite number, none negative except the dilation (a contraction) and a curve's force (a load-cell zero or noise near 0). Blank lines and
// lines starting with '#' are skipped. Every rejection names the line and the problem.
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
MeasuredData parse_measured(std::string_view text, const std::string& name, std::size_t min_loads = 2);
MeasuredData read_measured(const std::string& path, std::size_t min_loads = 2);

}  // namespace dem::io

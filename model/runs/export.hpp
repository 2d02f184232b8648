#pragma once
// `shearbox export`: a saved sample (samples/seed_<s>.sample) or a shear-test checkpoint
// (<load>/checkpoint.state) out to other codes: a LAMMPS/LIGGGHTS data file and a CSV of the particles
// (io/lammps_data.hpp).
#include <string>

namespace dem::runs {

struct ExportOptions {
  std::string input;        // the .sample or checkpoint.state
  std::string lammps, csv;  // --lammps FILE.data, --csv FILE.csv (at least one)
};

// Writes the files asked for and returns what it wrote, for the console. Throws io::ConfigError for an
// input that is neither a sample nor a checkpoint (or is damaged), or when no output is asked.
std::string export_packing(const ExportOptions& o);

}  // namespace dem::runs

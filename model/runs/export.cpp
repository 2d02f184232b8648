#include "runs/export.hpp"

#include <fstream>
#include <utility>
#include <vector>

#include "io/lammps_data.hpp"
#include "io/parameters.hpp"
#include "io/shear_config.hpp"
#include "io/state_codec.hpp"
#include "io/toml_config.hpp"
#include "runs/run.hpp"

namespace dem::runs {

std::string export_packing(const ExportOptions& o) {
  if (o.lammps.empty() && o.csv.empty())
    throw io::ConfigError("give --lammps FILE.data, --csv FILE.csv or both");
  System system;
  std::string what;
  before_any_work([&] {
    std::ifstream in(o.input, std::ios::binary);
    if (!in) throw io::ConfigError("cannot read " + o.input);
    char magic[16] = {};
    in.read(magic, sizeof magic - 1);
    const std::string kind(magic);
    if (kind == "SHEARBOX-SAMPLE") {
      system = io::load_sample(o.input, nullptr).system;
      what = "sample";
    } else if (kind == "SHEARBOX-TEST") {
      const ShearTestState st = io::load_shear_state(o.input, nullptr);
      system = st.system;
      what = "shear-test checkpoint at " + io::format_number(st.normal_load_N) + " N (" +
             (st.phase == ShearTestState::Phase::done ? std::string("finished")
                                                      : (st.phase == ShearTestState::Phase::load ? "loading" : "shearing") +
                                                            std::string(", step ") + std::to_string(st.step)) +
             ")";
    } else {
      throw io::ConfigError(o.input + " is neither a saved sample nor a shear-test checkpoint of shearbox");
    }
  });
  const std::string title = "shearbox " + what + " " + o.input + ", " + std::to_string(system.particles.size()) + " spheres";
  std::vector<std::pair<std::string, std::string>> files;
  if (!o.lammps.empty()) files.emplace_back(o.lammps, io::lammps_data(system, title));
  if (!o.csv.empty()) files.emplace_back(o.csv, io::particles_csv(system));
  io::write_all_atomic(files);
  std::string out = "exported " + std::to_string(system.particles.size()) + " spheres of the " + what + " to";
  for (const auto& [path, text] : files) out += " " + path;
  return out;
}

}  // namespace dem::runs

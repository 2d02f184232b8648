#pragma once
// Shared by the commands that run many shear tests (calibrate, diagnose): the probe journal that makes
// them resumable, the checks of measured data against the rig, and the conversion of a measured-data
// file to the calibration's form.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "calibration/calibration.hpp"
#include "io/measured_data.hpp"
#include "io/parameters.hpp"
#include "io/shear_config.hpp"
#include "io/toml_config.hpp"

namespace dem::io {

// The probe journal: every finished shear test of the calibration is kept in DIR/probes/ under the
// hash of its full configuration and load (the text is stored too and compared on reuse), as soon as
// it finishes. A rerun of the same command on the same DIR (or --resume DIR) replays the
// deterministic probe sequence and finds each finished test there instead of running it again, so it
// ends with the same numbers; a killed run loses only the tests that were running.
class ProbeJournal {
 public:
  ProbeJournal(dem::runner::TestRunner& sim, std::filesystem::path dir, SeriesConfig base)
      : sim_(sim), dir_(std::move(dir)), base_(std::move(base)) {
    std::filesystem::create_directories(dir_);
    sim_.set_store({[this](const dem::ShearBoxConfig& c, double load, dem::calibration::Curve& curve) {
                      return read(key(c, load), curve);
                    },
                    [this](const dem::ShearBoxConfig& c, double load, const dem::calibration::Curve& curve) {
                      write(key(c, load), curve);
                    }});
  }
  ~ProbeJournal() { sim_.set_store({}); }
  ProbeJournal(const ProbeJournal&) = delete;
  ProbeJournal& operator=(const ProbeJournal&) = delete;
  std::size_t reused() const { return sim_.tests_recalled(); }

 private:
  std::string key(const dem::ShearBoxConfig& c, double load) const {
    SeriesConfig s = base_;
    s.box = c;
    std::ostringstream o;
    o.precision(17);
    o << canonical_toml(s) << "\n# load " << load << "\n";
    return o.str();
  }
  std::filesystem::path file(const std::string& k) const {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a
    for (unsigned char ch : k) h = (h ^ ch) * 1099511628211ull;
    char name[32];
    std::snprintf(name, sizeof name, "%016llx.csv", static_cast<unsigned long long>(h));
    return dir_ / name;
  }
  bool read(const std::string& k, dem::calibration::Curve& c) const {
    std::ifstream in(file(k));
    if (!in) return false;
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string marker = "\n#end-of-key\n";
    const auto split = text.find(marker);
    if (split == std::string::npos || text.substr(0, split) != k) return false;
    std::istringstream rows(text.substr(split + marker.size()));
    std::string line;
    while (std::getline(rows, line)) {  // x,F[,dilation]
      std::istringstream row(line);
      double x, f, dz;
      char comma;
      if (!(row >> x >> comma >> f)) break;
      c.displacement_m.push_back(x);
      c.shear_force_N.push_back(f);
      if (row >> comma >> dz) c.dilation_m.push_back(dz);
    }
    if (c.dilation_m.size() != c.displacement_m.size()) c.dilation_m.clear();
    return !c.displacement_m.empty();
  }
  void write(const std::string& k, const dem::calibration::Curve& c) const {
    std::ostringstream o;
    o.precision(17);
    o << k << "\n#end-of-key\n";
    const bool dz = c.dilation_m.size() == c.displacement_m.size();
    for (std::size_t n = 0; n < c.displacement_m.size(); ++n) {
      o << c.displacement_m[n] << ',' << c.shear_force_N[n];
      if (dz) o << ',' << c.dilation_m[n];
      o << '\n';
    }
    write_atomic(file(k).string(), o.str());
  }
  dem::runner::TestRunner& sim_;
  std::filesystem::path dir_;
  SeriesConfig base_;
};

// Checks measured data against the rig before any simulation (ConfigError naming the file): every load
// within what the rig's disk can apply, and displacements in metres (a direct shear test moves at most
// a few centimetres, so a curve beyond 0.1 m was written in millimetres).
inline void check_measured(const MeasuredData& d, const SeriesConfig& cfg, const std::string& file) {
  check_loads(cfg, d.normal_loads_N, file + ": normal_load_N");
  for (const auto& c : d.curves)
    for (double x : c.displacement_m)
      if (x > 0.1)
        throw ConfigError(file + ": the curve at " + format_number(c.normal_load_N) +
                                   " N reaches displacement_m = " + format_number(x) +
                                   "; displacements are in metres and a direct shear test moves at most a few "
                                   "centimetres: is the file in millimetres?");
}

// One line per finished shear test of a command that runs many (calibrate, diagnose, synth): the tests
// of the current batch done out of its size, the batch's ETA, and the tests run in all.
inline void print_test_progress(const char* command, std::size_t done, std::size_t batch, double elapsed_s,
                                std::size_t before) {
  const double eta = done > 0 ? elapsed_s * double(batch - done) / double(done) : 0.0;
  std::printf("  [%s] test %zu/%zu of this batch done, %.0f s, ETA %.0f s (%zu tests in all)\n", command, done, batch,
              elapsed_s, eta, before + done);
  std::fflush(stdout);
}

inline dem::calibration::Measured to_measured(const MeasuredData& d) {
  dem::calibration::Measured m;
  m.normal_loads_N = d.normal_loads_N;
  m.peak_shear_force_N = d.peak_shear_force_N;
  for (const auto& c : d.curves) m.curves.push_back({c.normal_load_N, c.displacement_m, c.shear_force_N, c.dilation_m});
  return m;
}

}  // namespace dem::io

#pragma once
// Shared by the commands that run many shear tests (calibrate, diagnose, synth): the probe journal
// that makes them resumable, and the conversion of a measured-data file to the calibration's form.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "calibration/calibration.hpp"
#include "io/measured_data.hpp"
#include "io/shear_config.hpp"

namespace shearbox {

// The probe journal: every finished shear test of the calibration is kept in DIR/probes/ under the
// hash of its full configuration and load (the text is stored too and compared on reuse). A rerun of
// the same command on the same DIR (or --resume DIR) replays the deterministic probe sequence and
// finds each finished test there instead of running it again, so it ends with the same numbers.
class JournalSimulator : public dem::calibration::Simulator {
 public:
  JournalSimulator(dem::calibration::Simulator& inner, std::filesystem::path dir, dem::io::SeriesConfig base)
      : inner_(inner), dir_(std::move(dir)), base_(std::move(base)) {
    std::filesystem::create_directories(dir_);
  }
  dem::Sample sample(const dem::ShearBoxConfig& c) override { return inner_.sample(c); }
  std::vector<std::vector<dem::calibration::Curve>> shear(const std::vector<dem::ShearBoxConfig>& packings,
                                                          const std::vector<double>& loads) override {
    std::vector<std::vector<dem::calibration::Curve>> out(packings.size(), std::vector<dem::calibration::Curve>(loads.size()));
    bool all = true;
    for (std::size_t p = 0; p < packings.size(); ++p)
      for (std::size_t l = 0; l < loads.size(); ++l) all = read(key(packings[p], loads[l]), out[p][l]) && all;
    if (all) {
      reused_ += packings.size() * loads.size();
      return out;
    }
    out = inner_.shear(packings, loads);
    for (std::size_t p = 0; p < packings.size(); ++p)
      for (std::size_t l = 0; l < loads.size(); ++l) write(key(packings[p], loads[l]), out[p][l]);
    return out;
  }
  std::size_t reused() const { return reused_; }

 private:
  std::string key(const dem::ShearBoxConfig& c, double load) const {
    dem::io::SeriesConfig s = base_;
    s.box = c;
    std::ostringstream o;
    o.precision(17);
    o << dem::io::to_toml(s) << "\n# load " << load << "\n";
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
    double x, f;
    char comma;
    while (rows >> x >> comma >> f) {
      c.displacement_m.push_back(x);
      c.shear_force_N.push_back(f);
    }
    return !c.displacement_m.empty();
  }
  void write(const std::string& k, const dem::calibration::Curve& c) const {
    std::ostringstream o;
    o.precision(17);
    o << k << "\n#end-of-key\n";
    for (std::size_t n = 0; n < c.displacement_m.size(); ++n) o << c.displacement_m[n] << ',' << c.shear_force_N[n] << '\n';
    dem::io::write_atomic(file(k).string(), o.str());
  }
  dem::calibration::Simulator& inner_;
  std::filesystem::path dir_;
  dem::io::SeriesConfig base_;
  std::size_t reused_ = 0;
};

inline dem::calibration::Measured to_measured(const dem::io::MeasuredData& d) {
  dem::calibration::Measured m;
  m.normal_loads_N = d.normal_loads_N;
  m.peak_shear_force_N = d.peak_shear_force_N;
  for (const auto& c : d.curves) m.curves.push_back({c.normal_load_N, c.displacement_m, c.shear_force_N});
  return m;
}

}  // namespace shearbox

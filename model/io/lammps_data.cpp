#include "io/lammps_data.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "io/parameters.hpp"
#include "io/toml_config.hpp"

namespace dem::io {

namespace {
double density_of(const Particles& p, std::size_t i) {
  return p.mass[i] / (4.0 / 3.0 * pi * p.radius[i] * p.radius[i] * p.radius[i]);
}
// Splits a line on the separator (' ' splits on any run of blanks); a trailing # comment is dropped.
std::vector<std::string> fields(const std::string& line, char sep) {
  std::vector<std::string> out;
  const std::string text = line.substr(0, line.find('#'));
  if (sep == ' ') {
    std::istringstream in(text);
    for (std::string f; in >> f;) out.push_back(f);
  } else {
    std::string f;
    std::istringstream in(text);
    while (std::getline(in, f, sep)) out.push_back(f);
  }
  return out;
}

double number(const std::string& text, const std::string& where, const std::string& what) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v))
    throw ConfigError(where + ": " + what + " is '" + text + "', not a finite number");
  return v;
}

struct Row {
  double id, diameter_or_radius, density;
  Vec3 x;
  std::string where;
};

// LAMMPS data file: the header's "N atoms", then the Atoms section "id type diameter density x y z".
std::vector<Row> lammps_rows(std::ifstream& in, const std::string& file) {
  std::vector<Row> rows;
  std::string line;
  long atoms = -1;
  int n = 0;
  bool in_atoms = false;
  while (std::getline(in, line)) {
    ++n;
    const std::string where = file + ":" + std::to_string(n);
    const auto f = fields(line, ' ');
    if (n == 1) continue;  // the title line
    if (f.size() == 2 && f[1] == "atoms") atoms = static_cast<long>(number(f[0], where, "the atom count"));
    if (!f.empty() && f[0] == "Atoms") {
      in_atoms = true;
      continue;
    }
    if (!in_atoms || f.empty()) continue;
    if (std::isalpha(static_cast<unsigned char>(f[0][0]))) break;  // the next section
    if (f.size() < 7) throw ConfigError(where + ": an Atoms line needs id type diameter density x y z; it has " +
                                        std::to_string(f.size()) + " value(s)");
    rows.push_back({number(f[0], where, "id"), number(f[2], where, "diameter"), number(f[3], where, "density"),
                    Vec3(number(f[4], where, "x"), number(f[5], where, "y"), number(f[6], where, "z")), where});
  }
  if (!in_atoms) throw ConfigError(file + ": no Atoms section (a LAMMPS data file of atom_style sphere is expected)");
  if (atoms != static_cast<long>(rows.size()))
    throw ConfigError(file + ": the header declares " + std::to_string(atoms) + " atoms, the Atoms section has " +
                      std::to_string(rows.size()));
  for (auto& r : rows) r.diameter_or_radius *= 0.5;
  return rows;
}

// The CSV of particles_csv: columns found by name in the header.
std::vector<Row> csv_rows(std::ifstream& in, const std::string& file) {
  std::string line;
  if (!std::getline(in, line)) throw ConfigError(file + ": the file is empty");
  const auto header = fields(line, ',');
  std::map<std::string, std::size_t> col;
  for (std::size_t k = 0; k < header.size(); ++k) col[header[k]] = k;
  for (const char* name : {"id", "x_m", "y_m", "z_m", "radius_m", "density_kg_m3"})
    if (!col.count(name)) throw ConfigError(file + ":1: the header has no column " + std::string(name));
  std::vector<Row> rows;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::string where = file + ":" + std::to_string(n);
    const auto f = fields(line, ',');
    if (f.size() != header.size())
      throw ConfigError(where + ": " + std::to_string(f.size()) + " value(s), the header has " +
                        std::to_string(header.size()) + " columns");
    rows.push_back({number(f[col["id"]], where, "id"), number(f[col["radius_m"]], where, "radius_m"),
                    number(f[col["density_kg_m3"]], where, "density_kg_m3"),
                    Vec3(number(f[col["x_m"]], where, "x_m"), number(f[col["y_m"]], where, "y_m"),
                         number(f[col["z_m"]], where, "z_m")),
                    where});
  }
  return rows;
}
}  // namespace

Packing read_packing(const std::string& file, double density) {
  const auto ends_with = [&](const std::string& e) {
    return file.size() >= e.size() && file.compare(file.size() - e.size(), e.size(), e) == 0;
  };
  if (!ends_with(".data") && !ends_with(".csv"))
    throw ConfigError(file + ": a packing is a LAMMPS data file (.data) or a particle CSV (.csv)");
  std::ifstream in(file);
  if (!in) throw ConfigError(file + ": cannot be read");
  std::vector<Row> rows = ends_with(".data") ? lammps_rows(in, file) : csv_rows(in, file);
  if (rows.empty()) throw ConfigError(file + ": no spheres");
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.id < b.id; });
  Packing p;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Row& r = rows[k];
    if (k > 0 && r.id == rows[k - 1].id) throw ConfigError(r.where + ": id " + format_number(r.id) + " appears twice");
    if (!(r.diameter_or_radius > 0.0)) throw ConfigError(r.where + ": the radius must be > 0");
    if (std::abs(r.density - density) > 1e-9 * density)
      throw ConfigError(r.where + ": density " + format_number(r.density) + " kg/m^3 is not the run's material.density " +
                        format_number(density) + " kg/m^3");
    p.x.push_back(r.x);
    p.radius.push_back(r.diameter_or_radius);
  }
  return p;
}

std::string lammps_data(const System& s, const std::string& title) {
  const Particles& p = s.particles;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  double rmax = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    lo = i ? lo.cwiseMin(p.x[i]) : p.x[i];
    hi = i ? hi.cwiseMax(p.x[i]) : p.x[i];
    rmax = std::max(rmax, p.radius[i]);
  }
  const double margin = rmax + 1e-3;
  int types = 1;
  for (std::size_t i = 0; i < p.size(); ++i) types = std::max(types, p.material[i] + 1);
  std::ostringstream o;
  o.precision(17);
  o << "# " << title << " (SI units)\n\n"
    << p.size() << " atoms\n" << types << " atom types\n\n"
    << lo.x() - margin << ' ' << hi.x() + margin << " xlo xhi\n"
    << lo.y() - margin << ' ' << hi.y() + margin << " ylo yhi\n"
    << lo.z() - margin << ' ' << hi.z() + margin << " zlo zhi\n\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    o << i + 1 << ' ' << p.material[i] + 1 << ' ' << 2.0 * p.radius[i] << ' ' << density_of(p, i) << ' ' << p.x[i].x()
      << ' ' << p.x[i].y() << ' ' << p.x[i].z() << '\n';
  o << "\nVelocities\n\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    o << i + 1 << ' ' << p.v[i].x() << ' ' << p.v[i].y() << ' ' << p.v[i].z() << ' ' << p.w[i].x() << ' '
      << p.w[i].y() << ' ' << p.w[i].z() << '\n';
  return o.str();
}

std::string particles_csv(const System& s) {
  const Particles& p = s.particles;
  std::ostringstream o;
  o.precision(17);
  o << "id,x_m,y_m,z_m,radius_m,contact_radius_m,density_kg_m3,material,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    o << i << ',' << p.x[i].x() << ',' << p.x[i].y() << ',' << p.x[i].z() << ',' << p.radius[i] << ','
      << p.contact_radius[i] << ',' << density_of(p, i) << ',' << p.material[i] << ',' << p.v[i].x() << ','
      << p.v[i].y() << ',' << p.v[i].z() << ',' << p.w[i].x() << ',' << p.w[i].y() << ',' << p.w[i].z() << '\n';
  return o.str();
}

}  // namespace dem::io

#include "io/lammps_data.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace dem::io {

namespace {
double density_of(const Particles& p, std::size_t i) {
  return p.mass[i] / (4.0 / 3.0 * pi * p.radius[i] * p.radius[i] * p.radius[i]);
}
}  // namespace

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

#include "particles/particles.hpp"

#include <stdexcept>

namespace dem {

std::size_t Particles::add(const Vec3& pos, double r, double density, int mat, const Vec3& vel, const Vec3& spin,
                           double contact_r) {
  if (!(r > 0.0)) throw std::invalid_argument("particle radius must be > 0");
  if (!(density > 0.0)) throw std::invalid_argument("particle density must be > 0");
  const double m = density * 4.0 / 3.0 * pi * r * r * r;
  x.push_back(pos);
  v.push_back(vel);
  w.push_back(spin);
  f.push_back(Vec3::Zero());
  t.push_back(Vec3::Zero());
  f_ext.push_back(Vec3::Zero());
  t_ext.push_back(Vec3::Zero());
  radius.push_back(r);
  contact_radius.push_back(contact_r > 0.0 ? contact_r : r);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / (0.4 * m * r * r));
  material.push_back(mat);
  motion.push_back(Motion::free);
  return x.size() - 1;
}

}  // namespace dem

#pragma once
// Spheres in a structure-of-arrays store. Every per-particle field is one flat array, indexed by the
// particle's position in the store (its id). Spheres are isotropic: I = 2/5 m R^2, no orientation.
#include <cstdint>
#include <vector>

#include "core/vec.hpp"

namespace dem {

enum class Motion : std::uint8_t {
  free,   // integrated
  fixed,  // velocity and spin held at their current values (clamped or prescribed by a test rig)
};

struct Particles {
  std::vector<Vec3> x, v, w;            // position [m], velocity [m/s], spin [rad/s]
  std::vector<Vec3> f, t;               // force [N] and torque [N m] of the current step
  std::vector<Vec3> f_ext, t_ext;       // constant external load applied every step
  std::vector<double> radius, contact_radius, mass, inv_mass, inv_inertia;
  std::vector<int> material;
  std::vector<Motion> motion;

  std::size_t size() const { return x.size(); }
  // Adds a sphere and returns its id. contact_radius = 0 means "same as radius".
  std::size_t add(const Vec3& pos, double r, double density, int mat, const Vec3& vel = Vec3::Zero(),
                  const Vec3& spin = Vec3::Zero(), double contact_r = 0.0);
  double inertia(std::size_t i) const { return 1.0 / inv_inertia[i]; }
};

}  // namespace dem

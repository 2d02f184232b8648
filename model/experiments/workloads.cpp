#include "experiments/workloads.hpp"

#include <cmath>
#include <map>
#include <random>

namespace dem::workloads {

const dem::Sample& shear_box_sample(bool bonded) {
  static std::map<bool, dem::Sample> cache;
  auto it = cache.find(bonded);
  if (it == cache.end()) {
    dem::ShearBoxConfig c;
    c.preparation = "gravity_fill";  // the bed the benchmarks and the peer race were measured on
    c.bonds_enabled = bonded;
    it = cache.emplace(bonded, dem::prepare_sample(c)).first;
  }
  return it->second;
}

dem::System dense_packing(std::size_t n) {
  dem::System s;
  const int m = s.materials.add({"soil", 2.0 * 2.88e6 * 1.3, 0.3, 1800.0});
  s.materials.set_pair_material(m, m, {0.5, 0.6});
  const auto side = static_cast<std::size_t>(std::ceil(std::cbrt(static_cast<double>(n))));
  // A simple cubic lattice of spacing a, spheres a little larger than a/2, in a closed box of six
  // planes that each overlap the outer spheres by 2 um: every lattice neighbour and every outer sphere
  // is in contact (overlaps <= 24 um, 1 % of the radius), so the packing stays dense - about 3
  // contacts per sphere - for as long as a benchmark runs (a free packing would fly apart within a few
  // contact times). Small random velocities.
  const double a = 0.004;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = k % side, j = (k / side) % side, l = k / (side * side);
    const dem::Vec3 x(a * i + 4e-6 * (u(rng) - 0.5), a * j + 4e-6 * (u(rng) - 0.5), a * l + 4e-6 * (u(rng) - 0.5));
    const dem::Vec3 v(1e-4 * (u(rng) - 0.5), 1e-4 * (u(rng) - 0.5), 1e-4 * (u(rng) - 0.5));
    s.particles.add(x, 0.5 * a + 1e-5 * u(rng), 1800.0, m, v);
  }
  const double lo = -0.5 * a + 2e-6;
  const std::size_t layers = (n + side * side - 1) / (side * side), rows = std::min(side, (n + side - 1) / side);
  const dem::Vec3 hi(a * (side - 1) + 0.5 * a - 2e-6, a * (rows - 1) + 0.5 * a - 2e-6,
                     a * (layers - 1) + 0.5 * a - 2e-6);
  for (int d = 0; d < 3; ++d) {
    dem::Vec3 nrm = dem::Vec3::Zero(), p_lo = dem::Vec3::Zero(), p_hi = dem::Vec3::Zero();
    nrm[d] = 1.0;
    p_lo[d] = lo;
    p_hi[d] = hi[d];
    s.walls.push_back(dem::make_plane("lo", p_lo, nrm, m));
    s.walls.push_back(dem::make_plane("hi", p_hi, -nrm, m));
  }
  s.settings.dt = 1e-5;
  s.settings.skin = 0.0005;
  s.initialise();
  return s;
}

}  // namespace dem::workloads

#include "workloads.hpp"

#include <cmath>
#include <map>
#include <random>

namespace bench {

const dem::Sample& shear_box_sample(bool bonded) {
  static std::map<bool, dem::Sample> cache;
  auto it = cache.find(bonded);
  if (it == cache.end()) {
    dem::ShearBoxConfig c;
    c.bonds_enabled = bonded;
    it = cache.emplace(bonded, dem::prepare_sample(c)).first;
  }
  return it->second;
}

dem::System dense_packing(std::size_t n) {
  dem::System s;
  const int m = s.materials.add({"soil", 2.0 * 2.88e6 * 1.3, 0.3, 1800.0});
  s.materials.set_interaction(m, m, {0.5, 0.6});
  const auto side = static_cast<std::size_t>(std::ceil(std::cbrt(static_cast<double>(n))));
  const double a = 0.0041;  // lattice spacing: spheres of 2.0-2.2 mm overlap their neighbours a little
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = k % side, j = (k / side) % side, l = k / (side * side);
    const dem::Vec3 x(a * i + 2e-4 * (u(rng) - 0.5), a * j + 2e-4 * (u(rng) - 0.5), a * l + 2e-4 * (u(rng) - 0.5));
    const dem::Vec3 v(0.01 * (u(rng) - 0.5), 0.01 * (u(rng) - 0.5), 0.01 * (u(rng) - 0.5));
    s.particles.add(x, 0.0018 + 0.0004 * u(rng), 1800.0, m, v);
  }
  s.settings.dt = 1e-5;
  s.settings.skin = 0.0005;
  s.initialise();
  return s;
}

}  // namespace bench

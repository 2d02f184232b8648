#include "materials/materials.hpp"

#include <cmath>
#include <stdexcept>

#include "core/vec.hpp"

namespace dem {

double mixed_young(const Material& a, const Material& b) {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.young_modulus +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.young_modulus);
}

double mixed_shear(const Material& a, const Material& b) {
  return 1.0 / ((2.0 - a.poisson_ratio) / a.shear_modulus() + (2.0 - b.poisson_ratio) / b.shear_modulus());
}

double wall_young(const Material& a) { return a.young_modulus / (1.0 - a.poisson_ratio * a.poisson_ratio); }
double wall_shear(const Material& a) { return a.shear_modulus() / (2.0 - a.poisson_ratio); }

double damping_ratio(double e) {
  if (!(e > 0.0 && e <= 1.0)) throw std::invalid_argument("restitution must be in (0, 1]");
  const double l = std::log(e);
  return l / std::sqrt(l * l + pi * pi);
}

double rayleigh_time(const Material& m, double radius) {
  return pi * radius * std::sqrt(m.density / m.shear_modulus()) / (0.1631 * m.poisson_ratio + 0.8766);
}

double shear_modulus_for_rayleigh_time(const Material& m, double radius, double t) {
  const double root = pi * radius / (t * (0.1631 * m.poisson_ratio + 0.8766));
  return m.density * root * root;
}

PairParams PairParams::make(double Estar, double Gstar, double beta, double mu, double restitution, double mu_r) {
  return {Estar, Gstar, beta, mu, restitution, mu_r, std::sqrt(2.0 * Estar), std::sqrt(8.0 * Gstar)};
}

int MaterialTable::add(const Material& m) {
  const int old = n_;
  std::vector<PairMaterial> grown((old + 1) * (old + 1));
  for (int a = 0; a < old; ++a)
    for (int b = 0; b < old; ++b) grown[a * (old + 1) + b] = pair_materials_[a * old + b];
  pair_materials_ = std::move(grown);
  materials_.push_back(m);
  n_ = old + 1;
  return old;
}

void MaterialTable::set_pair_material(int a, int b, const PairMaterial& in) {
  if (a < 0 || b < 0 || a >= n_ || b >= n_) throw std::out_of_range("material index");
  pair_materials_[a * n_ + b] = in;
  pair_materials_[b * n_ + a] = in;
}

void MaterialTable::set_material(int i, const Material& m) { materials_.at(i) = m; }

void MaterialTable::finalise() {
  pairs_.assign(n_ * n_, {});
  wall_pairs_.assign(n_ * n_, {});
  for (int a = 0; a < n_; ++a)
    for (int b = 0; b < n_; ++b) {
      const PairMaterial& in = pair_materials_[a * n_ + b];
      const double beta = damping_ratio(in.restitution);
      pairs_[a * n_ + b] = PairParams::make(mixed_young(materials_[a], materials_[b]),
                                            mixed_shear(materials_[a], materials_[b]), beta, in.friction, in.restitution,
                                            in.rolling_friction);
      wall_pairs_[a * n_ + b] =
          PairParams::make(wall_young(materials_[a]), wall_shear(materials_[a]), beta, in.friction, in.restitution,
                           in.rolling_friction);
    }
}

}  // namespace dem

#pragma once
// Materials and their per-pair mixing (docs/theory.md, the contact model), done once at set-up and never in the force loop.
#include <string>
#include <vector>

namespace dem {

struct Material {
  std::string name = "material";
  double young_modulus = 0.0;  // E [Pa]
  double poisson_ratio = 0.0;  // nu [-], in (-1, 0.5)
  double density = 0.0;        // rho [kg/m^3]
  double shear_modulus() const { return young_modulus / (2.0 * (1.0 + poisson_ratio)); }
};

// What a pair of materials brings to their contacts (sphere-sphere, or sphere-wall): the pair material,
// set once per pair; the per-contact state is ContactHistory.
struct PairMaterial {
  double restitution = 0.5;  // e in (0, 1]
  double friction = 0.5;     // Coulomb coefficient mu_s >= 0
  double rolling_friction = 0.0;  // mu_r >= 0 of a law's rolling part (0 = off, the paper's model)
};

// Everything a contact law needs about a material pair, mixed once.
struct PairParams {
  double Estar = 0.0;  // effective Young's modulus [Pa]
  double Gstar = 0.0;  // effective shear modulus [Pa]
  double beta = 0.0;   // EDEM damping ratio ln e / sqrt(ln^2 e + pi^2), <= 0
  double mu = 0.0;     // Coulomb coefficient
  double restitution = 1.0;
  double mu_r = 0.0;   // rolling-resistance coefficient (contact/parts/rolling.hpp)
  // sqrt(2 E*) and sqrt(8 G*), so that the law needs one square root for sqrt(S m*) (see contact/parts/edem_damping.hpp).
  double sqrt_2Estar = 0.0, sqrt_8Gstar = 0.0;
  static PairParams make(double Estar, double Gstar, double beta, double mu, double restitution, double mu_r);
};

// 1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j
double mixed_young(const Material& a, const Material& b);
// G* = [(2-nu_i)/G_i + (2-nu_j)/G_j]^-1   (the paper prints (1-nu)/G without the inverse: a typo)
double mixed_shear(const Material& a, const Material& b);
// Rigid-wall limits: E* = E/(1-nu^2), G* = G/(2-nu)
double wall_young(const Material& a);
double wall_shear(const Material& a);
// beta = ln e / sqrt(ln^2 e + pi^2)
double damping_ratio(double restitution);

// Rayleigh time step T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766), R the smallest radius (EDEM manual).
double rayleigh_time(const Material& m, double radius);
// Its inverse in G, the Poisson ratio and density held: G = rho (pi R / (t (0.1631 nu + 0.8766)))^2.
double shear_modulus_for_rayleigh_time(const Material& m, double radius, double t);

// Per-material-pair tables. Particles and walls both name a material index; a wall contact uses the
// rigid-wall mixing of the particle's material and the pair material of the (particle, wall) pair.
class MaterialTable {
 public:
  int add(const Material& m);  // returns the index
  void set_material(int i, const Material& m);  // replace one (finalise again before the force loop)
  void set_pair_material(int a, int b, const PairMaterial& in);  // symmetric
  const Material& material(int i) const { return materials_.at(i); }
  int size() const { return static_cast<int>(materials_.size()); }

  // Mix all pairs; call after the last add/set_pair_material and before the force loop.
  void finalise();
  const PairParams& pair(int a, int b) const { return pairs_[a * n_ + b]; }
  const PairParams* pair_table() const { return pairs_.data(); }  // pair(a, b) at a * size() + b
  const PairParams& wall_pair(int particle_mat, int wall_mat) const { return wall_pairs_[particle_mat * n_ + wall_mat]; }
  const PairParams* wall_pair_table() const { return wall_pairs_.data(); }  // wall_pair(a, b) at a * size() + b
  const PairMaterial& pair_material(int a, int b) const { return pair_materials_[a * n_ + b]; }

 private:
  std::vector<Material> materials_;
  std::vector<PairMaterial> pair_materials_;  // n x n, grown on add
  std::vector<PairParams> pairs_, wall_pairs_;
  int n_ = 0;
};

}  // namespace dem

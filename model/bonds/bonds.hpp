#pragma once
// Parallel bonds in the form of EDEM's "Hertz-Mindlin with bonding" (after Potyondy & Cundall 2004),
// docs/theory.md, the bond model. A bond joins two spheres whose contact radii overlapped at formation and carries, from zero,
//   dFn = -S_n A vn dt,  dFt = -S_t A vt dt,  dMn = -S_t J wn dt,  dMt = -S_n (J/2) wt dt
// with A = pi R_B^2, J = pi R_B^4 / 2, (vn, vt) the relative velocity of the bond's contact point
// (spins included) along/across the bond axis and (wn, wt) the relative spin along/across it.
// The shear force and both moment vectors turn with the pair. A bond breaks, for good, when
//   sigma = Fn_tension/A + 2|Mt| R_B/J >= sigma_c   or   tau = |Ft|/A + |Mn| R_B/J >= tau_c.
// It acts on top of the Hertz-Mindlin contact; EDEM's bond equations have no damping, and neither do these.
#include <cstdint>
#include <vector>

#include "bonds/bond_kernel.hpp"
#include "core/vec.hpp"
#include "neighbours/neighbour_list.hpp"
#include "particles/particles.hpp"

namespace dem {

struct BondParams {
  double normal_stiffness = 0.0;  // S_n^B [N/m^3]
  double shear_stiffness = 0.0;   // S_t^B [N/m^3]
  double normal_strength = 0.0;   // sigma_c [Pa]
  double shear_strength = 0.0;    // tau_c [Pa]
  double radius = 0.0;            // R_B [m] when radius_is_factor is false, else a multiple of the smaller radius
  bool radius_is_factor = false;
};

enum class BondFailure : std::uint8_t { none, tension_bending, shear_twist };
const char* failure_name(BondFailure f);

struct BondBreak {
  double time;
  std::uint32_t i, j;
  BondFailure mode;
  double sigma, tau;  // the stresses at break [Pa]
  Vec3 position;      // bond contact point at break
};

// Flat arrays, one entry per bond, in the order the bonds were formed (sorted by (i, j)).
struct BondStore {
  std::vector<Pair> pair;
  std::vector<double> radius, area, polar;  // R_B, A, J
  std::vector<double> kn, kt;               // S_n^B, S_t^B per bond
  std::vector<double> sigma_c, tau_c;
  std::vector<double> tension;    // normal force on i along +n (i.e. towards j): > 0 in tension [N]
  std::vector<Vec3> shear;        // shear force on i [N]
  std::vector<double> twist;      // moment on i about +n [N m]
  std::vector<Vec3> bending;      // bending moment on i [N m]
  std::vector<std::uint8_t> intact;
  std::vector<BondBreak> breaks;  // the break log
  Incidence incidence;

  std::size_t size() const { return pair.size(); }
  std::size_t intact_count() const;
  // Strain energy of bond k: Fn^2/(2 S_n A) + |Ft|^2/(2 S_t A) + Mn^2/(2 S_t J) + |Mt|^2/(2 S_n J/2).
  double energy(std::size_t k) const;
  double total_energy() const;
  // Stresses of the breakage criteria for bond k.
  double sigma(std::size_t k) const;
  double tau(std::size_t k) const;
  void clear();
};

// Forms a bond between every pair not yet bonded whose contact radii overlap (|xi - xj| < Rc_i + Rc_j).
// Only pairs among the first `among_first` particles are bonded (a rig appends its own drivers after the
// material). Returns the number of bonds formed.
std::size_t form_bonds(BondStore& bonds, const Particles& p, const BondParams& params,
                       std::size_t among_first = static_cast<std::size_t>(-1));
// Forms one bond between particles a and b (any order), e.g. from a test rig.
void add_bond(BondStore& bonds, const Particles& p, std::size_t a, std::size_t b, const BondParams& params);

// Output of one bond update, per bond: force on i and torques on i and j.
struct BondOutput {
  std::vector<Vec3> f_i, t_i, t_j;
  std::vector<std::uint8_t> broke;  // scratch: bonds that broke in this update
};

// Advances every intact bond by dt with the current positions, velocities and spins (velocities at the
// half step under velocity Verlet), checks breakage, and writes the per-bond loads into out. The
// arithmetic runs on SIMD batches of bonds (bonds/bond_kernel.hpp); every kernel gives the same bits.
void update_bonds(BondStore& bonds, const Particles& p, double dt, double time, BondOutput& out,
                  const BondKernel& kernel = default_bond_kernel());

}  // namespace dem

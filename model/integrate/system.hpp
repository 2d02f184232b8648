#pragma once
// A DEM system: particles, walls, bonds, one contact law, and the velocity-Verlet step.
//
// Force evaluation needs no atomics and gives the same bits for any thread count: every particle sums
// the loads of its pairs, then of its bonds, in increasing order. Over threads, pass 1 evaluates every
// neighbour pair (and every bond) into per-pair arrays and pass 2 gathers them per particle; on one
// thread, each block of pairs is added to its particles as soon as it is evaluated. Contact histories
// live in a flat array parallel to the sorted neighbour list and are carried across rebuilds by their
// (i, j) key.
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "bonds/bonds.hpp"
#include "contact/registry.hpp"
#include "materials/materials.hpp"
#include "neighbours/neighbour_list.hpp"
#include "particles/particles.hpp"
#include "walls/walls.hpp"

namespace dem {

namespace io {
struct StateCodec;  // saves and restores a System bit for bit (model/io/state_codec.hpp)
}

struct Settings {
  // Integration
  double dt = 1e-5;               // time step [s]
  double skin = 0.0;              // Verlet skin [m]; 0 = 0.2 x the smallest radius
  // dt above 0.2 x the smallest Rayleigh time is refused at initialise unless allowed (tests that
  // impose the motion instead of integrating it allow it).
  bool allow_large_dt = false;
  // Physics
  Vec3 gravity = Vec3::Zero();    // [m/s^2]
  double viscous_damping = 0.0;   // background damping rate c [1/s]: F -= c m v, T -= c I w (off by default)
  bool particle_contacts = true;  // Hertz-Mindlin between particles (tests of bonds alone switch it off)
  // Two wall contacts of one sphere whose normals are closer than this angle are one physical contact
  // seen by two primitives (a seam or shared edge); only the deeper is kept. 0 disables the merge.
  double wall_merge_angle_deg = 30.0;
  // Guards, checked every guard_interval steps (0 = never): non-finite positions, velocities, spins or
  // loads, and overlaps above max_overlap_fraction of the smaller radius, stop the run. The default 2.0
  // stops only where one sphere has passed into the other (a particle tunnelling, a numerical failure);
  // Hertz's law has left its small-strain range long before, which the runs report (max_overlap_ratio):
  // the paper's soft spheres (G = 2.88 MPa) reach overlaps of 0.8-1.0 of the smaller radius at 600 N,
  // at contact forces of only ~20 N (docs/reliability.md, guards during a run). Sphere-wall overlaps
  // stop at min(1, this) x the radius: a centre through a wall.
  std::uint64_t guard_interval = 100;
  double max_overlap_fraction = 2.0;
  // Energy audit: the run stops when the energy (kinetic + gravity and constant-load potential + the
  // contacts' stored energy as the law reports it + bond strain energy) exceeds its value at the first
  // check plus the work the walls and prescribed particles did on the free particles by more than this
  // fraction of the energy scale (largest kinetic + elastic energy seen, plus the absolute wall work).
  // Contacts and friction only dissipate, so a gain means an unstable integration (dt too large) or a
  // bug. 0 disables it.
  double max_energy_gain = 0.25;
};

// A guard stopped the simulation; the message names the step, the particle or contact and the quantity.
struct SimulationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr std::size_t max_walls = 32;


class System {
 public:
  Particles particles;
  MaterialTable materials;
  std::vector<Wall> walls;
  BondStore bonds;
  AnyLaw law = HertzMindlinEDEM{};
  Settings settings;
  double time = 0.0;
  std::uint64_t steps = 0;
  // Keep every pair's loads of the last evaluation for pair_force(). Off, the pass on one thread adds
  // them to the particles block by block and keeps none (less memory traffic per step).
  bool keep_pair_loads = false;

  // Mixes material pairs, builds the neighbour list and evaluates the initial forces.
  void initialise();
  // Makes room for particles appended to the store after initialise (their wall slots start empty; their
  // forces are evaluated in the next step); every history, the walls' forces and the energy audit are
  // kept. Appended particles must not change the smallest Rayleigh time.
  void particles_appended();
  // One velocity-Verlet step: half kick, drift (particles and walls), forces, half kick.
  void step();
  void run(std::uint64_t n) {
    for (std::uint64_t k = 0; k < n; ++k) step();
  }
  // One force evaluation at the current state. It advances contact and bond histories by dt, so call
  // it once per step (step() does); tests that impose positions and velocities call it directly.
  void evaluate_forces();

  // Observers of the last force evaluation.
  std::size_t contact_count() const;       // sphere-sphere pairs in contact
  std::size_t wall_contact_count() const;  // sphere-wall contacts
  const std::vector<Pair>& neighbour_pairs() const { return neighbours_.pairs(); }
  std::uint64_t neighbour_builds() const { return neighbours_.builds(); }
  // Contact force on i for neighbour pair k (zero if not in contact); needs keep_pair_loads.
  Vec3 pair_force(std::size_t k) const;
  const ContactHistory& pair_history(std::size_t k) const { return history_[k]; }
  // Force of wall w on particle p in the last evaluation.
  const Vec3& wall_force_on(std::size_t p, std::size_t w) const { return wall_f_[p * walls.size() + w]; }
  // Energies of the free particles (those with prescribed motion are drivers, like walls).
  double kinetic_energy() const;  // translational + rotational [J]
  // -sum m g.x - sum f_ext.x (gravity and the constant external loads as potentials) [J]
  double potential_energy() const;
  // Energy stored by the touching contacts, as the law reports it (ContactLaw::stored_energy: for the
  // Hertz-Mindlin laws 8/15 E* sqrt(R*) delta^5/2 and the tangential spring's) + bond strain energy [J]
  double elastic_energy() const;
  // Work done on the free particles by the walls and by particles with prescribed motion since
  // initialise: sum over steps of -F . v dt, F the contact load on the driver [J]
  double wall_work() const { return wall_work_; }
  // Largest sphere-sphere overlap divided by the smaller radius, over the contacts of the last evaluation.
  double max_overlap_ratio() const;

 private:
  friend struct io::StateCodec;
  template <class Law>
  void sphere_contacts(const Law& law);
  template <class Law>
  void wall_contacts(const Law& law);
  void refresh_neighbours();
  void index_wall_candidates();  // wall_cand_particle_ from wall_cand_start_
  Vec3 base_force(std::size_t i) const;
  Vec3 base_torque(std::size_t i) const;
  void check_guards();

  NeighbourList neighbours_;
  // Walls each particle may touch before the next rebuild (compressed rows), and the wall origins at
  // the last build: a wall that moves uses up skin like a particle that moves.
  std::vector<std::uint32_t> wall_cand_start_, wall_cand_;
  std::vector<std::uint32_t> wall_cand_particle_;  // the particle of each candidate entry
  std::vector<std::uint32_t> wall_cand_mask_;      // scratch of a rebuild: bit w set if wall w is a candidate
  static_assert(max_walls <= 32, "one bit per wall in wall_cand_mask_");
  std::vector<Vec3> wall_origin_at_build_;
  std::vector<Vec3> v_pred_, w_pred_;  // v + dt/2 f/m, w + dt/2 t/I with the previous step's loads
  std::vector<ContactHistory> history_;  // parallel to neighbours_.pairs()
  // Each pair's force on i and torques on i and j, parallel to the pair list, where the gather pass or
  // keep_pair_loads needs them (else empty or stale).
  std::vector<Vec3> pair_f_, pair_ti_, pair_tj_;
  // On one thread, loads reach the particles in one pass (evaluate_forces), with a scratch of one block of pairs.
  bool one_pass_ = false;
  bool pair_slots_zero_apart_ = false;  // pair_f_, pair_ti_, pair_tj_ hold zeros for every pair apart
  std::vector<Vec3> block_f_, block_ti_, block_tj_;
  std::vector<std::uint8_t> touching_;
  std::vector<ContactHistory> wall_history_;  // [particle * n_walls + wall]
  std::vector<Vec3> wall_f_;
  std::vector<std::uint8_t> wall_touching_;
  // Scratch of the wall pass: overlap, normal and the torque on the particle per candidate entry (of
  // wall_cand_), the touches' slots and entries in particle and candidate order, the walls' velocities
  // and materials.
  std::vector<double> wall_overlap_;
  std::vector<Vec3> wall_n_, wall_t_;
  std::vector<std::uint32_t> wall_touch_slot_, wall_touch_entry_;
  std::vector<Vec3> wall_velocity_;
  std::vector<int> wall_material_;
  BondOutput bond_out_;
  bool initialised_ = false;
  // Energy audit (Settings::max_energy_gain).
  double wall_work_ = 0.0, wall_work_abs_ = 0.0;
  double energy_ref_ = 0.0, energy_scale_ = 0.0;
  bool energy_ref_set_ = false;
};

// Smallest Rayleigh time over the particles (docs/theory.md, the contact model).
double rayleigh_time_step(const System& s);

}  // namespace dem

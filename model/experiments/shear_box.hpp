#pragma once
// The direct shear test of Kotrocz & Kerenyi (2016) as phases over a System (docs/theory.md, the rig and the protocol):
//   fill -> settle under gravity (and, only if configured and needed, an explicit damped phase)
//   -> bond -> load through a rigid disk free to move vertically -> shear the upper ring.
// Walls: base plane; lower ring (fixed) with a rim flange at the shear plane; upper ring (moving) with
// its own rim flange; the loading disk inside the upper ring. The rims close the opening between the
// rings when the upper ring moves, so no particle can leave through it.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <functional>
#include <string>
#include <vector>

#include "bonds/bonds.hpp"
#include "contact/contact_law.hpp"
#include "integrate/system.hpp"
#include "materials/materials.hpp"

namespace dem {

struct ShearBoxConfig {
  // Geometry [m]. The rings' cross-section (docs/theory.md, the rig): "cylinder" of box_radius (the paper's
  // 64 mm box), "square" of side box_length, or "rectangle" of box_length along the shear direction x by
  // box_width across it (the 60 and 100 mm boxes of BS 1377-7 and ASTM D3080).
  std::string shape = "cylinder";
  double box_radius = 0.032;       // cylinder: inner radius of both rings
  double box_length = 0.060;       // square and rectangle: inner side along x (square: both sides)
  double box_width = 0.060;        // rectangle: inner side along y
  double ring_height = 0.0127;     // each ring; the shear plane is at z = ring_height
  double rim_width = 0.020;        // width of the rim flanges outside the rings: > shear distance + 2 radius_max
  double disk_clearance = 0.0005;  // gap between the loading disk (or plate) and the rings
  // The loading disk's face (docs/theory.md, the rig): "plate", a smooth rigid plane (friction_wall); or
  // "spheres", the plate faced with one hexagonal layer of spheres of disk_sphere_radius that move with
  // it, without contacts among them and touching the soil as soil spheres do: the paper's "disk made
  // of spherical elements".
  std::string disk_face = "spheres";
  double disk_sphere_radius = 0.002;  // [m]
  double sleeve_height = 0.08;     // upper-ring wall height above the shear plane (holds the loose fill)
  // Particles
  double radius_min = 0.002, radius_max = 0.0045;  // [m]
  std::string size_distribution = "uniform_radius";  // or "uniform_volume"
  double contact_radius_factor = 4.0 / 3.0;  // R_contact / R (Table 1: 2.67-6 mm for 2-4.5 mm)
  double fill_porosity = 0.415;  // particles are generated until their volume is (1 - this) x both rings
  double fill_height = 0.085;    // the loose fill is placed in 0 <= z <= fill_height
  // How the fill becomes a bed (docs/theory.md, sample preparation):
  //   "gravity_fill": the loose fill falls and settles with the contact friction of the test;
  //   "frictionless_deposition": it falls and settles with every friction coefficient at 0 (a dense,
  //   near random-close bed), then friction is restored and the bed settled again.
  std::string preparation = "frictionless_deposition";
  unsigned seed = 1;
  // Material and contact (Table 1)
  Material soil{"soil", 2.0 * 2.88e6 * 1.3, 0.3, 1800.0};  // E from G = 2.88 MPa, nu = 0.3
  double restitution = 0.5, friction_particle = 0.6, friction_wall = 0.5;
  std::string law = "hertz_mindlin";
  TensileDamping tensile = TensileDamping::keep;
  // Bonds (Table 1)
  bool bonds_enabled = true;
  BondParams bond{1.2e7, 1.2e7, 7.738e4, 3.869e4, 1.2e-3, false};
  std::string bond_stage = "after_settling";  // or "after_consolidation"
  // Protocol
  double dt = 1e-5;                 // [s] of the preparation, and of the test unless test_dt is set
  double test_dt = 0.0;             // [s] of the loading and the shear (0 = dt)
  // Which protocol the loading and the shear follow (test_protocol below): "paper", the keys as given;
  // "fast", a larger step and a faster shear chosen from the material, the bonds and the load.
  std::string protocol_profile = "paper";
  double settle_speed = 1e-5;       // settled when the largest particle speed is below this [m/s]
  double settle_time_max = 1.5;     // cap of the gravity-only settling [s]
  double settle_damping = 20.0;     // rate [1/s] of the explicit damped phase after the cap (0 = none)
  double settle_damping_time_max = 1.5;  // cap of the damped phase [s]
  // G used while the sample is filled and settled (0 = the material's). The calibration settles all its
  // probes at the base G, so that probes of another G shear the same packing (common random numbers);
  // the test itself always runs with the material's G (start_shear_test).
  double settle_shear_modulus = 0.0;  // [Pa]
  // Guard: a test stops when an overlap exceeds this fraction of the smaller radius (System::Settings).
  double max_overlap_fraction = 2.0;
  double disk_mass = 0.1;           // [kg] of the loading disk (its weight is not added to the load)
  double load_ramp_time = 0.05, load_hold_time = 0.15;  // [s]
  double shear_speed = 0.83e-3;     // [m/s] (10 x the lab rate)
  double shear_distance = 8e-3;     // [m]
  double record_interval = 0.01;    // [s]
  bool disk_moves_with_ring = true;
  // Extensions beyond the paper's model (docs/diagnosis.md), each off at 0. rolling_resistance and
  // wall_rolling_resistance act in the contacts from the fill on; the other three act on what the instruments record (load_train.hpp).
  struct Extensions {
    double machine_compliance = 0.0;  // [N/m] stiffness k of the shear load train (0 = rigid)
    double seating_offset = 0.0;      // [m] slack d0 before the ring engages
    double rolling_resistance = 0.0;  // [-] mu_r between particles (Ai et al. 2011 type A; contact/parts/rolling.hpp)
    double wall_rolling_resistance = 0.0;  // [-] mu_r between a particle and the rig's walls
    double box_friction = 0.0;        // [-] ring-on-ring friction: mu_b x the normal load once the ring moves
  } extensions;
};

// Throws std::invalid_argument naming the key, the value and the allowed range. The model's own
// contract, for configurations built in code (the calibration's probes, tests): signs and the
// cross-key rules of the rig. A configuration read from a file is first checked against each key's
// full range by the parameter table (io/parameters.hpp), which is the stricter, user-facing check.
// The time step of the loading and the shear.
inline double test_step(const ShearBoxConfig& c) { return c.test_dt > 0.0 ? c.test_dt : c.dt; }

// The fast protocol (docs/theory.md, the fast protocol; its equivalence gate in docs/benchmarks.md).
namespace fast_protocol {
constexpr double rayleigh_fraction = 0.125;  // test step <= this x the Rayleigh time of the smallest sphere
constexpr double bond_fraction = 0.125;      // and <= this x sqrt(m / k) of the stiffest bond mode
constexpr double speed_factor_max = 4.0;     // the shear at most this x protocol.shear_speed
constexpr double inertial_max = 2.5e-4;      // and no faster than inertial number 2.5e-4 (quasi-static)
}  // namespace fast_protocol
// Inertial number of the shear at a normal load, I = gamma_dot d sqrt(rho / sigma) (GDR MiDi 2004), with
// the shear band ten mean diameters thick, gamma_dot = v / (10 d): I = v sqrt(rho / sigma) / 10.
double inertial_number(const ShearBoxConfig& c, double shear_speed, double load);
// sqrt(m / k) of the stiffest bond mode (normal, shear, bending, twist) of the smallest sphere with the
// largest bond radius; infinity without bonds.
double bond_time(const ShearBoxConfig& c);
// The protocol a test at this load runs. "paper": c. "fast": a copy on profile "paper" with
// test_dt = 0.125 min(T_R, bond_time), the shear speed raised by f = min(4, 2.5e-4 / I) (never
// lowered) and the record interval divided by f, so that the records fall at the same displacements.
ShearBoxConfig test_protocol(const ShearBoxConfig& c, double load);
void validate(const ShearBoxConfig& c);

// The rings' cross-section, centred on the rig's axis (x = y = 0 before the shear).
struct BoxSection {
  bool round = true;
  double radius = 0.0;                // round
  double half_x = 0.0, half_y = 0.0;  // rectangular: half the sides
  double area() const { return round ? pi * radius * radius : (2.0 * half_x) * (2.0 * half_y); }
  double inradius() const { return round ? radius : std::min(half_x, half_y); }
  // Whether the point (dx, dy) from the axis lies at least margin inside the walls.
  bool contains(double dx, double dy, double margin = 0.0) const;
  std::string describe() const;  // e.g. "the rings of radius 0.032 m", "the box of 0.06 x 0.06 m"
};
BoxSection section(const ShearBoxConfig& c);

// Wall indices of the rig inside the System. A square or rectangular box's rings have four flat faces
// each: the face at -x holds the ring's index, its other three (+x, -y, +y) follow rig::count, the lower
// ring's first (parts_faces).
namespace rig {
enum Wall : int { base = 0, lower_ring, lower_rim, upper_ring, upper_rim, disk, count };
inline constexpr int extra_faces = 3;
}
// Calls f(index) for every wall of one part of the rig (a ring's faces, or any other part's one wall).
template <class F>
void each_wall_of(const System& s, rig::Wall part, F&& f) {
  f(static_cast<std::size_t>(part));
  if (s.walls.size() == rig::count || (part != rig::lower_ring && part != rig::upper_ring)) return;
  const std::size_t first = rig::count + (part == rig::lower_ring ? 0 : rig::extra_faces);
  for (std::size_t k = first; k < first + rig::extra_faces; ++k) f(k);
}
// The force the particles exert on one part of the rig (the sum over its walls).
Vec3 part_force(const System& s, rig::Wall part);

// frictionless_deposition tops the bed up with the missing solid until the rings hold the target porosity
// within this, in at most this many rounds (each settled like the first).
constexpr double preparation_top_up_tolerance = 0.002;
constexpr int preparation_max_top_ups = 4;

struct SampleReport {
  std::size_t particles = 0;
  double solid_volume_m3 = 0.0;
  double bed_height_m = 0.0;  // top of the highest sphere after settling
  double porosity = 0.0;      // 1 - V_solid / (section area x bed_height)
  double porosity_in_rings = 0.0;  // ring_region_porosity over both rings (the paper's Table 1 quantity)
  double porosity_lower_ring = 0.0;  // the same over the lower ring: the bed's own density, below its surface
  double settle_time_s = 0.0, damped_time_s = 0.0, final_max_speed = 0.0;
  // frictionless_deposition: time settled again after friction was restored (included in settle_time_s).
  double friction_restored_settle_s = 0.0;
  std::size_t top_ups = 0;  // frictionless_deposition: rounds of spheres added to fill the rings
  bool settled_by_gravity = false, settled = false;
  std::size_t bonds_formed = 0;
};

// Porosity of the rings' prism of cross-section area A, 0 <= z <= height: 1 - (solid inside it) / (A height),
// each sphere cut by the planes z = 0 and z = height counted by its part inside (spherical caps,
// V_cap(a) = pi a^2 (3 r - a) / 3). The spheres are taken to lie inside the section (the rings hold
// them; their small wall overlaps are not subtracted).
double ring_region_porosity(const Particles& p, double section_area, double height);

// The run stopped because it was asked to (e.g. SIGINT), at a consistent point and after its checkpoint.
struct Interrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Sample {
  System system;
  SampleReport report;
};

// Called every snapshot_interval seconds with the system and the time of the phase it is in.
using SnapshotFn = std::function<void(const System&, double)>;

// Fills, settles and (for bond_stage = after_settling) bonds a sample. Deterministic for a given seed.
// When *stop becomes true it throws Interrupted (a preparation is short and is redone on resume).
// snapshot (optional): called at the start and every snapshot_interval seconds of settling (the time
// since the fill was placed), and once for the finished sample.
Sample prepare_sample(const ShearBoxConfig& c, const std::atomic<bool>* stop = nullptr, const SnapshotFn& snapshot = {},
                      double snapshot_interval = 0.0);

// A packing brought from elsewhere (another code, an exported sample): sphere centres and radii.
struct Packing {
  std::vector<Vec3> x;
  std::vector<double> radius;
};
// The same preparation from a given packing instead of a fill: the spheres (with the configuration's
// material and contact-radius factor) are placed in the rig as given, settled with the test's friction
// to the same criterion (its contact law is this code's, not the one that made the packing), and
// bonded. Throws std::invalid_argument naming the first sphere (from 0) that lies outside the rings
// and sleeve (overlaps beyond protocol.max_overlap_fraction stop the settling, as in any run).
Sample prepare_sample_from(const ShearBoxConfig& c, const Packing& packing, const std::atomic<bool>* stop = nullptr);

struct ShearRecord {
  double time_s, shear_displacement_m, shear_force_N, fixed_part_force_N, normal_force_N, disk_height_m,
      dilation_m, kinetic_energy_J;
  double force_ring_N, force_rim_N, force_disk_N;  // the shear force split by moving wall
  double bond_shear_N;  // x force that intact bonds carry across the shear plane (upper on lower part)
  double max_overlap_ratio;  // largest sphere-sphere overlap / smaller radius
  std::size_t intact_bonds, contacts, wall_contacts, escaped;
};

struct ShearResult {
  double normal_load_N = 0.0;
  double bed_height_loaded_m = 0.0;  // disk height at the start of shear
  std::size_t bonds_at_shear_start = 0, bonds_crossing_plane = 0, bonds_formed_at_load = 0;
  double mean_normal_force_N = 0.0;  // over the shear phase
  std::size_t max_escaped = 0;
  double max_overlap_ratio = 0.0;  // over the shear phase
  std::vector<ShearRecord> records;
  std::vector<BondBreak> breaks;  // during the shear phase
};

struct Progress {
  const char* phase;
  double fraction;  // of the phase
  double steps_per_s;
  double eta_s;     // estimated time to the end of the phase
  double shear_force_N, normal_force_N;
};
using ProgressFn = std::function<void(const Progress&)>;

// A shear test in progress: everything needed to continue it bit for bit, so that a checkpoint of it
// and a resumed run give exactly the numbers of an uninterrupted one.
struct ShearTestState {
  enum class Phase : std::uint8_t { load, shear, done };
  System system;
  double normal_load_N = 0.0;
  double disk_vz = 0.0;  // vertical velocity of the loading disk (integrated with the load)
  Phase phase = Phase::load;
  std::uint64_t step = 0;  // next step of the phase
  double x0 = 0.0, z0 = 0.0, t_start = 0.0, normal_sum = 0.0;  // shear phase: start values and sums
  std::uint64_t breaks_before = 0;
  ShearResult result;  // records so far
};

struct ShearHooks {
  ProgressFn progress;
  SnapshotFn snapshot;              // during the shear, with the shear time (0 at its start)
  double snapshot_interval = 0.0;  // [s] of simulated time; 0 = no snapshots
  // Asked between steps (where the state is consistent); when it returns true, checkpoint(state) is called.
  std::function<bool()> checkpoint_due;
  std::function<void(const ShearTestState&)> checkpoint;
  // When it becomes true, the test writes a checkpoint and throws Interrupted.
  const std::atomic<bool>* stop = nullptr;
  // During the load phase (optional), every snapshot_interval from its start, with the time to the start
  // of the shear (negative), so that load and shear frames make one increasing series.
  SnapshotFn load_snapshot;
};

// A copy of the sample, ready to be loaded with normal_load_N and sheared.
ShearTestState start_shear_test(const Sample& sample, const ShearBoxConfig& c, double normal_load_N);
// Runs the test from wherever the state is to its end (phase done; the result is in state.result).
void continue_shear_test(ShearTestState& state, const ShearBoxConfig& c, const ShearHooks& hooks = {});

// Loads a copy of the sample with normal_load_N and shears it (start + continue, no checkpoints).
ShearResult run_shear_test(const Sample& sample, const ShearBoxConfig& c, double normal_load_N,
                           const ProgressFn& progress = {}, const SnapshotFn& snapshot = {},
                           double snapshot_interval = 0.0);

}  // namespace dem

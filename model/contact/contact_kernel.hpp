#pragma once
// The contact passes of the Hertz-Mindlin laws (hertz_mindlin.hpp), sphere-sphere and sphere-wall, on
// SIMD batches of contacts, one kernel per instruction set (xsimd). Every kernel performs, lane by lane,
// exactly the IEEE operations of the scalar passes (integrate/contact_pass.hpp: the contact state, then
// the composed law's parts, then the torques) in the same order, so all of them give the same bits as
// the scalar law; the verification test "every contact kernel gives the scalar law's bits" holds them
// to it (docs/benchmarks.md, SIMD contact kernels). Other laws use the scalar passes.
#include <cstddef>
#include <cstdint>
#include <span>

#include "contact/law_options.hpp"
#include "materials/materials.hpp"

namespace dem {

// Raw views of the pair list, the particles, the pair tables and the pass's output (a Vec3 and a
// ContactHistory are three doubles), so that the kernels, compiled with their own instruction-set
// flags, share no inline code with the rest.
struct PairArrays {
  const std::uint32_t* pair;  // i, j of pair k at 2k, 2k + 1
  const double *x, *v, *w;    // particles: position, half-step velocity and spin
  const double *v_pred, *w_pred;  // predicted end-of-step velocity and spin (ContactState)
  const double *radius, *inv_mass;
  const int* material;
  const PairParams* params;  // params[a * materials + b] for materials a, b
  std::size_t materials;
  double* history;         // ContactHistory::tangential of pair k at 3k (advanced in place)
  std::uint8_t* touching;  // 1 while the pair touches
  // Force on i, torque on i and on j of pair k at 3 (k - out_begin): written for the pairs that touch,
  // zeroed for a contact that has just ended; the slot of a pair long apart is not written. out_begin
  // lets a pass over one block of pairs write into a scratch of that block's size.
  double *f, *t_i, *t_j;
  double dt;
  TensileDamping tensile;
  std::size_t out_begin = 0;
};

// Raw views of one step's sphere-wall touches (the system finds them: walls/walls.hpp, touch), the
// particles, the wall pair table and the pass's output. Touch t is kept at two places: slot[t] =
// particle * walls + wall (the contact's history and force, kept between steps) and entry[t] (this
// step's geometry and torque, in a compact scratch list).
struct WallTouchArrays {
  const std::uint32_t *slot, *entry;
  std::size_t walls;
  const double *overlap, *normal;  // per entry: the touch's overlap and unit normal towards the wall
  const double *v, *w, *v_pred, *w_pred, *radius, *mass;  // particles
  const int* material;
  const double* wall_velocity;  // per wall
  const int* wall_material;
  const PairParams* params;  // wall_pair(a, b) at a * materials + b: particle material a, wall material b
  std::size_t materials;
  double* history;  // per slot: ContactHistory::tangential (advanced in place)
  double* f;        // per slot: force on the particle
  double* t;        // per entry: torque on the particle
  double dt;
  TensileDamping tensile;
};

struct ContactKernel {
  const char* name;   // "sse2", "avx2" or "avx512"
  std::size_t lanes;  // contacts per batch
  // One step of the pairs [begin, end): pairs apart are cleared, touching ones evaluated.
  void (*run)(const PairArrays&, std::size_t begin, std::size_t end);
  // One step of the sphere-wall touches [begin, end).
  void (*walls)(const WallTouchArrays&, std::size_t begin, std::size_t end);
};

// The kernels of one law that this build has and this processor runs, narrowest first (sse2 always).
std::span<const ContactKernel> contact_kernels(TangentialSpring spring);
// The widest of them: the one the sphere-sphere pass uses.
const ContactKernel& default_contact_kernel(TangentialSpring spring);

}  // namespace dem

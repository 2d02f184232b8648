#pragma once
// The contact-law concept. A law is a value type with a name, options, and
//   ContactForce evaluate(const PairParams&, const ContactState&, ContactHistory&) const
//   double stored_energy(const PairParams&, const ContactState&, const ContactHistory&) const
// It sees only the kinematics of one contact (computed once per pair by the caller) and its own
// history, so the same law serves sphere-sphere and sphere-wall contacts and can be checked in
// isolation. The laws of this project are composed of parts (composed_law.hpp); adding one: compose
// it (or write the type), add it to `AllLaws` in registry.hpp (docs/add-a-contact-law.md).
#include <concepts>
#include <cstddef>
#include <utility>
#include <string_view>

#include "contact/law_options.hpp"
#include "core/vec.hpp"
#include "materials/materials.hpp"

namespace dem {

// Kinematics of one contact, body i against body j (or a wall).
// n points from i to j; vrel is the velocity of i's contact point relative to j's (spins included),
// so vn = vrel.n > 0 while the bodies approach.
// Two velocities, because velocity Verlet evaluates forces between two half kicks:
//  - vrel from the half-step velocities: the tangential displacement grows by vt dt with it, which is
//    then exactly the central difference of the contact-point motion;
//  - vrel_damping from the predicted end-of-step velocities v + dt/2 a(t): the damping forces use it,
//    so that they are not half a step late (with the half-step velocity the damped impact is first
//    order in dt; Chung & Ooi test 3 then needs ~250 steps per contact instead of 80 for 2e-3).
struct ContactState {
  double overlap = 0.0;  // delta_n = R_i + R_j - |x_j - x_i| (> 0 in contact)
  Vec3 n = Vec3::UnitZ();
  Vec3 vrel = Vec3::Zero();
  Vec3 vrel_damping = Vec3::Zero();
  Vec3 wrel_damping = Vec3::Zero();  // spin of i minus spin of j (a wall's spin is 0), predicted end-of-step
  double Rstar = 0.0;  // effective radius
  double mstar = 0.0;  // effective mass
  double dt = 0.0;
};

// Per-contact memory carried from step to step (and across neighbour-list rebuilds).
// Its meaning is the law's: a tangential displacement or a tangential force. A law's parts declare how
// many doubles they keep (composed_law.hpp checks they fit); a part that needs more grows this struct,
// the state codec (model/io/state_codec.cpp) and the plug-in ABI (law_abi.h) with it.
struct ContactHistory {
  Vec3 tangential = Vec3::Zero();
  static constexpr std::size_t capacity_doubles = 3;
};

// Result on body i (body j receives the opposite). normal: scalar along -n, positive = repulsive.
// rolling: a moment on i besides the tangential force's (rolling resistance; j receives -rolling).
struct ContactForce {
  double normal = 0.0;
  Vec3 tangential = Vec3::Zero();
  Vec3 rolling = Vec3::Zero();
  Vec3 on_i(const Vec3& n) const { return tangential - normal * n; }
};

template <class L>
concept ContactLaw = requires(const L law, const PairParams& p, const ContactState& s, ContactHistory& h) {
  { L::name } -> std::convertible_to<std::string_view>;
  { L::description } -> std::convertible_to<std::string_view>;
  { law.evaluate(p, s, h) } -> std::same_as<ContactForce>;
  { law.stored_energy(p, s, std::as_const(h)) } -> std::convertible_to<double>;
  { law.tensile } -> std::convertible_to<TensileDamping>;
  { L::spring } -> std::convertible_to<TangentialSpring>;
};

}  // namespace dem

#pragma once
// Rolling parts: the moment a contact puts on body i against the relative rolling of the two bodies
// (body j receives the opposite).
//   NoRolling: none.
//   ConstantTorqueRolling: Ai et al. (2011) type A, the model of EDEM: M_i = -mu_r R* Fn w_r / |w_r|,
//     w_r the relative spin w_i - w_j (predicted end-of-step, as the damping) without its twisting part
//     along n, Fn the total normal force; acts only while Fn > 0. mu_r is the pair's (PairParams),
//     0 = off, so a law with this part reproduces the paper's model at mu_r = 0.
#include <cmath>

#include "contact/contact_law.hpp"
#include "contact/parts/part.hpp"

namespace dem {

struct NoRolling {
  static constexpr std::string_view name = "none";
  static constexpr std::array<PartParameter, 0> parameters{};
  static constexpr std::size_t history_doubles = 0;
  static Vec3 moment(const PairParams&, const ContactState&, double) { return Vec3::Zero(); }
};

struct ConstantTorqueRolling {
  static constexpr std::string_view name = "constant_torque";
  static constexpr std::array parameters{
      PartParameter{"extensions.rolling_resistance", "-", 0.0, 1.0, "mu_r between particles"},
      PartParameter{"extensions.wall_rolling_resistance", "-", 0.0, 1.0, "mu_r between a particle and a wall"}};
  static constexpr std::size_t history_doubles = 0;
  [[gnu::always_inline]] static Vec3 moment(const PairParams& p, const ContactState& s, double fn) {
    if (!(p.mu_r > 0.0 && fn > 0.0)) return Vec3::Zero();
    const Vec3 roll = s.wrel_damping - s.wrel_damping.dot(s.n) * s.n;
    const double speed = roll.norm();
    if (!(speed > 0.0)) return Vec3::Zero();
    return (-p.mu_r * s.Rstar * fn / speed) * roll;
  }
};

}  // namespace dem

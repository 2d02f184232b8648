#pragma once
// A contact law composed at compile time of four parts, after the sub-models of LAMMPS's GRANULAR
// package (normal, damping, tangential, rolling), with no call through a pointer per contact:
//   normal part:     Terms terms(PairParams, ContactState); double energy(PairParams, ContactState)
//   damping part:    Terms terms(PairParams, ContactState, normal Terms, TensileDamping)
//                    -> the total normal force and the tangential damping coefficient
//   tangential part: Vec3 force(PairParams, ContactState, normal Terms, damping Terms, history);
//                    double energy(PairParams, normal Terms, history); TangentialSpring spring
//   rolling part:    Vec3 moment(PairParams, ContactState, total normal force)
// Each part also declares `name`, `parameters` (configuration keys, units, ranges: parts/part.hpp) and
// `history_doubles`. A law is a named composition (hertz_mindlin.hpp); the parts are in parts/.
#include <array>
#include <string_view>

#include "contact/contact_law.hpp"

namespace dem {

template <class Normal, class Damping, class Tangential, class Rolling>
struct ComposedLaw {
  using normal_part = Normal;
  using damping_part = Damping;
  using tangential_part = Tangential;
  using rolling_part = Rolling;
  static constexpr TangentialSpring spring = Tangential::spring;
  static constexpr std::size_t history_doubles =
      Normal::history_doubles + Damping::history_doubles + Tangential::history_doubles + Rolling::history_doubles;
  static_assert(history_doubles <= ContactHistory::capacity_doubles,
                "the parts keep more history than ContactHistory holds (see contact_law.hpp)");
  TensileDamping tensile = TensileDamping::keep;

  [[gnu::always_inline]] ContactForce evaluate(const PairParams& p, const ContactState& s, ContactHistory& h) const {
    const typename Normal::Terms n = Normal::terms(p, s);
    const typename Damping::Terms d = Damping::terms(p, s, n, tensile);
    ContactForce out;
    out.normal = d.fn;
    out.tangential = Tangential::force(p, s, n, d, h);
    out.rolling = Rolling::moment(p, s, d.fn);
    return out;
  }
  // Elastic energy held by the contact: the normal part's and the tangential spring's [J].
  double stored_energy(const PairParams& p, const ContactState& s, const ContactHistory& h) const {
    if (!(s.overlap > 0.0)) return 0.0;
    return Normal::energy(p, s) + Tangential::energy(p, Normal::terms(p, s), h);
  }
};

}  // namespace dem

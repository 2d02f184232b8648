#pragma once
// A contact law loaded from a plug-in through the C ABI of law_abi.h. It is one more alternative of the
// simulation's law variant, so System dispatches to it once per force pass as to any law; each contact
// then costs one call through the plug-in's function pointer (the price of a law compiled elsewhere).
// Loading the library is done outside model/ (verification/plugins/plugin_loader.hpp).
#include <string_view>

#include "contact/contact_law.hpp"
#include "contact/law_abi.h"

namespace dem {

struct PluginLaw {
  const shearbox_law* api = nullptr;  // owned by the plug-in, valid until the process ends
  TensileDamping tensile = TensileDamping::keep;

  std::string_view name() const { return api->name; }
  TangentialSpring spring() const {
    return api->tangential_spring == SHEARBOX_INCREMENTAL_FORCE ? TangentialSpring::incremental_force
                                                                : TangentialSpring::total_displacement;
  }
  ContactForce evaluate(const PairParams& p, const ContactState& s, ContactHistory& h) const {
    const shearbox_pair_params pp = params(p);
    const shearbox_contact_state cs = state(s);
    shearbox_history hh{{h.tangential.x(), h.tangential.y(), h.tangential.z()}};
    shearbox_force f{0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    api->evaluate(&pp, &cs, &hh, tensile == TensileDamping::clip ? 1 : 0, &f);
    h.tangential = Vec3(hh.tangential[0], hh.tangential[1], hh.tangential[2]);
    ContactForce out;
    out.normal = f.normal;
    out.tangential = Vec3(f.tangential[0], f.tangential[1], f.tangential[2]);
    out.rolling = Vec3(f.rolling[0], f.rolling[1], f.rolling[2]);
    return out;
  }
  double stored_energy(const PairParams& p, const ContactState& s, const ContactHistory& h) const {
    const shearbox_pair_params pp = params(p);
    const shearbox_contact_state cs = state(s);
    const shearbox_history hh{{h.tangential.x(), h.tangential.y(), h.tangential.z()}};
    return api->stored_energy(&pp, &cs, &hh);
  }

 private:
  static shearbox_pair_params params(const PairParams& p) { return {p.Estar, p.Gstar, p.beta, p.mu, p.restitution, p.mu_r}; }
  static shearbox_contact_state state(const ContactState& s) {
    return {s.overlap,
            {s.n.x(), s.n.y(), s.n.z()},
            {s.vrel.x(), s.vrel.y(), s.vrel.z()},
            {s.vrel_damping.x(), s.vrel_damping.y(), s.vrel_damping.z()},
            {s.wrel_damping.x(), s.wrel_damping.y(), s.wrel_damping.z()},
            s.Rstar,
            s.mstar,
            s.dt};
  }
};

}  // namespace dem

#pragma once
// A two-body impact (sphere-sphere, or sphere on a rigid plane through the origin with normal +z),
// run through the full System (neighbour list, law, walls, integrator), and the quantities of the
// Chung & Ooi (2011) benchmarks measured from it.
#include <string>

#include "contact/contact_law.hpp"
#include "core/vec.hpp"

namespace dem {

struct ImpactBody {
  double radius = 0.01, density = 2800.0, young_modulus = 4.8e10, poisson_ratio = 0.2;
  Vec3 position = Vec3::Zero(), velocity = Vec3::Zero(), spin = Vec3::Zero();
};

struct ImpactSetup {
  bool wall = false;  // false: body1 against body2; true: body1 against the plane z = 0
  ImpactBody body1, body2;
  double restitution = 1.0, friction = 0.0;
  std::string law = "hertz_mindlin";
  TensileDamping tensile = TensileDamping::keep;
  double dt = 0.0;                    // 0: contact time / steps_per_contact
  double steps_per_contact = 200.0;   // used when dt = 0
  bool allow_large_dt = false;        // permit dt > 0.2 T_R
};

struct ImpactResult {
  double contact_duration_s = 0.0, max_overlap_m = 0.0, max_normal_force_N = 0.0;
  double restitution_normal = 0.0;
  double restitution_tangential = 0.0;  // NaN when there is no tangential centre velocity
  double restitution_contact_tangential = 0.0;  // beta = -v_ct'/v_ct at the contact point (Chung & Ooi); NaN if v_ct = 0
  Vec3 rebound_spin = Vec3::Zero();       // body 1's spin after the impact
  Vec3 body2_rebound_spin = Vec3::Zero(); // body 2's spin after (zero for a wall)
  Vec3 rebound_velocity = Vec3::Zero();   // body 1's velocity relative to body 2 (or the wall) after
  double rebound_angle_deg = 0.0;  // contact-point rebound angle from the normal, > 0 along the incident tangent
  double incidence_angle_deg = 0.0;
  double steps_per_contact = 0.0, dt = 0.0, rayleigh_time_s = 0.0;
  double hertz_max_overlap_m = 0.0, hertz_max_force_N = 0.0, hertz_duration_s = 0.0;  // closed forms
  double energy_before_J = 0.0, energy_after_J = 0.0;
  bool separated = false;
};

// Throws std::invalid_argument with a message naming the offending key for invalid inputs.
void validate(const ImpactSetup& s);
ImpactResult run_impact(const ImpactSetup& s);

}  // namespace dem

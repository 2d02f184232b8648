#pragma once
// A two-body impact (sphere-sphere, or sphere on a rigid plane through the origin with normal +z),
// run through the full System (neighbour list, law, walls, integrator), and the quantities of the
// Chung & Ooi (2011) benchmarks measured from it.
#include <cstdint>
#include <string>

#include "contact/registry.hpp"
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
// The same with the law given as an object (a plug-in's, say) instead of by the name in s.law;
// s.tensile still sets its tensile-damping option.
ImpactResult run_impact(const ImpactSetup& s, const AnyLaw& law);

// The plan of an impact without running it: dt, the Rayleigh time and the Hertz closed forms filled in
// (the fields run_impact fills before its first step). Throws as run_impact does.
ImpactResult plan_impact(const ImpactSetup& s);

// One observation of the bodies, taken once per time step: what the Chung & Ooi quantities are measured
// from. Body 2's fields are unused for a wall.
struct ImpactFrame {
  double time = 0.0;
  Vec3 x1 = Vec3::Zero(), v1 = Vec3::Zero(), w1 = Vec3::Zero();
  Vec3 x2 = Vec3::Zero(), v2 = Vec3::Zero(), w2 = Vec3::Zero();
  Vec3 force1 = Vec3::Zero();  // the contact force on body 1
};
struct ImpactInertia {
  double mass1 = 0.0, inv_inertia1 = 0.0, mass2 = 0.0, inv_inertia2 = 0.0;
};
// Mass and inverse moment of inertia of a body as Particles::add computes them.
ImpactInertia impact_inertia(const ImpactSetup& s);

// The measurement of an impact from its frames, so that a trajectory computed elsewhere (a peer code,
// verification/peers) is measured exactly as run_impact measures this code's.
class ImpactMeter {
 public:
  // `plan` from plan_impact; `start` the frame before the first step.
  ImpactMeter(const ImpactSetup& s, const ImpactResult& plan, const ImpactInertia& inertia, const ImpactFrame& start);
  // The frame one step after the previous one; true once the bodies have separated (this frame is then
  // the rebound state).
  bool add(const ImpactFrame& f);
  // Steps within which the bodies must separate: the flight to contact plus 50 Hertz contact times.
  std::uint64_t step_limit() const { return step_limit_; }
  // Throws std::runtime_error if the bodies have not separated.
  ImpactResult result() const;

 private:
  double overlap(const ImpactFrame& f) const;
  Vec3 tangential(const Vec3& v) const { return v - n0_ * v.dot(n0_); }
  Vec3 contact_point_velocity(const ImpactFrame& f) const;
  double kinetic_energy(const ImpactFrame& f) const;
  const ImpactSetup& s_;
  ImpactInertia inertia_;
  ImpactResult r_;
  Vec3 n0_, v_before_, vt_before_, vct_before_, t_hat_ = Vec3::Zero();
  double vn0_ = 0.0, t_start_ = 0.0, d_prev_ = 0.0, t_prev_ = 0.0;
  bool started_ = false;
  std::uint64_t step_limit_ = 0;
};

}  // namespace dem

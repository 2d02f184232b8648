#include "experiments/impact.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "contact/hertz_closed_form.hpp"
#include "integrate/system.hpp"

namespace dem {

namespace {
std::string bad(const std::string& key, double value, const std::string& allowed) {
  std::ostringstream o;
  o << key << " = " << value << " is not allowed: " << allowed;
  return o.str();
}

void check_body(const ImpactBody& b, const std::string& prefix) {
  if (!(b.radius > 0.0)) throw std::invalid_argument(bad(prefix + ".radius", b.radius, "must be > 0 [m]"));
  if (!(b.density > 0.0)) throw std::invalid_argument(bad(prefix + ".density", b.density, "must be > 0 [kg/m^3]"));
  if (!(b.young_modulus > 0.0))
    throw std::invalid_argument(bad(prefix + ".young_modulus", b.young_modulus, "must be > 0 [Pa]"));
  if (!(b.poisson_ratio > -1.0 && b.poisson_ratio < 0.5))
    throw std::invalid_argument(bad(prefix + ".poisson_ratio", b.poisson_ratio, "must be in (-1, 0.5)"));
  for (const auto* v : {&b.position, &b.velocity, &b.spin})
    if (!v->allFinite()) throw std::invalid_argument(prefix + ": position, velocity and spin must be finite");
}

Material material_of(const ImpactBody& b, const char* name) {
  Material m;
  m.name = name;
  m.young_modulus = b.young_modulus;
  m.poisson_ratio = b.poisson_ratio;
  m.density = b.density;
  return m;
}

// Every check of validate() but the law's name.
void validate_motion(const ImpactSetup& s) {
  check_body(s.body1, "impact.body1");
  if (!s.wall) check_body(s.body2, "impact.body2");
  if (!(s.restitution > 0.0 && s.restitution <= 1.0))
    throw std::invalid_argument(bad("impact.contact.restitution", s.restitution, "must be in (0, 1]"));
  if (!(s.friction >= 0.0)) throw std::invalid_argument(bad("impact.contact.friction", s.friction, "must be >= 0"));
  if (!(s.dt >= 0.0)) throw std::invalid_argument(bad("impact.dt", s.dt, "must be > 0 [s] (or absent for automatic)"));
  if (!(s.steps_per_contact >= 10.0))
    throw std::invalid_argument(bad("impact.steps_per_contact", s.steps_per_contact, "must be >= 10"));
  if (s.wall) {
    if (!(s.body1.position.z() > s.body1.radius))
      throw std::invalid_argument(bad("impact.body1.position[2]", s.body1.position.z(),
                                      "must be > impact.body1.radius: the wall is the plane z = 0 and the sphere "
                                      "starts above it, not touching it"));
  } else {
    const double d = (s.body2.position - s.body1.position).norm();
    if (!(d > s.body1.radius + s.body2.radius)) {
      std::ostringstream o;
      o << "impact.body1.position and impact.body2.position are " << d << " m apart, not more than the sum of the radii "
        << s.body1.radius + s.body2.radius << " m: the bodies must start apart (an overlap at the start has no "
        << "incident state to measure the impact from)";
      throw std::invalid_argument(o.str());
    }
  }
}
}  // namespace

void validate(const ImpactSetup& s) {
  validate_motion(s);
  if (!make_law(s.law)) {
    std::string names;
    for (const auto& n : law_names()) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument("impact.contact.law = \"" + s.law + "\" is not a registered law; allowed: " + names);
  }
}

namespace {
// The two bodies (or the body and the plane z = 0) as a System, not yet initialised.
void build(System& sys, const ImpactSetup& s, const AnyLaw& law) {
  sys.law = with_tensile(law, s.tensile);
  sys.keep_pair_loads = true;  // the meter reads the pair's force (frame)
  const int m1 = sys.materials.add(material_of(s.body1, "body1"));
  const int m2 = s.wall ? m1 : sys.materials.add(material_of(s.body2, "body2"));
  sys.materials.set_pair_material(m1, m2, {s.restitution, s.friction});
  sys.particles.add(s.body1.position, s.body1.radius, s.body1.density, m1, s.body1.velocity, s.body1.spin);
  if (s.wall) {
    sys.walls.push_back(make_plane("plane", Vec3::Zero(), Vec3::UnitZ(), m1));
  } else {
    sys.particles.add(s.body2.position, s.body2.radius, s.body2.density, m2, s.body2.velocity, s.body2.spin);
  }
  sys.materials.finalise();
}

ImpactResult plan(const System& sys, const ImpactSetup& s) {
  const Particles& p = sys.particles;
  const Vec3 n0 = s.wall ? Vec3(-Vec3::UnitZ()) : Vec3((s.body2.position - s.body1.position).normalized());
  const Vec3 v_before = s.wall ? s.body1.velocity : Vec3(s.body1.velocity - s.body2.velocity);
  const double vn0 = v_before.dot(n0);
  const PairParams& pp = s.wall ? sys.materials.wall_pair(0, 0) : sys.materials.pair(0, 1);
  const double Rstar = s.wall ? s.body1.radius : 1.0 / (1.0 / s.body1.radius + 1.0 / s.body2.radius);
  const double m1mass = p.mass[0];
  const double mstar = s.wall ? m1mass : 1.0 / (1.0 / m1mass + 1.0 / p.mass[1]);

  ImpactResult r;
  r.rayleigh_time_s = rayleigh_time_step(sys);
  if (vn0 > 0.0) {
    r.hertz_max_overlap_m = hertz::impact_max_overlap(pp.Estar, Rstar, mstar, vn0);
    r.hertz_max_force_N = hertz::impact_max_force(pp.Estar, Rstar, mstar, vn0);
    r.hertz_duration_s = hertz::impact_duration(pp.Estar, Rstar, mstar, vn0);
  } else {
    throw std::invalid_argument("impact: the bodies do not approach each other (normal relative speed " +
                                std::to_string(vn0) + " m/s must be > 0)");
  }
  // Automatic dt: the contact time over steps_per_contact, never above 0.2 T_R (EDEM's advice).
  r.dt = s.dt > 0.0 ? s.dt : std::min(r.hertz_duration_s / s.steps_per_contact, 0.2 * r.rayleigh_time_s);
  if (r.dt > 0.2 * r.rayleigh_time_s && !s.allow_large_dt) {
    std::ostringstream o;
    o << "impact.dt = " << r.dt << " s is above 0.2 x the Rayleigh time (" << 0.2 * r.rayleigh_time_s
      << " s); lower it or set impact.allow_large_dt = true";
    throw std::invalid_argument(o.str());
  }
  return r;
}

ImpactFrame frame_of(const System& sys, bool wall) {
  const Particles& p = sys.particles;
  ImpactFrame f;
  f.time = sys.time;
  f.x1 = p.x[0];
  f.v1 = p.v[0];
  f.w1 = p.w[0];
  if (!wall) {
    f.x2 = p.x[1];
    f.v2 = p.v[1];
    f.w2 = p.w[1];
  }
  // Before the bodies come within the neighbour skin there is no pair (and no force).
  if (wall) f.force1 = sys.wall_force_on(0, 0);
  else if (!sys.neighbour_pairs().empty()) f.force1 = sys.pair_force(0);
  return f;
}
}  // namespace

ImpactResult plan_impact(const ImpactSetup& s) {
  validate(s);
  System sys;
  build(sys, s, *make_law(s.law));
  return plan(sys, s);
}

ImpactInertia impact_inertia(const ImpactSetup& s) {
  Particles p;
  p.add(s.body1.position, s.body1.radius, s.body1.density, 0);
  if (!s.wall) p.add(s.body2.position, s.body2.radius, s.body2.density, 0);
  return {p.mass[0], p.inv_inertia[0], s.wall ? 0.0 : p.mass[1], s.wall ? 0.0 : p.inv_inertia[1]};
}

ImpactMeter::ImpactMeter(const ImpactSetup& s, const ImpactResult& plan, const ImpactInertia& inertia,
                         const ImpactFrame& start)
    : s_(s), inertia_(inertia), r_(plan) {
  // Normal direction from body 1 to the target, and the incident relative motion.
  n0_ = s.wall ? Vec3(-Vec3::UnitZ()) : Vec3((s.body2.position - s.body1.position).normalized());
  v_before_ = s.wall ? start.v1 : Vec3(start.v1 - start.v2);
  vn0_ = v_before_.dot(n0_);
  vct_before_ = tangential(contact_point_velocity(start));
  vt_before_ = tangential(v_before_);
  if (vct_before_.norm() > 0.0) t_hat_ = vct_before_.normalized();
  else if (vt_before_.norm() > 0.0) t_hat_ = vt_before_.normalized();
  r_.incidence_angle_deg = std::atan2(vt_before_.norm(), vn0_) * 180.0 / pi;
  r_.energy_before_J = kinetic_energy(start);
  d_prev_ = overlap(start);
  t_prev_ = start.time;
  const double gap = std::max(0.0, -d_prev_);
  step_limit_ = static_cast<std::uint64_t>((gap / vn0_ + 50.0 * r_.hertz_duration_s) / r_.dt) + 1000;
}

double ImpactMeter::overlap(const ImpactFrame& f) const {
  return s_.wall ? s_.body1.radius - f.x1.z() : s_.body1.radius + s_.body2.radius - (f.x2 - f.x1).norm();
}

Vec3 ImpactMeter::contact_point_velocity(const ImpactFrame& f) const {  // of body 1 relative to body 2 / wall, lever arms = radii
  Vec3 v = f.v1 + f.w1.cross(s_.body1.radius * n0_);
  if (!s_.wall) v -= f.v2 + f.w2.cross(-s_.body2.radius * n0_);
  return v;
}

double ImpactMeter::kinetic_energy(const ImpactFrame& f) const {  // in System::kinetic_energy's order
  double e = 0.0;
  e += 0.5 * inertia_.mass1 * f.v1.squaredNorm() + 0.5 / inertia_.inv_inertia1 * f.w1.squaredNorm();
  if (!s_.wall) e += 0.5 * inertia_.mass2 * f.v2.squaredNorm() + 0.5 / inertia_.inv_inertia2 * f.w2.squaredNorm();
  return e;
}

// Contact start and end are located by linear interpolation of the overlap between frames.
bool ImpactMeter::add(const ImpactFrame& f) {
  if (r_.separated) return true;
  const double d = overlap(f);
  if (d > 0.0) {
    if (!started_) {
      started_ = true;
      t_start_ = t_prev_ + (f.time - t_prev_) * (-d_prev_) / (d - d_prev_);
    }
    r_.max_overlap_m = std::max(r_.max_overlap_m, d);
    r_.max_normal_force_N = std::max(r_.max_normal_force_N, -f.force1.dot(n0_));
  } else if (started_) {
    const double t_end = t_prev_ + (f.time - t_prev_) * d_prev_ / (d_prev_ - d);
    r_.separated = true;
    r_.contact_duration_s = t_end - t_start_;
    r_.steps_per_contact = r_.contact_duration_s / r_.dt;
    const Vec3 v_after = s_.wall ? f.v1 : Vec3(f.v1 - f.v2);
    r_.rebound_velocity = v_after;
    r_.restitution_normal = -v_after.dot(n0_) / vn0_;
    const double vtb = vt_before_.norm();
    r_.restitution_tangential = vtb > 0.0 ? tangential(v_after).dot(vt_before_ / vtb) / vtb
                                          : std::numeric_limits<double>::quiet_NaN();
    const Vec3 vct_after = tangential(contact_point_velocity(f));
    const double vctb = vct_before_.norm();
    r_.restitution_contact_tangential =
        vctb > 0.0 ? -vct_after.dot(t_hat_) / vctb : std::numeric_limits<double>::quiet_NaN();
    r_.rebound_angle_deg = std::atan2(vct_after.dot(t_hat_), -v_after.dot(n0_)) * 180.0 / pi;
    r_.rebound_spin = f.w1;
    r_.body2_rebound_spin = s_.wall ? Vec3::Zero() : f.w2;
    r_.energy_after_J = kinetic_energy(f);
    return true;
  }
  d_prev_ = d;
  t_prev_ = f.time;
  return false;
}

ImpactResult ImpactMeter::result() const {
  if (!r_.separated) throw std::runtime_error("impact: the bodies did not separate within the step limit");
  return r_;
}

ImpactResult run_impact(const ImpactSetup& s) {
  validate(s);
  return run_impact(s, *make_law(s.law));
}

ImpactResult run_impact(const ImpactSetup& s, const AnyLaw& law) {
  validate_motion(s);
  System sys;
  build(sys, s, law);
  ImpactResult r = plan(sys, s);
  sys.settings.dt = r.dt;
  sys.settings.skin = 0.5 * std::min(s.body1.radius, s.wall ? s.body1.radius : s.body2.radius);
  const ImpactInertia inertia{sys.particles.mass[0], sys.particles.inv_inertia[0],
                              s.wall ? 0.0 : sys.particles.mass[1], s.wall ? 0.0 : sys.particles.inv_inertia[1]};
  sys.initialise();
  ImpactMeter meter(s, r, inertia, frame_of(sys, s.wall));
  // Free flight to contact, then the contact, then until the bodies separate.
  for (std::uint64_t k = 0; k < meter.step_limit(); ++k) {
    sys.step();
    if (meter.add(frame_of(sys, s.wall))) break;
  }
  return meter.result();
}

}  // namespace dem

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
}  // namespace

void validate(const ImpactSetup& s) {
  check_body(s.body1, "impact.body1");
  if (!s.wall) check_body(s.body2, "impact.body2");
  if (!(s.restitution > 0.0 && s.restitution <= 1.0))
    throw std::invalid_argument(bad("impact.contact.restitution", s.restitution, "must be in (0, 1]"));
  if (!(s.friction >= 0.0)) throw std::invalid_argument(bad("impact.contact.friction", s.friction, "must be >= 0"));
  if (!(s.dt >= 0.0)) throw std::invalid_argument(bad("impact.dt", s.dt, "must be > 0 [s] (or absent for automatic)"));
  if (!(s.steps_per_contact >= 10.0))
    throw std::invalid_argument(bad("impact.steps_per_contact", s.steps_per_contact, "must be >= 10"));
  if (!make_law(s.law)) {
    std::string names;
    for (const auto& n : law_names()) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument("impact.contact.law = \"" + s.law + "\" is not a registered law; allowed: " + names);
  }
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

ImpactResult run_impact(const ImpactSetup& s) {
  validate(s);
  System sys;
  sys.law = *make_law(s.law, s.tensile);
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

  // Normal direction from body 1 to the target, and the incident relative motion.
  const Particles& p = sys.particles;
  const Vec3 n0 = s.wall ? Vec3(-Vec3::UnitZ()) : Vec3((s.body2.position - s.body1.position).normalized());
  const Vec3 v_before = s.wall ? s.body1.velocity : Vec3(s.body1.velocity - s.body2.velocity);
  const double vn0 = v_before.dot(n0);
  const PairParams& pp = s.wall ? sys.materials.wall_pair(m1, m1) : sys.materials.pair(m1, m2);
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
  sys.settings.dt = r.dt;
  sys.settings.skin = 0.5 * std::min(s.body1.radius, s.wall ? s.body1.radius : s.body2.radius);

  auto rel_velocity = [&] { return s.wall ? p.v[0] : Vec3(p.v[0] - p.v[1]); };
  auto overlap = [&] {
    return s.wall ? p.radius[0] - p.x[0].z() : p.radius[0] + p.radius[1] - (p.x[1] - p.x[0]).norm();
  };
  auto contact_point_velocity = [&] {  // of body 1 relative to body 2 / wall, lever arms = radii
    Vec3 v = p.v[0] + p.w[0].cross(p.radius[0] * n0);
    if (!s.wall) v -= p.v[1] + p.w[1].cross(-p.radius[1] * n0);
    return v;
  };
  auto tangential = [&](const Vec3& v) { return Vec3(v - n0 * v.dot(n0)); };

  const Vec3 vct_before = tangential(contact_point_velocity());
  const Vec3 vt_before = tangential(v_before);
  Vec3 t_hat = Vec3::Zero();
  if (vct_before.norm() > 0.0) t_hat = vct_before.normalized();
  else if (vt_before.norm() > 0.0) t_hat = vt_before.normalized();
  r.incidence_angle_deg = std::atan2(vt_before.norm(), vn0) * 180.0 / pi;
  r.energy_before_J = sys.kinetic_energy();

  // Free flight to contact, then the contact, then until the bodies separate.
  sys.initialise();
  const double gap = std::max(0.0, -overlap());
  const std::uint64_t max_steps = static_cast<std::uint64_t>((gap / vn0 + 50.0 * r.hertz_duration_s) / r.dt) + 1000;
  // Contact start and end are located by linear interpolation of the overlap between steps.
  bool started = false;
  double t_start = 0.0, t_end = 0.0, d_prev = overlap(), t_prev = sys.time;
  for (std::uint64_t k = 0; k < max_steps; ++k) {
    sys.step();
    const double d = overlap();
    if (d > 0.0) {
      if (!started) {
        started = true;
        t_start = t_prev + (sys.time - t_prev) * (-d_prev) / (d - d_prev);
      }
      r.max_overlap_m = std::max(r.max_overlap_m, d);
      const Vec3 f1 = s.wall ? sys.wall_force_on(0, 0) : sys.pair_force(0);
      r.max_normal_force_N = std::max(r.max_normal_force_N, -f1.dot(n0));
    } else if (started) {
      t_end = t_prev + (sys.time - t_prev) * d_prev / (d_prev - d);
      r.separated = true;
      break;
    }
    d_prev = d;
    t_prev = sys.time;
  }
  if (!r.separated) throw std::runtime_error("impact: the bodies did not separate within the step limit");
  r.contact_duration_s = t_end - t_start;
  r.steps_per_contact = r.contact_duration_s / r.dt;

  const Vec3 v_after = rel_velocity();
  r.rebound_velocity = v_after;
  r.restitution_normal = -v_after.dot(n0) / vn0;
  const double vtb = vt_before.norm();
  r.restitution_tangential = vtb > 0.0 ? tangential(v_after).dot(vt_before / vtb) / vtb
                                       : std::numeric_limits<double>::quiet_NaN();
  const Vec3 vct_after = tangential(contact_point_velocity());
  const double vctb = vct_before.norm();
  r.restitution_contact_tangential =
      vctb > 0.0 ? -vct_after.dot(t_hat) / vctb : std::numeric_limits<double>::quiet_NaN();
  r.rebound_angle_deg = std::atan2(vct_after.dot(t_hat), -v_after.dot(n0)) * 180.0 / pi;
  r.rebound_spin = p.w[0];
  r.body2_rebound_spin = s.wall ? Vec3::Zero() : Vec3(p.w[1]);
  r.energy_after_J = sys.kinetic_energy();
  return r;
}

}  // namespace dem

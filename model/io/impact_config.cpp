#include "io/impact_config.hpp"

#include <cmath>

#include "contact/registry.hpp"
#include "io/toml_config.hpp"

namespace dem::io {

namespace {
ImpactBody read_body(const toml::table* t, const std::string& where, const ImpactBody& d) {
  ImpactBody b = d;
  if (!t) return b;
  require_known_keys(*t, where,
                     {"radius", "density", "young_modulus", "poisson_ratio", "position", "velocity", "spin"});
  b.radius = get_number(*t, where, "radius", d.radius);
  b.density = get_number(*t, where, "density", d.density);
  b.young_modulus = get_number(*t, where, "young_modulus", d.young_modulus);
  b.poisson_ratio = get_number(*t, where, "poisson_ratio", d.poisson_ratio);
  b.position = get_vec3(*t, where, "position", d.position);
  b.velocity = get_vec3(*t, where, "velocity", d.velocity);
  b.spin = get_vec3(*t, where, "spin", d.spin);
  return b;
}

nlohmann::json vec(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }
nlohmann::json num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
}  // namespace

std::string default_impact_toml() {
  return R"([impact]
target = "sphere"            # "sphere" (body1 against body2) or "wall" (the plane z = 0, normal +z)
# dt = 1e-8                  # [s] optional; default: min(Hertz contact time / steps_per_contact, 0.2 T_R)
steps_per_contact = 200      # [-] used when dt is not given
allow_large_dt = false       # permit dt above 0.2 x the Rayleigh time

[impact.contact]
restitution = 0.5            # [-] in (0, 1]
friction = 0.4               # [-] Coulomb coefficient, >= 0
law = "hertz_mindlin"        # a registered contact law (shearbox verify --list-laws)
tensile_damping = "keep"     # "keep" the tensile damping tail, or "clip" the total normal force at 0

[impact.body1]
radius = 0.01                # [m]
density = 2800.0             # [kg/m^3]
young_modulus = 4.8e10       # [Pa]
poisson_ratio = 0.2          # [-] in (-1, 0.5)
position = [0.0, 0.0, 0.0101]  # [m]
velocity = [0.0, 0.0, -10.0]   # [m/s]
spin = [0.0, 0.0, 0.0]         # [rad/s]

[impact.body2]               # used when target = "sphere"
radius = 0.01
density = 2800.0
young_modulus = 4.8e10
poisson_ratio = 0.2
position = [0.0, 0.0, -0.0101]
velocity = [0.0, 0.0, 10.0]
spin = [0.0, 0.0, 0.0]
)";
}

ImpactSetup read_impact(const toml::table& root) {
  require_known_keys(root, "", {"impact"});
  const toml::table* imp = get_table(root, "", "impact");
  if (!imp) throw ConfigError("missing table [impact]");
  require_known_keys(*imp, "impact", {"target", "dt", "steps_per_contact", "allow_large_dt", "contact", "body1", "body2"});
  ImpactSetup s;
  ImpactBody d1, d2;
  d1.position = Vec3(0, 0, 0.0101);
  d1.velocity = Vec3(0, 0, -10);
  d2.position = Vec3(0, 0, -0.0101);
  d2.velocity = Vec3(0, 0, 10);
  s.wall = get_string(*imp, "impact", "target", "sphere", {"sphere", "wall"}) == "wall";
  s.dt = get_number(*imp, "impact", "dt", 0.0);
  if (imp->contains("dt") && !(s.dt > 0.0))
    throw ConfigError("impact.dt = " + std::to_string(s.dt) + " is not allowed: must be > 0 [s]");
  s.steps_per_contact = get_number(*imp, "impact", "steps_per_contact", 200.0);
  s.allow_large_dt = get_bool(*imp, "impact", "allow_large_dt", false);
  if (const toml::table* c = get_table(*imp, "impact", "contact")) {
    require_known_keys(*c, "impact.contact", {"restitution", "friction", "law", "tensile_damping"});
    s.restitution = get_number(*c, "impact.contact", "restitution", 0.5);
    s.friction = get_number(*c, "impact.contact", "friction", 0.4);
    s.law = get_string(*c, "impact.contact", "law", std::string(reference_law_name), law_names());
    s.tensile = get_string(*c, "impact.contact", "tensile_damping", "keep", {"keep", "clip"}) == "clip"
                    ? TensileDamping::clip
                    : TensileDamping::keep;
  } else {
    s.restitution = 0.5;
    s.friction = 0.4;
  }
  s.body1 = read_body(get_table(*imp, "impact", "body1"), "impact.body1", d1);
  // [impact.body2] is read (and its keys checked) either way, but used only when target = "sphere".
  s.body2 = read_body(get_table(*imp, "impact", "body2"), "impact.body2", d2);
  try {
    validate(s);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  return s;
}

nlohmann::json impact_json(const ImpactSetup& s, const ImpactResult& r) {
  nlohmann::json j;
  j["target"] = s.wall ? "wall" : "sphere";
  j["law"] = s.law;
  j["tensile_damping"] = s.tensile == TensileDamping::keep ? "keep" : "clip";
  j["contact_duration_s"] = r.contact_duration_s;
  j["max_overlap_m"] = r.max_overlap_m;
  j["max_normal_force_N"] = r.max_normal_force_N;
  j["restitution_normal"] = num(r.restitution_normal);
  j["restitution_tangential"] = num(r.restitution_tangential);
  j["restitution_contact_tangential"] = num(r.restitution_contact_tangential);
  j["rebound_spin_rad_s"] = vec(r.rebound_spin);
  j["body2_rebound_spin_rad_s"] = vec(r.body2_rebound_spin);
  j["rebound_velocity_m_s"] = vec(r.rebound_velocity);
  j["rebound_angle_deg"] = num(r.rebound_angle_deg);
  j["incidence_angle_deg"] = num(r.incidence_angle_deg);
  j["steps_per_contact"] = r.steps_per_contact;
  j["dt_s"] = r.dt;
  j["rayleigh_time_s"] = r.rayleigh_time_s;
  j["dt_over_rayleigh"] = r.dt / r.rayleigh_time_s;
  j["hertz"] = {{"max_overlap_m", r.hertz_max_overlap_m},
                {"max_normal_force_N", r.hertz_max_force_N},
                {"contact_duration_s", r.hertz_duration_s}};
  j["kinetic_energy_before_J"] = r.energy_before_J;
  j["kinetic_energy_after_J"] = r.energy_after_J;
  return j;
}

}  // namespace dem::io

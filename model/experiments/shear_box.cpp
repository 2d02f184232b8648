#include "experiments/shear_box.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "contact/registry.hpp"

namespace dem {

namespace {
std::string bad(const std::string& key, double v, const std::string& allowed) {
  std::ostringstream o;
  o << "shear_box." << key << " = " << v << " is not allowed: " << allowed;
  return o.str();
}

double max_speed(const Particles& p) {
  double m = 0.0;
  for (const Vec3& v : p.v) m = std::max(m, v.squaredNorm());
  return std::sqrt(m);
}

double bed_top(const Particles& p) {
  double top = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.x[i].z() + p.radius[i]);
  return top;
}

// The loading disk: a wall whose vertical motion is integrated (velocity Verlet, like the particles)
// under the applied load and the particles' reaction. With disk_face = "spheres" its face spheres are
// the particles from first_sphere on (Motion::fixed, appended by start_shear_test): they are given the
// disk's velocity before each step, and the loads the soil puts on them are the disk's too.
struct Disk {
  double mass, vz = 0.0;
  std::size_t first_sphere;
  Vec3 force(const System& s) const {
    Vec3 f = s.walls[rig::disk].force;
    const Particles& p = s.particles;
    for (std::size_t i = first_sphere; i < p.size(); ++i) f += p.f[i] - p.mass[i] * s.settings.gravity - p.f_ext[i];
    return f;
  }
  void step(System& s, double load) {
    Wall& w = s.walls[rig::disk];
    const double h = 0.5 * s.settings.dt;
    vz += h * (force(s).z() - load) / mass;
    w.velocity.z() = vz;
    for (std::size_t i = first_sphere; i < s.particles.size(); ++i) s.particles.v[i] = w.velocity;
    s.step();
    vz += h * (force(s).z() - load) / mass;
    w.velocity.z() = vz;
  }
};
// The soil is the particles before the first fixed one (the disk's face spheres come after it).
std::size_t soil_count(const Particles& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.motion[i] != Motion::free) return i;
  return p.size();
}

// The upper ring's axis (x, y): the cylinder's origin, or a box's -x face moved back by half the length.
Vec3 upper_axis(const System& s, const BoxSection& b) {
  const Vec3& o = s.walls[rig::upper_ring].origin;
  return b.round ? Vec3(o.x(), o.y(), 0.0) : Vec3(o.x() + b.half_x, 0.0, 0.0);
}
bool outside(const Vec3& x, const ShearBoxConfig& c, const BoxSection& b, const Vec3& upper, double zdisk) {
  const Vec3 axis = x.z() < c.ring_height ? Vec3::Zero() : upper;
  return x.z() < 0.0 || x.z() > zdisk || !b.contains(x.x() - axis.x(), x.y() - axis.y());
}
std::size_t escaped_count(const System& s, const ShearBoxConfig& c) {
  const Particles& p = s.particles;
  const BoxSection b = section(c);
  const Vec3 upper = upper_axis(s, b);
  const double zdisk = s.walls[rig::disk].origin.z();
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (outside(p.x[i], c, b, upper, zdisk)) ++n;
  return n;
}
// The first particle outside the rig (for the guard's message).
std::size_t first_escaped(const System& s, const ShearBoxConfig& c) {
  const BoxSection b = section(c);
  const Vec3 upper = upper_axis(s, b);
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    if (outside(s.particles.x[i], c, b, upper, s.walls[rig::disk].origin.z())) return i;
  return s.particles.size();
}
// The guard's message: the step, the first particle outside, its position and the rig's bounds there.
SimulationError escape_error(const System& s, const ShearBoxConfig& c, std::size_t count, const std::string& when) {
  const std::size_t i = first_escaped(s, c);
  std::ostringstream o;
  o << "step " << s.steps << " (" << when << "): " << count << " particle(s) outside the rig; the first, particle "
    << i << ", is at (" << s.particles.x[i].x() << ", " << s.particles.x[i].y() << ", " << s.particles.x[i].z()
    << ") m, outside " << section(c).describe() << " or below the base (z = 0) or above the disk (z = "
    << s.walls[rig::disk].origin.z() << " m)";
  return SimulationError(o.str());
}
}  // namespace

bool BoxSection::contains(double dx, double dy, double margin) const {
  if (round) return std::hypot(dx, dy) <= radius - margin;
  return std::abs(dx) <= half_x - margin && std::abs(dy) <= half_y - margin;
}

std::string BoxSection::describe() const {
  std::ostringstream o;
  if (round)
    o << "the rings of radius " << radius << " m";
  else
    o << "the box of " << 2.0 * half_x << " x " << 2.0 * half_y << " m";
  return o.str();
}

BoxSection section(const ShearBoxConfig& c) {
  BoxSection b;
  b.round = c.shape == "cylinder";
  b.radius = c.box_radius;
  b.half_x = 0.5 * c.box_length;
  b.half_y = 0.5 * (c.shape == "rectangle" ? c.box_width : c.box_length);
  return b;
}

Vec3 part_force(const System& s, rig::Wall part) {
  Vec3 f = Vec3::Zero();
  each_wall_of(s, part, [&](std::size_t w) { f += s.walls[w].force; });
  return f;
}

void validate(const ShearBoxConfig& c) {
  auto pos = [](const std::string& k, double v) {
    if (!(v > 0.0)) throw std::invalid_argument(bad(k, v, "must be > 0"));
  };
  if (c.shape != "cylinder" && c.shape != "square" && c.shape != "rectangle")
    throw std::invalid_argument("shear_box.geometry.shape = \"" + c.shape +
                                "\" is not allowed; allowed: cylinder, square, rectangle");
  if (c.shape == "cylinder") pos("geometry.box_radius", c.box_radius);
  if (c.shape != "cylinder") pos("geometry.box_length", c.box_length);
  if (c.shape == "rectangle") pos("geometry.box_width", c.box_width);
  const BoxSection box = section(c);
  pos("geometry.ring_height", c.ring_height);
  pos("particles.radius_min", c.radius_min);
  pos("protocol.dt", c.dt);
  pos("protocol.shear_speed", c.shear_speed);
  pos("protocol.shear_distance", c.shear_distance);
  pos("protocol.disk_mass", c.disk_mass);
  pos("protocol.record_interval", c.record_interval);
  pos("material.density", c.soil.density);
  pos("material.young_modulus", c.soil.young_modulus);
  if (!(c.radius_max >= c.radius_min))
    throw std::invalid_argument(bad("particles.radius_max", c.radius_max, "must be >= particles.radius_min"));
  if (!(2.0 * c.radius_max < box.inradius()))
    throw std::invalid_argument(bad("particles.radius_max", c.radius_max,
                                    "the largest sphere must fit in the box: 2 radius_max < geometry.box_radius "
                                    "(cylinder) or half the shorter side (square, rectangle)"));
  if (!(c.soil.poisson_ratio > -1.0 && c.soil.poisson_ratio < 0.5))
    throw std::invalid_argument(bad("material.poisson_ratio", c.soil.poisson_ratio, "must be in (-1, 0.5)"));
  if (!(c.restitution > 0.0 && c.restitution <= 1.0))
    throw std::invalid_argument(bad("contact.restitution", c.restitution, "must be in (0, 1]"));
  if (!(c.friction_particle >= 0.0))
    throw std::invalid_argument(bad("contact.friction_particle", c.friction_particle, "must be >= 0"));
  if (!(c.friction_wall >= 0.0)) throw std::invalid_argument(bad("contact.friction_wall", c.friction_wall, "must be >= 0"));
  if (!(c.max_overlap_fraction > 0.0 && c.max_overlap_fraction <= 2.0))
    throw std::invalid_argument(bad("protocol.max_overlap_fraction", c.max_overlap_fraction,
                                    "must be in (0, 2] (x the smaller radius; 2 = one sphere inside the other)"));
  if (!(c.settle_shear_modulus >= 0.0))
    throw std::invalid_argument(bad("protocol.settle_shear_modulus", c.settle_shear_modulus, "must be >= 0 [Pa] (0 = the material's)"));
  const auto& e = c.extensions;
  if (!(e.machine_compliance >= 0.0))
    throw std::invalid_argument(bad("extensions.machine_compliance", e.machine_compliance, "must be >= 0 [N/m] (0 = rigid)"));
  if (!(e.seating_offset >= 0.0 && e.seating_offset < c.shear_distance))
    throw std::invalid_argument(bad("extensions.seating_offset", e.seating_offset,
                                    "must be >= 0 and below protocol.shear_distance [m]"));
  if (!(e.rolling_resistance >= 0.0 && e.rolling_resistance <= 1.0))
    throw std::invalid_argument(bad("extensions.rolling_resistance", e.rolling_resistance, "must be in [0, 1]"));
  if (!(e.wall_rolling_resistance >= 0.0 && e.wall_rolling_resistance <= 1.0))
    throw std::invalid_argument(bad("extensions.wall_rolling_resistance", e.wall_rolling_resistance, "must be in [0, 1]"));
  if (!(e.box_friction >= 0.0 && e.box_friction <= 1.0))
    throw std::invalid_argument(bad("extensions.box_friction", e.box_friction, "must be in [0, 1]"));
  if (!(c.fill_porosity > 0.2 && c.fill_porosity < 0.9))
    throw std::invalid_argument(bad("particles.fill_porosity", c.fill_porosity, "must be in (0.2, 0.9)"));
  if (!(c.contact_radius_factor >= 1.0))
    throw std::invalid_argument(bad("bonds.contact_radius_factor", c.contact_radius_factor, "must be >= 1"));
  if (!(c.shear_distance < c.rim_width - 2.0 * c.radius_max))
    throw std::invalid_argument(bad("protocol.shear_distance", c.shear_distance,
                                    "must be below geometry.rim_width - 2 particles.radius_max (the rims must "
                                    "still close the opening between the rings)"));
  if (!(c.disk_clearance > 0.0 && c.disk_clearance < c.radius_min))
    throw std::invalid_argument(bad("geometry.disk_clearance", c.disk_clearance,
                                    "must be in (0, particles.radius_min): no sphere may pass the disk"));
  if (!(c.fill_height > 2.0 * c.ring_height && c.ring_height + c.sleeve_height > c.fill_height))
    throw std::invalid_argument(bad("particles.fill_height", c.fill_height,
                                    "must exceed both rings (2 ring_height) and stay below the sleeve top "
                                    "(ring_height + sleeve_height)"));
  const double dtR = rayleigh_time(c.soil, c.radius_min);
  if (c.dt > 0.2 * dtR)
    throw std::invalid_argument(bad("protocol.dt", c.dt, "must be <= 0.2 x the Rayleigh time " + std::to_string(dtR) + " s"));
  if (c.test_dt > 0.2 * dtR)
    throw std::invalid_argument(bad("protocol.test_dt", c.test_dt, "must be <= 0.2 x the Rayleigh time " + std::to_string(dtR) + " s"));
  if (c.protocol_profile != "paper" && c.protocol_profile != "fast")
    throw std::invalid_argument("shear_box.protocol.profile = \"" + c.protocol_profile +
                                "\" is not allowed; allowed: paper, fast");
  if (c.protocol_profile == "fast" && c.test_dt > 0.0)
    throw std::invalid_argument(bad("protocol.test_dt", c.test_dt,
                                    "must be 0 with protocol.profile = \"fast\", which chooses the test's step itself"));
  if (c.bond_stage != "after_settling" && c.bond_stage != "after_consolidation")
    throw std::invalid_argument("shear_box.bonds.stage = \"" + c.bond_stage +
                                "\" is not allowed; allowed: after_settling, after_consolidation");
  if (c.disk_face != "plate" && c.disk_face != "spheres")
    throw std::invalid_argument("shear_box.geometry.disk_face = \"" + c.disk_face +
                                "\" is not allowed; allowed: plate, spheres");
  if (c.disk_face == "spheres") {
    const double rd = c.disk_sphere_radius, hole = 2.0 * rd / std::sqrt(3.0) - rd;
    if (!(rd > 0.0 && rd < 0.5 * (box.inradius() - c.disk_clearance)))
      throw std::invalid_argument(bad("geometry.disk_sphere_radius", rd,
                                      "must be in (0, half the disk's radius or half-side)"));
    if (!(hole < c.radius_min))
      throw std::invalid_argument(bad("geometry.disk_sphere_radius", rd,
                                      "must leave holes between the disk's spheres smaller than particles.radius_min "
                                      "(disk_sphere_radius < 6.46 radius_min)"));
    if (!c.disk_moves_with_ring)
      throw std::invalid_argument(
          "shear_box.protocol.disk_moves_with_ring = false is not allowed with geometry.disk_face = \"spheres\": the "
          "upper ring would run into the disk's spheres; hold a \"plate\" disk instead");
  }
  if (c.preparation != "gravity_fill" && c.preparation != "frictionless_deposition")
    throw std::invalid_argument("shear_box.particles.preparation = \"" + c.preparation +
                                "\" is not allowed; allowed: gravity_fill, frictionless_deposition");
  if (c.size_distribution != "uniform_radius" && c.size_distribution != "uniform_volume")
    throw std::invalid_argument("shear_box.particles.size_distribution = \"" + c.size_distribution +
                                "\" is not allowed; allowed: uniform_radius, uniform_volume");
  if (!make_law(c.law)) throw std::invalid_argument("shear_box.contact.law = \"" + c.law + "\" is not a registered law");
  if (c.bonds_enabled) {
    pos("bonds.radius", c.bond.radius);
    pos("bonds.normal_stiffness", c.bond.normal_stiffness);
    pos("bonds.shear_stiffness", c.bond.shear_stiffness);
    pos("bonds.normal_strength", c.bond.normal_strength);
    pos("bonds.shear_strength", c.bond.shear_strength);
  }
}

double inertial_number(const ShearBoxConfig& c, double shear_speed, double load) {
  return shear_speed * std::sqrt(c.soil.density * section(c).area() / load) / 10.0;
}

double bond_time(const ShearBoxConfig& c) {
  if (!c.bonds_enabled) return std::numeric_limits<double>::infinity();
  const double r = c.radius_min, m = c.soil.density * 4.0 / 3.0 * pi * r * r * r, inertia = 0.4 * m * r * r;
  const double rb = c.bond.radius_is_factor ? c.bond.radius * c.radius_max : c.bond.radius;
  const double area = pi * rb * rb, polar = 0.5 * pi * rb * rb * rb * rb;  // A and J of the bond's section
  const double kn = c.bond.normal_stiffness * area, kt = c.bond.shear_stiffness * area;
  const double k_bend = c.bond.normal_stiffness * 0.5 * polar, k_twist = c.bond.shear_stiffness * polar;
  return std::min({std::sqrt(m / kn), std::sqrt(m / kt), std::sqrt(inertia / k_bend), std::sqrt(inertia / k_twist)});
}

ShearBoxConfig test_protocol(const ShearBoxConfig& c, double load) {
  if (c.protocol_profile != "fast") return c;
  namespace f = fast_protocol;
  ShearBoxConfig t = c;
  t.protocol_profile = "paper";
  t.test_dt = std::min(f::rayleigh_fraction * rayleigh_time(c.soil, c.radius_min), f::bond_fraction * bond_time(c));
  const double factor = std::clamp(f::inertial_max / inertial_number(c, c.shear_speed, load), 1.0, f::speed_factor_max);
  t.shear_speed = c.shear_speed * factor;
  t.record_interval = c.record_interval / factor;
  return t;
}

namespace {
Material settling_material(const ShearBoxConfig& c) {
  Material m = c.soil;
  if (c.settle_shear_modulus > 0.0) m.young_modulus = 2.0 * c.settle_shear_modulus * (1.0 + m.poisson_ratio);
  return m;
}
// The rig's walls: rigid in the contact mixing; their own modulus is the soil's (docs/theory.md, the contact model).
Material wall_material(const Material& soil) { return {"wall", soil.young_modulus, soil.poisson_ratio, soil.density}; }

// Volume of the part of a sphere (centre height z, radius r) below the plane at height H.
double volume_below(double z, double r, double H) {
  const double full = 4.0 / 3.0 * pi * r * r * r;
  if (z + r <= H) return full;
  if (z - r >= H) return 0.0;
  const double a = z + r - H;  // height of the cap above the plane
  return full - pi * a * a * (3.0 * r - a) / 3.0;
}
}  // namespace

double ring_region_porosity(const Particles& p, double section_area, double height) {
  double solid = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    solid += volume_below(p.x[i].z(), p.radius[i], height) - volume_below(p.x[i].z(), p.radius[i], 0.0);
  return 1.0 - solid / (section_area * height);
}

namespace {
void check_packing(const ShearBoxConfig& c, const Packing& pk) {
  if (pk.x.size() != pk.radius.size() || pk.x.empty())
    throw std::invalid_argument("the packing has " + std::to_string(pk.x.size()) + " centres and " +
                                std::to_string(pk.radius.size()) + " radii; at least one sphere of each is needed");
  const double top = c.ring_height + c.sleeve_height;
  for (std::size_t k = 0; k < pk.x.size(); ++k) {
    const Vec3& x = pk.x[k];
    const double r = pk.radius[k];
    if (!(r > 0.0) || !x.allFinite())
      throw std::invalid_argument("sphere " + std::to_string(k) + " of the packing has radius " + std::to_string(r) +
                                  " m or a centre that is not finite");
    // Centres within the rings and the sleeve, as far as a settled sphere's wall overlap allows.
    const double slack = c.max_overlap_fraction * r;
    if (!section(c).contains(x.x(), x.y(), r - slack) || x.z() - r < -slack || x.z() + r > top + slack)
      throw std::invalid_argument("sphere " + std::to_string(k) + " of the packing (centre " + std::to_string(x.x()) +
                                  ", " + std::to_string(x.y()) + ", " + std::to_string(x.z()) + " m, radius " +
                                  std::to_string(r) + " m) is not inside the rig (" + section(c).describe() +
                                  ", sleeve top at " + std::to_string(top) + " m)");
  }
}

Sample prepare(const ShearBoxConfig& c, const Packing* given, const std::atomic<bool>* stop, const SnapshotFn& snapshot,
               double snapshot_interval) {
  validate(c);
  if (given) check_packing(c, *given);
  Sample out;
  System& s = out.system;
  s.law = *make_law(c.law, c.tensile);
  const Material settle_soil = settling_material(c);
  const int soil = s.materials.add(settle_soil);
  const int steel = s.materials.add(wall_material(settle_soil));
  const bool frictionless = !given && c.preparation == "frictionless_deposition";
  auto set_friction = [&](bool on) {
    // Rolling resistance acts from the fill on, whether friction does or not.
    s.materials.set_pair_material(soil, soil,
                                  {c.restitution, on ? c.friction_particle : 0.0, c.extensions.rolling_resistance});
    s.materials.set_pair_material(soil, steel,
                                  {c.restitution, on ? c.friction_wall : 0.0, c.extensions.wall_rolling_resistance});
  };
  set_friction(!frictionless);

  const double Rb = c.box_radius, h = c.ring_height;
  const BoxSection box = section(c);
  s.walls.resize(rig::count);
  s.walls[rig::base] = make_plane("base", Vec3::Zero(), Vec3::UnitZ(), steel);
  // The disk starts as a lid at the top of the sleeve and is lowered onto the bed for loading.
  if (box.round) {
    s.walls[rig::lower_ring] = make_cylinder("lower_ring", Vec3::Zero(), Vec3::UnitZ(), Rb, h, steel);
    s.walls[rig::lower_rim] = make_annulus("lower_rim", Vec3(0, 0, h), Vec3::UnitZ(), Rb, Rb + c.rim_width, steel);
    s.walls[rig::upper_ring] = make_cylinder("upper_ring", Vec3(0, 0, h), Vec3::UnitZ(), Rb, c.sleeve_height, steel);
    s.walls[rig::upper_rim] = make_annulus("upper_rim", Vec3(0, 0, h), Vec3::UnitZ(), Rb, Rb + c.rim_width, steel);
    s.walls[rig::disk] = make_disc("disk", Vec3(0, 0, h + c.sleeve_height), -Vec3::UnitZ(), Rb - c.disk_clearance, steel);
  } else {
    // Each ring: four faces (-x, +x, -y, +y) meeting at the corners; the rims: frames around the opening.
    const double a = box.half_x, b = box.half_y, w = c.rim_width;
    auto faces = [&](const std::string& name, double z0, double height) {
      const double zc = z0 + 0.5 * height, hz = 0.5 * height;
      return std::array<Wall, 4>{make_rectangle(name, Vec3(-a, 0, zc), Vec3::UnitX(), Vec3::UnitY(), b, hz, steel),
                                 make_rectangle(name + "_px", Vec3(a, 0, zc), Vec3::UnitX(), Vec3::UnitY(), b, hz, steel),
                                 make_rectangle(name + "_my", Vec3(0, -b, zc), Vec3::UnitY(), Vec3::UnitX(), a, hz, steel),
                                 make_rectangle(name + "_py", Vec3(0, b, zc), Vec3::UnitY(), Vec3::UnitX(), a, hz, steel)};
    };
    const auto lower = faces("lower_ring", 0.0, h), upper = faces("upper_ring", h, c.sleeve_height);
    s.walls[rig::lower_ring] = lower[0];
    s.walls[rig::upper_ring] = upper[0];
    s.walls[rig::lower_rim] = make_rectangle("lower_rim", Vec3(0, 0, h), Vec3::UnitZ(), Vec3::UnitX(), a + w, b + w, steel, a, b);
    s.walls[rig::upper_rim] = make_rectangle("upper_rim", Vec3(0, 0, h), Vec3::UnitZ(), Vec3::UnitX(), a + w, b + w, steel, a, b);
    s.walls[rig::disk] = make_rectangle("disk", Vec3(0, 0, h + c.sleeve_height), -Vec3::UnitZ(), Vec3::UnitX(),
                                        a - c.disk_clearance, b - c.disk_clearance, steel);
    for (const auto* ring : {&lower, &upper})
      for (int k = 1; k < 4; ++k) s.walls.push_back((*ring)[k]);
  }

  // Fill: seeded random sequential placement of non-overlapping spheres in the cylinder, between the
  // height floor and fill_height, until their volume reaches `solid`.
  std::mt19937_64 rng(c.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double volume = 0.0;
  auto fill = [&](double solid, double floor) {
    std::vector<double> radii;
    double added = 0.0;
    while (added < solid) {
      double r = c.radius_min + (c.radius_max - c.radius_min) * u(rng);
      if (c.size_distribution == "uniform_volume") {
        const double a = std::pow(c.radius_min, 3), b = std::pow(c.radius_max, 3);
        r = std::cbrt(a + (b - a) * u(rng));
      }
      radii.push_back(r);
      added += 4.0 / 3.0 * pi * r * r * r;
    }
    volume += added;
    std::sort(radii.begin(), radii.end(), std::greater<>());  // large first: easier to place
    for (double r : radii) {
      bool placed = false;
      for (int attempt = 0; attempt < 200000 && !placed; ++attempt) {
        Vec3 x;
        if (box.round) {
          const double rho = (Rb - r) * std::sqrt(u(rng)), phi = 2.0 * pi * u(rng);
          x = Vec3(rho * std::cos(phi), rho * std::sin(phi), floor + r + (c.fill_height - floor - 2.0 * r) * u(rng));
        } else {
          const double px = (box.half_x - r) * (2.0 * u(rng) - 1.0), py = (box.half_y - r) * (2.0 * u(rng) - 1.0);
          x = Vec3(px, py, floor + r + (c.fill_height - floor - 2.0 * r) * u(rng));
        }
        placed = true;
        for (std::size_t k = 0; k < s.particles.size() && placed; ++k)
          placed = (s.particles.x[k] - x).norm() > s.particles.radius[k] + r;
        if (placed) s.particles.add(x, r, c.soil.density, soil, Vec3::Zero(), Vec3::Zero(), c.contact_radius_factor * r);
      }
      if (!placed)
        throw std::invalid_argument("shear_box: could not place the loose fill; raise particles.fill_height (now " +
                                    std::to_string(c.fill_height) + " m)");
    }
  };
  const double rings_volume = box.area() * 2.0 * h;
  if (given) {
    for (std::size_t k = 0; k < given->x.size(); ++k) {
      const double r = given->radius[k];
      s.particles.add(given->x[k], r, c.soil.density, soil, Vec3::Zero(), Vec3::Zero(), c.contact_radius_factor * r);
      volume += 4.0 / 3.0 * pi * r * r * r;
    }
  } else {
    fill((1.0 - c.fill_porosity) * rings_volume, 0.0);
  }

  s.settings.dt = c.dt;
  s.settings.gravity = Vec3(0, 0, -9.81);
  s.settings.skin = 0.25 * c.radius_min;
  s.settings.max_overlap_fraction = c.max_overlap_fraction;
  s.initialise();

  // Settle under gravity until the largest speed is below settle_speed (checked every 100 steps, after a
  // first 0.05 s), within settle_time_max; then, only if that did not settle the bed, the explicit damped
  // phase (reported). Returns whether the bed settled.
  SampleReport& rep = out.report;
  const auto chunk = 100;
  const bool snapshots = snapshot && snapshot_interval > 0.0;
  double next_snapshot = s.time;
  auto take_snapshot = [&] {
    if (!snapshots || s.time < next_snapshot) return;
    snapshot(s, s.time);
    next_snapshot += snapshot_interval * std::ceil((s.time - next_snapshot) / snapshot_interval + 1e-9);
  };
  take_snapshot();
  auto run_chunk = [&] {
    if (stop && stop->load(std::memory_order_relaxed)) throw Interrupted("sample preparation stopped on request");
    s.run(chunk);
    if (const std::size_t n = escaped_count(s, c); n > 0) throw escape_error(s, c, n, "sample preparation");
    take_snapshot();
  };
  auto settle = [&](bool& by_gravity, double& damped_time) {
    const double t0 = s.time;
    by_gravity = false;
    while (s.time - t0 < c.settle_time_max) {
      run_chunk();
      if (s.time - t0 > 0.05 && max_speed(s.particles) < c.settle_speed) return by_gravity = true;
    }
    if (c.settle_damping <= 0.0) return false;
    s.settings.viscous_damping = c.settle_damping;
    const double t1 = s.time;
    bool settled = false;
    while (s.time - t1 < c.settle_damping_time_max && !settled) {
      run_chunk();
      settled = max_speed(s.particles) < c.settle_speed;
    }
    damped_time += s.time - t1;
    s.settings.viscous_damping = 0.0;
    return settled;
  };
  rep.settled = settle(rep.settled_by_gravity, rep.damped_time_s);
  if (frictionless) {
    // Top-up: a dense bed's surface leaves the top of the upper ring part empty, so spheres of the missing
    // solid volume are dropped onto it and settled, until the rings hold the target porosity (within
    // preparation_top_up_tolerance) or the rounds are used up (the porosity reached is reported).
    for (int k = 0; k < preparation_max_top_ups; ++k) {
      const double missing = ring_region_porosity(s.particles, box.area(), 2.0 * h) - c.fill_porosity;
      if (missing <= preparation_top_up_tolerance) break;
      fill(missing * rings_volume, bed_top(s.particles));
      s.initialise();
      rep.settled = settle(rep.settled_by_gravity, rep.damped_time_s);
      ++rep.top_ups;
    }
    // Friction restored on the dense bed, which then settles again to the same criterion.
    set_friction(true);
    s.materials.finalise();
    const double t0 = s.time;
    bool by_gravity = false;
    rep.settled = settle(by_gravity, rep.damped_time_s) && rep.settled;
    rep.settled_by_gravity = rep.settled_by_gravity && by_gravity;
    rep.friction_restored_settle_s = s.time - t0;
  }
  rep.settle_time_s = s.time - rep.damped_time_s;
  rep.final_max_speed = max_speed(s.particles);
  rep.particles = s.particles.size();
  rep.solid_volume_m3 = volume;
  rep.bed_height_m = bed_top(s.particles);
  rep.porosity = 1.0 - volume / (box.area() * rep.bed_height_m);
  rep.porosity_in_rings = ring_region_porosity(s.particles, box.area(), 2.0 * h);
  rep.porosity_lower_ring = ring_region_porosity(s.particles, box.area(), h);
  if (c.bonds_enabled && c.bond_stage == "after_settling") rep.bonds_formed = form_bonds(s.bonds, s.particles, c.bond);
  if (snapshots) snapshot(s, s.time);  // the finished sample, with its bonds
  return out;
}
}  // namespace

Sample prepare_sample(const ShearBoxConfig& c, const std::atomic<bool>* stop, const SnapshotFn& snapshot,
                      double snapshot_interval) {
  return prepare(c, nullptr, stop, snapshot, snapshot_interval);
}

Sample prepare_sample_from(const ShearBoxConfig& c, const Packing& packing, const std::atomic<bool>* stop) {
  return prepare(c, &packing, stop, {}, 0.0);
}

ShearTestState start_shear_test(const Sample& sample, const ShearBoxConfig& given, double load) {
  validate(given);
  if (!(load > 0.0)) throw std::invalid_argument(bad("protocol.normal_loads", load, "every load must be > 0 [N]"));
  const ShearBoxConfig c = test_protocol(given, load);
  ShearTestState st;
  st.system = sample.system;
  // The test's own guard (a saved sample carries the one it was made with).
  st.system.settings.max_overlap_fraction = c.max_overlap_fraction;
  st.system.settings.dt = test_step(c);
  if (settling_material(c).young_modulus != c.soil.young_modulus) {  // settled at another G: shear at the material's
    st.system.materials.set_material(0, c.soil);
    st.system.materials.set_material(1, wall_material(c.soil));
    st.system.materials.finalise();
  }
  st.normal_load_N = load;
  st.result.normal_load_N = load;
  // The disk is lowered to just above the bed; the load ramp starts from there.
  Wall& disk = st.system.walls[rig::disk];
  disk.origin.z() = bed_top(st.system.particles) + 1e-4;
  if (c.disk_face == "spheres") {
    // One hexagonal layer of face spheres under the plate, a gap of 1e-3 radius from each other and from
    // the plate (no contacts among them), centres within the disk's radius less their own.
    Particles& p = st.system.particles;
    const double rd = c.disk_sphere_radius, gap = 1e-3 * rd, pitch = 2.0 * rd + gap, row = pitch * std::sqrt(3.0) / 2.0;
    const BoxSection box = section(c);
    // Centres within the disk less their radius: a circle of `reach`, or a rectangle of half sides reach_x, reach_y.
    const double reach = box.round ? c.box_radius - c.disk_clearance - rd : 0.0;
    const double reach_x = box.round ? reach : box.half_x - c.disk_clearance - rd;
    const double reach_y = box.round ? reach : box.half_y - c.disk_clearance - rd;
    disk.origin.z() += 2.0 * rd + gap;
    const double z = disk.origin.z() - rd - gap;
    const int rows = static_cast<int>(reach_y / row);
    for (int j = -rows; j <= rows; ++j)
      for (int i = -static_cast<int>(reach_x / pitch) - 1; i <= static_cast<int>(reach_x / pitch) + 1; ++i) {
        const Vec3 x(disk.origin.x() + (i + 0.5 * (j & 1)) * pitch, disk.origin.y() + j * row, z);
        const double dx = x.x() - disk.origin.x(), dy = x.y() - disk.origin.y();
        if (box.round ? std::hypot(dx, dy) > reach : (std::abs(dx) > reach_x || std::abs(dy) > reach_y)) continue;
        const std::size_t k = p.add(x, rd, c.soil.density, 0, disk.velocity, Vec3::Zero(), rd);
        p.motion[k] = Motion::fixed;
      }
    st.system.particles_appended();
  }
  return st;
}

void continue_shear_test(ShearTestState& st, const ShearBoxConfig& given, const ShearHooks& hooks) {
  validate(given);
  const ShearBoxConfig c = test_protocol(given, st.normal_load_N);
  const double dt = test_step(c);
  System& s = st.system;
  ShearResult& res = st.result;
  const double load = st.normal_load_N;
  Disk disk{c.disk_mass, st.disk_vz, soil_count(s.particles)};
  using clock = std::chrono::steady_clock;
  auto report = [&](const char* phase, double frac, clock::time_point t0, std::uint64_t steps) {
    if (!hooks.progress) return;
    const double el = std::chrono::duration<double>(clock::now() - t0).count();
    const Vec3 d = disk.force(s);
    hooks.progress({phase, frac, el > 0 ? steps / el : 0.0, frac > 0 ? el * (1.0 - frac) / frac : 0.0,
                    -(part_force(s, rig::upper_ring).x() + s.walls[rig::upper_rim].force.x() +
                      (c.disk_moves_with_ring ? d.x() : 0.0)),
                    d.z()});
  };
  // Between steps the state is consistent: a checkpoint or a requested stop happens only there.
  auto pause_point = [&](std::uint64_t k) {
    const bool stop = hooks.stop && hooks.stop->load(std::memory_order_relaxed);
    if (!stop && !(hooks.checkpoint_due && hooks.checkpoint_due())) return;
    st.step = k;
    st.disk_vz = disk.vz;
    if (hooks.checkpoint) hooks.checkpoint(st);
    if (stop) throw Interrupted("stopped on request at step " + std::to_string(s.steps) + " (checkpoint written)");
  };

  // Load: ramp the force on the disk, then hold it.
  const auto ramp = static_cast<std::uint64_t>(c.load_ramp_time / dt);
  const auto hold = static_cast<std::uint64_t>(c.load_hold_time / dt);
  auto t0 = clock::now();
  if (st.phase == ShearTestState::Phase::load) {
    const std::uint64_t first_load = st.step;
    const auto load_snap_every =
        hooks.load_snapshot && hooks.snapshot_interval > 0.0
            ? std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(hooks.snapshot_interval / dt)))
            : 0;
    for (std::uint64_t k = first_load; k < ramp + hold; ++k) {
      pause_point(k);
      if (load_snap_every && k % load_snap_every == 0) hooks.load_snapshot(s, (double(k) - double(ramp + hold)) * dt);
      disk.step(s, load * std::min(1.0, double(k + 1) / double(std::max<std::uint64_t>(ramp, 1))));
      if (k % 2000 == 0) {
        report("load", double(k) / double(ramp + hold), t0, k - first_load);
        if (const std::size_t n = escaped_count(s, c); n > 0) throw escape_error(s, c, n, "loading");
      }
    }
    if (c.bonds_enabled && c.bond_stage == "after_consolidation")
      res.bonds_formed_at_load = form_bonds(s.bonds, s.particles, c.bond, disk.first_sphere);
    res.bed_height_loaded_m = s.walls[rig::disk].origin.z();
    res.bonds_at_shear_start = s.bonds.intact_count();
    for (std::size_t k = 0; k < s.bonds.size(); ++k) {
      const auto [i, j] = s.bonds.pair[k];
      if (s.bonds.intact[k] && (s.particles.x[i].z() - c.ring_height) * (s.particles.x[j].z() - c.ring_height) < 0.0)
        ++res.bonds_crossing_plane;
    }
    st.breaks_before = s.bonds.breaks.size();
    // Shear: the upper ring, its rim and (by default) the disk move along +x at constant speed.
    const Vec3 vs(c.shear_speed, 0, 0);
    each_wall_of(s, rig::upper_ring, [&](std::size_t w) { s.walls[w].velocity = vs; });
    s.walls[rig::upper_rim].velocity = vs;
    if (c.disk_moves_with_ring) s.walls[rig::disk].velocity.x() = c.shear_speed;
    st.x0 = s.walls[rig::upper_ring].origin.x();
    st.z0 = s.walls[rig::disk].origin.z();
    st.t_start = s.time;
    st.phase = ShearTestState::Phase::shear;
    st.step = 0;
  }
  if (st.phase != ShearTestState::Phase::shear) return;

  const auto steps = static_cast<std::uint64_t>(std::llround(c.shear_distance / c.shear_speed / dt));
  // Record j falls on the step nearest to the time j × record_interval, so every step and speed records
  // the curve at the same displacements (a fixed count of steps per record would drift from them by the
  // rounding of record_interval / dt, and the last record by up to one interval). Where the interval is
  // a whole number of steps, this is every that many steps.
  auto record_step = [&](std::uint64_t j) {
    return static_cast<std::uint64_t>(std::llround(double(j) * c.record_interval / dt));
  };
  std::uint64_t next_record = static_cast<std::uint64_t>(double(st.step) * dt / c.record_interval);
  while (next_record > 0 && record_step(next_record - 1) >= st.step) --next_record;
  while (record_step(next_record) < st.step) ++next_record;
  const auto snap_every =
      hooks.snapshot && hooks.snapshot_interval > 0.0
          ? std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(hooks.snapshot_interval / dt)))
          : 0;
  t0 = clock::now();
  const std::uint64_t first = st.step;
  for (std::uint64_t k = first; k <= steps; ++k) {
    pause_point(k);
    if (k > 0) disk.step(s, load);
    const Vec3 disk_force = disk.force(s);
    st.normal_sum += disk_force.z();
    if (snap_every && k % snap_every == 0) hooks.snapshot(s, s.time - st.t_start);
    if (k == record_step(next_record)) {
      while (record_step(next_record) <= k) ++next_record;  // an interval below one step records every step
      ShearRecord r{};
      const Wall &ur = s.walls[rig::upper_ring], &um = s.walls[rig::upper_rim], &d = s.walls[rig::disk];
      r.time_s = s.time - st.t_start;
      r.shear_displacement_m = ur.origin.x() - st.x0;
      r.force_ring_N = -part_force(s, rig::upper_ring).x();
      r.force_rim_N = -um.force.x();
      r.force_disk_N = -disk_force.x();
      // The moving part is what the actuator drives: the upper ring and its rim, and the disk when it
      // moves with them; a disk held in x belongs to the load frame, with the fixed part.
      r.shear_force_N = r.force_ring_N + r.force_rim_N + (c.disk_moves_with_ring ? r.force_disk_N : 0.0);
      r.fixed_part_force_N = part_force(s, rig::lower_ring).x() + s.walls[rig::lower_rim].force.x() +
                             s.walls[rig::base].force.x() + (c.disk_moves_with_ring ? 0.0 : disk_force.x());
      r.normal_force_N = disk_force.z();
      r.disk_height_m = d.origin.z();
      r.dilation_m = d.origin.z() - st.z0;
      r.kinetic_energy_J = s.kinetic_energy();
      r.intact_bonds = s.bonds.intact_count();
      r.contacts = s.contact_count();
      r.wall_contacts = s.wall_contact_count();
      r.max_overlap_ratio = s.max_overlap_ratio();
      res.max_overlap_ratio = std::max(res.max_overlap_ratio, r.max_overlap_ratio);
      r.escaped = escaped_count(s, c);
      if (r.escaped > 0)
        throw escape_error(s, c, r.escaped,
                           "shear displacement " + std::to_string(r.shear_displacement_m) + " m, load " +
                               std::to_string(load) + " N");
      for (std::size_t b = 0; b < s.bonds.size(); ++b) {
        const auto [i, j] = s.bonds.pair[b];
        if (!s.bonds.intact[b]) continue;
        const bool i_up = s.particles.x[i].z() >= c.ring_height, j_up = s.particles.x[j].z() >= c.ring_height;
        if (i_up == j_up) continue;
        // Bond force on i is along tension n + shear; the force on the lower particle from the upper one.
        const Vec3 n = (s.particles.x[j] - s.particles.x[i]).normalized();
        const Vec3 f_on_i = s.bonds.tension[b] * n + s.bonds.shear[b];
        r.bond_shear_N += i_up ? -f_on_i.x() : f_on_i.x();
      }
      res.max_escaped = std::max(res.max_escaped, r.escaped);
      res.records.push_back(r);
      if (res.records.size() % 20 == 1) report("shear", double(k) / double(steps), t0, k - first);
    }
  }
  res.mean_normal_force_N = st.normal_sum / double(steps + 1);
  res.breaks.assign(s.bonds.breaks.begin() + static_cast<std::ptrdiff_t>(st.breaks_before), s.bonds.breaks.end());
  st.phase = ShearTestState::Phase::done;
  st.step = 0;
  st.disk_vz = disk.vz;
}

ShearResult run_shear_test(const Sample& sample, const ShearBoxConfig& c, double load, const ProgressFn& progress,
                           const SnapshotFn& snapshot, double snapshot_interval) {
  ShearTestState st = start_shear_test(sample, c, load);
  continue_shear_test(st, c, {progress, snapshot, snapshot_interval, {}, {}, nullptr, {}});
  return std::move(st.result);
}

}  // namespace dem

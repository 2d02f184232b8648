#include "io/shear_config.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "analysis/mohr_coulomb.hpp"
#include "contact/registry.hpp"
#include "io/toml_config.hpp"

namespace dem::io {

std::string default_shear_toml() {
  return R"(# shearbox: the direct shear test of Kotrocz & Kerenyi (2016) with the paper's parameters (Table 1).
[geometry]
box_radius = 0.032        # [m] inner radius of both rings (lab box: 64 mm diameter)
ring_height = 0.0127      # [m] height of each ring; the shear plane is at this height
rim_width = 0.020         # [m] radial width of the rim flanges at the shear plane (> shear_distance + 2 radius_max)
disk_clearance = 0.0005   # [m] loading-disk radius = box_radius - disk_clearance (< radius_min)
sleeve_height = 0.08      # [m] upper-ring wall above the shear plane, holding the loose fill

[particles]
radius_min = 0.002        # [m]
radius_max = 0.0045       # [m]
size_distribution = "uniform_radius"  # "uniform_radius" (by number) or "uniform_volume"
fill_porosity = 0.415     # [-] spheres are generated until their volume is (1 - this) x both rings (paper: 0.415)
fill_height = 0.085       # [m] the loose fill is placed between the base and this height
seed = 1                  # packing seed

[material]
shear_modulus = 2.88e6    # [Pa] G (Table 1)
poisson_ratio = 0.3       # [-]
density = 1800.0          # [kg/m^3]

[contact]
law = "hertz_mindlin"     # registered contact law (shearbox verify --list-laws)
restitution = 0.5         # [-] in (0, 1]
friction_particle = 0.6   # [-] ball-ball Coulomb coefficient
friction_wall = 0.5       # [-] ball-wall Coulomb coefficient
tensile_damping = "keep"  # "keep" or "clip"

[bonds]
enabled = true
stage = "after_settling"  # "after_settling" or "after_consolidation" (after the normal load)
contact_radius_factor = 1.3333333333333333  # [-] R_contact / R (Table 1: 4/3; the text says 1.3)
radius = 1.2e-3           # [m] bond radius R_B (absolute), or a multiple of the smaller radius if radius_is_factor
radius_is_factor = false
normal_stiffness = 1.2e7  # [N/m^3] S_n^B
shear_stiffness = 1.2e7   # [N/m^3] S_t^B
normal_strength = 7.738e4 # [Pa] sigma_c
shear_strength = 3.869e4  # [Pa] tau_c

[protocol]
dt = 1e-5                 # [s] (the paper's)
settle_speed = 1e-5       # [m/s] settled when the largest particle speed is below this
settle_time_max = 1.5     # [s] cap of gravity-only settling
settle_damping = 20.0     # [1/s] explicit damped phase after the cap if not settled (0 = none); reported
settle_damping_time_max = 1.5  # [s]
settle_shear_modulus = 0.0     # [Pa] G while filling and settling (0 = material.shear_modulus; calibrate uses the base G)
max_overlap_fraction = 2.0     # guard: stop a test when an overlap exceeds this x the smaller radius, (0, 2]
disk_mass = 0.1           # [kg] loading disk (its weight is not added to the load)
load_ramp_time = 0.05     # [s]
load_hold_time = 0.15     # [s]
shear_speed = 0.83e-3     # [m/s] (10 x the lab rate of 0.083 mm/s)
shear_distance = 8e-3     # [m]
record_interval = 0.01    # [s] time-series sampling
disk_moves_with_ring = true

[extensions]               # beyond the paper's model, each off at 0 (shearbox diagnose names them)
machine_compliance = 0.0  # [N/m] stiffness k of the shear load train; recorded displacement = ring's + F/k (0 = rigid)
seating_offset = 0.0      # [m] slack d0 before the ring engages; recorded displacement = ring's + d0
rolling_resistance = 0.0  # [-] mu_r, rolling-resistance torque between particles (Ai et al. 2011 type A)
box_friction = 0.0        # [-] ring-on-ring friction: recorded force = ring's + mu_b x normal load once moving

[series]
normal_loads = [200.0, 400.0, 600.0]  # [N]
seeds = 1                 # packings per load: seed, seed + 1, ...
area = "d64"              # Mohr-Coulomb shear area: "d64" (the stated box), "d60" (what the paper's Table 3 implies) or "box" (pi geometry.box_radius^2)
peak_window = 5           # records in the centred moving average that defines the primary peak
threads = 2               # loads (and seeds) run in parallel

[output]
vtk_interval = 0.0        # [s] VTK snapshots (particles, bonds, walls; .pvd series) during the shear; 0 = none
)";
}

namespace {
const toml::table& section(const toml::table& root, const char* name, const std::vector<std::string>& keys,
                           const toml::table& empty) {
  const toml::table* t = get_table(root, "", name);
  if (!t) return empty;
  require_known_keys(*t, name, keys);
  return *t;
}
std::string num(double v) {
  std::ostringstream o;
  o.precision(17);
  o << v;
  std::string s = o.str();
  if (s.find_first_of(".eE") == std::string::npos && s.find("inf") == std::string::npos) s += ".0";
  return s;
}
}  // namespace

SeriesConfig read_series(const toml::table& root) {
  require_known_keys(root, "", {"geometry", "particles", "material", "contact", "bonds", "protocol", "extensions", "series", "output"});
  const toml::table empty;
  SeriesConfig c;
  ShearBoxConfig& b = c.box;
  const auto& g = section(root, "geometry", {"box_radius", "ring_height", "rim_width", "disk_clearance", "sleeve_height"}, empty);
  b.box_radius = get_number(g, "geometry", "box_radius", b.box_radius);
  b.ring_height = get_number(g, "geometry", "ring_height", b.ring_height);
  b.rim_width = get_number(g, "geometry", "rim_width", b.rim_width);
  b.disk_clearance = get_number(g, "geometry", "disk_clearance", b.disk_clearance);
  b.sleeve_height = get_number(g, "geometry", "sleeve_height", b.sleeve_height);
  const auto& p = section(root, "particles",
                          {"radius_min", "radius_max", "size_distribution", "fill_porosity", "fill_height", "seed"}, empty);
  b.radius_min = get_number(p, "particles", "radius_min", b.radius_min);
  b.radius_max = get_number(p, "particles", "radius_max", b.radius_max);
  b.size_distribution = get_string(p, "particles", "size_distribution", b.size_distribution, {"uniform_radius", "uniform_volume"});
  b.fill_porosity = get_number(p, "particles", "fill_porosity", b.fill_porosity);
  b.fill_height = get_number(p, "particles", "fill_height", b.fill_height);
  const double seed = get_number(p, "particles", "seed", b.seed);
  if (!(seed >= 0 && seed == std::floor(seed) && seed < 4e9))
    throw ConfigError("particles.seed = " + num(seed) + " is not allowed: a whole number in [0, 4e9)");
  b.seed = static_cast<unsigned>(seed);
  const auto& m = section(root, "material", {"shear_modulus", "poisson_ratio", "density"}, empty);
  const double G = get_number(m, "material", "shear_modulus", b.soil.shear_modulus());
  b.soil.poisson_ratio = get_number(m, "material", "poisson_ratio", b.soil.poisson_ratio);
  b.soil.density = get_number(m, "material", "density", b.soil.density);
  if (!(G > 0.0)) throw ConfigError("material.shear_modulus = " + num(G) + " is not allowed: must be > 0 [Pa]");
  b.soil.young_modulus = 2.0 * G * (1.0 + b.soil.poisson_ratio);
  const auto& ct = section(root, "contact", {"law", "restitution", "friction_particle", "friction_wall", "tensile_damping"}, empty);
  b.law = get_string(ct, "contact", "law", b.law, law_names());
  b.restitution = get_number(ct, "contact", "restitution", b.restitution);
  b.friction_particle = get_number(ct, "contact", "friction_particle", b.friction_particle);
  b.friction_wall = get_number(ct, "contact", "friction_wall", b.friction_wall);
  b.tensile = get_string(ct, "contact", "tensile_damping", "keep", {"keep", "clip"}) == "clip" ? TensileDamping::clip
                                                                                           : TensileDamping::keep;
  const auto& bo = section(root, "bonds",
                           {"enabled", "stage", "contact_radius_factor", "radius", "radius_is_factor", "normal_stiffness",
                            "shear_stiffness", "normal_strength", "shear_strength"},
                           empty);
  b.bonds_enabled = get_bool(bo, "bonds", "enabled", b.bonds_enabled);
  b.bond_stage = get_string(bo, "bonds", "stage", b.bond_stage, {"after_settling", "after_consolidation"});
  b.contact_radius_factor = get_number(bo, "bonds", "contact_radius_factor", b.contact_radius_factor);
  b.bond.radius = get_number(bo, "bonds", "radius", b.bond.radius);
  b.bond.radius_is_factor = get_bool(bo, "bonds", "radius_is_factor", b.bond.radius_is_factor);
  b.bond.normal_stiffness = get_number(bo, "bonds", "normal_stiffness", b.bond.normal_stiffness);
  b.bond.shear_stiffness = get_number(bo, "bonds", "shear_stiffness", b.bond.shear_stiffness);
  b.bond.normal_strength = get_number(bo, "bonds", "normal_strength", b.bond.normal_strength);
  b.bond.shear_strength = get_number(bo, "bonds", "shear_strength", b.bond.shear_strength);
  const auto& pr = section(root, "protocol",
                           {"dt", "settle_speed", "settle_time_max", "settle_damping", "settle_damping_time_max", "settle_shear_modulus",
                            "max_overlap_fraction",
                            "disk_mass", "load_ramp_time", "load_hold_time", "shear_speed", "shear_distance",
                            "record_interval", "disk_moves_with_ring"},
                           empty);
  b.dt = get_number(pr, "protocol", "dt", b.dt);
  b.settle_speed = get_number(pr, "protocol", "settle_speed", b.settle_speed);
  b.settle_time_max = get_number(pr, "protocol", "settle_time_max", b.settle_time_max);
  b.settle_damping = get_number(pr, "protocol", "settle_damping", b.settle_damping);
  b.settle_damping_time_max = get_number(pr, "protocol", "settle_damping_time_max", b.settle_damping_time_max);
  b.settle_shear_modulus = get_number(pr, "protocol", "settle_shear_modulus", b.settle_shear_modulus);
  b.max_overlap_fraction = get_number(pr, "protocol", "max_overlap_fraction", b.max_overlap_fraction);
  b.disk_mass = get_number(pr, "protocol", "disk_mass", b.disk_mass);
  b.load_ramp_time = get_number(pr, "protocol", "load_ramp_time", b.load_ramp_time);
  b.load_hold_time = get_number(pr, "protocol", "load_hold_time", b.load_hold_time);
  b.shear_speed = get_number(pr, "protocol", "shear_speed", b.shear_speed);
  b.shear_distance = get_number(pr, "protocol", "shear_distance", b.shear_distance);
  b.record_interval = get_number(pr, "protocol", "record_interval", b.record_interval);
  b.disk_moves_with_ring = get_bool(pr, "protocol", "disk_moves_with_ring", b.disk_moves_with_ring);
  const auto& ex = section(root, "extensions",
                           {"machine_compliance", "seating_offset", "rolling_resistance", "box_friction"}, empty);
  b.extensions.machine_compliance = get_number(ex, "extensions", "machine_compliance", b.extensions.machine_compliance);
  b.extensions.seating_offset = get_number(ex, "extensions", "seating_offset", b.extensions.seating_offset);
  b.extensions.rolling_resistance = get_number(ex, "extensions", "rolling_resistance", b.extensions.rolling_resistance);
  b.extensions.box_friction = get_number(ex, "extensions", "box_friction", b.extensions.box_friction);
  const auto& se = section(root, "series", {"normal_loads", "seeds", "area", "peak_window", "threads"}, empty);
  if (const toml::node* n = se.get("normal_loads")) {
    const toml::array* a = n->as_array();
    if (!a || a->empty()) throw ConfigError("series.normal_loads must be a non-empty array of loads [N]");
    c.normal_loads.clear();
    for (const auto& v : *a) {
      const auto d = v.value<double>();
      if (!d || !(*d > 0.0)) throw ConfigError("series.normal_loads: every load must be a number > 0 [N]");
      c.normal_loads.push_back(*d);
    }
  }
  const double seeds = get_number(se, "series", "seeds", c.seeds);
  if (!(seeds >= 1 && seeds <= 100 && seeds == std::floor(seeds)))
    throw ConfigError("series.seeds = " + num(seeds) + " is not allowed: a whole number in [1, 100]");
  c.seeds = static_cast<int>(seeds);
  c.area = get_string(se, "series", "area", c.area, {"d64", "d60", "box"});
  const double w = get_number(se, "series", "peak_window", c.peak_window);
  if (!(w >= 1 && w <= 1000 && w == std::floor(w)))
    throw ConfigError("series.peak_window = " + num(w) + " is not allowed: a whole number in [1, 1000]");
  c.peak_window = static_cast<int>(w);
  const double th = get_number(se, "series", "threads", c.threads);
  if (!(th >= 1 && th <= 64 && th == std::floor(th)))
    throw ConfigError("series.threads = " + num(th) + " is not allowed: a whole number in [1, 64]");
  c.threads = static_cast<int>(th);
  const auto& out = section(root, "output", {"vtk_interval"}, empty);
  c.vtk_interval = get_number(out, "output", "vtk_interval", c.vtk_interval);
  if (!(c.vtk_interval >= 0.0))
    throw ConfigError("output.vtk_interval = " + num(c.vtk_interval) + " is not allowed: must be >= 0 [s]");
  try {
    validate(b);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  const double max_load = *std::max_element(c.normal_loads.begin(), c.normal_loads.end());
  // A load the disk cannot apply: more than one layer of the largest spheres under the disk carries at
  // a wall overlap of 30 % of their radius (beyond that the Hertz law is far outside its range).
  const double r = b.radius_max, Estar = b.soil.young_modulus / (1 - b.soil.poisson_ratio * b.soil.poisson_ratio);
  const double per_sphere = 4.0 / 3.0 * Estar * std::sqrt(r) * std::pow(0.3 * r, 1.5);
  const double spheres_under_disk = b.box_radius * b.box_radius / (b.radius_max * b.radius_max);
  if (max_load > per_sphere * spheres_under_disk)
    throw ConfigError("series.normal_loads: " + num(max_load) + " N is more than the disk can apply to this bed (about " +
                      num(std::round(per_sphere * spheres_under_disk)) +
                      " N would push one layer of the largest spheres 30 % of their radius into the disk)");
  return c;
}

std::string to_toml(const SeriesConfig& c) {
  const ShearBoxConfig& b = c.box;
  std::ostringstream o;
  auto s = [](const std::string& v) { return "\"" + v + "\""; };
  auto bl = [](bool v) { return v ? "true" : "false"; };
  o << "# resolved configuration of this run\n[geometry]\nbox_radius = " << num(b.box_radius)
    << "\nring_height = " << num(b.ring_height) << "\nrim_width = " << num(b.rim_width)
    << "\ndisk_clearance = " << num(b.disk_clearance) << "\nsleeve_height = " << num(b.sleeve_height)
    << "\n\n[particles]\nradius_min = " << num(b.radius_min) << "\nradius_max = " << num(b.radius_max)
    << "\nsize_distribution = " << s(b.size_distribution) << "\nfill_porosity = " << num(b.fill_porosity)
    << "\nfill_height = " << num(b.fill_height) << "\nseed = " << b.seed << "\n\n[material]\nshear_modulus = "
    << num(b.soil.shear_modulus()) << "\npoisson_ratio = " << num(b.soil.poisson_ratio)
    << "\ndensity = " << num(b.soil.density) << "\n\n[contact]\nlaw = " << s(b.law)
    << "\nrestitution = " << num(b.restitution) << "\nfriction_particle = " << num(b.friction_particle)
    << "\nfriction_wall = " << num(b.friction_wall)
    << "\ntensile_damping = " << s(b.tensile == TensileDamping::keep ? "keep" : "clip")
    << "\n\n[bonds]\nenabled = " << bl(b.bonds_enabled) << "\nstage = " << s(b.bond_stage)
    << "\ncontact_radius_factor = " << num(b.contact_radius_factor) << "\nradius = " << num(b.bond.radius)
    << "\nradius_is_factor = " << bl(b.bond.radius_is_factor) << "\nnormal_stiffness = " << num(b.bond.normal_stiffness)
    << "\nshear_stiffness = " << num(b.bond.shear_stiffness) << "\nnormal_strength = " << num(b.bond.normal_strength)
    << "\nshear_strength = " << num(b.bond.shear_strength) << "\n\n[protocol]\ndt = " << num(b.dt)
    << "\nsettle_speed = " << num(b.settle_speed) << "\nsettle_time_max = " << num(b.settle_time_max)
    << "\nsettle_damping = " << num(b.settle_damping) << "\nsettle_damping_time_max = " << num(b.settle_damping_time_max)
    << "\nsettle_shear_modulus = " << num(b.settle_shear_modulus)
    << "\nmax_overlap_fraction = " << num(b.max_overlap_fraction)
    << "\ndisk_mass = " << num(b.disk_mass) << "\nload_ramp_time = " << num(b.load_ramp_time)
    << "\nload_hold_time = " << num(b.load_hold_time) << "\nshear_speed = " << num(b.shear_speed)
    << "\nshear_distance = " << num(b.shear_distance) << "\nrecord_interval = " << num(b.record_interval)
    << "\ndisk_moves_with_ring = " << bl(b.disk_moves_with_ring)
    << "\n\n[extensions]\nmachine_compliance = " << num(b.extensions.machine_compliance)
    << "\nseating_offset = " << num(b.extensions.seating_offset)
    << "\nrolling_resistance = " << num(b.extensions.rolling_resistance)
    << "\nbox_friction = " << num(b.extensions.box_friction) << "\n\n[series]\nnormal_loads = [";
  for (std::size_t k = 0; k < c.normal_loads.size(); ++k) o << (k ? ", " : "") << num(c.normal_loads[k]);
  o << "]\nseeds = " << c.seeds << "\narea = " << s(c.area) << "\npeak_window = " << c.peak_window
    << "\nthreads = " << c.threads << "\n\n[output]\nvtk_interval = " << num(c.vtk_interval) << "\n";
  return o.str();
}

SeriesConfig load_series(const std::string& file, const std::vector<std::string>& sets) {
  toml::table t = file.empty() ? parse_toml(default_shear_toml(), true) : parse_toml(file);
  apply_overrides(t, sets);
  return read_series(t);
}

double shear_area(const SeriesConfig& c) {
  if (c.area == "box") return analysis::circle_area(2.0 * c.box.box_radius);
  return analysis::circle_area(c.area == "d60" ? 0.060 : 0.064);
}

void write_atomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + tmp);
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t w = ::write(fd, content.data() + done, content.size() - done);
    if (w <= 0) {
      ::close(fd);
      throw std::runtime_error("write failed: " + tmp);
    }
    done += static_cast<std::size_t>(w);
  }
  ::fsync(fd);
  ::close(fd);
  std::filesystem::rename(tmp, path);
}

}  // namespace dem::io

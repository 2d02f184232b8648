#include "io/parameters.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "contact/registry.hpp"
#include "io/shear_config.hpp"

namespace dem::io {

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();

struct Bounds {
  double lo, hi;
  bool lo_open, hi_open;
};
constexpr Bounds positive{0.0, inf, true, true};        // (0, inf): finite and > 0
constexpr Bounds fraction{0.0, 1.0, false, false};      // [0, 1]
Bounds open_closed(double lo, double hi) { return {lo, hi, true, false}; }
Bounds closed(double lo, double hi) { return {lo, hi, false, false}; }

Parameter base(const char* section, const char* key, const char* unit, Kind kind, Stage stage, const char* doc) {
  Parameter p;
  p.section = section;
  p.key = key;
  p.unit = unit;
  p.kind = kind;
  p.stage = stage;
  p.doc = doc;
  return p;
}

// A number held in a double field; ref(c) names the field (const or not).
template <class Ref>
Parameter number(const char* section, const char* key, const char* unit, Bounds b, Stage stage, const char* doc, Ref ref) {
  Parameter p = base(section, key, unit, Kind::number, stage, doc);
  p.lo = b.lo, p.hi = b.hi, p.lo_open = b.lo_open, p.hi_open = b.hi_open;
  p.get = [ref](const SeriesConfig& c) { return Value(double(ref(c))); };
  p.set = [ref](SeriesConfig& c, const Value& v) { ref(c) = std::get<double>(v); };
  return p;
}
template <class Ref>
Parameter integer(const char* section, const char* key, double lo, double hi, Stage stage, const char* doc, Ref ref) {
  Parameter p = base(section, key, "-", Kind::integer, stage, doc);
  p.lo = lo, p.hi = hi;
  p.get = [ref](const SeriesConfig& c) { return Value(double(ref(c))); };
  p.set = [ref](SeriesConfig& c, const Value& v) {
    using T = std::remove_reference_t<decltype(ref(c))>;
    ref(c) = static_cast<T>(std::get<double>(v));
  };
  return p;
}
template <class Ref>
Parameter boolean(const char* section, const char* key, Stage stage, const char* doc, Ref ref) {
  Parameter p = base(section, key, "-", Kind::boolean, stage, doc);
  p.get = [ref](const SeriesConfig& c) { return Value(bool(ref(c))); };
  p.set = [ref](SeriesConfig& c, const Value& v) { ref(c) = std::get<bool>(v); };
  return p;
}
template <class Ref>
Parameter choice(const char* section, const char* key, std::vector<std::string> choices, Stage stage, const char* doc,
                 Ref ref) {
  Parameter p = base(section, key, "-", Kind::choice, stage, doc);
  p.choices = std::move(choices);
  p.get = [ref](const SeriesConfig& c) { return Value(std::string(ref(c))); };
  p.set = [ref](SeriesConfig& c, const Value& v) { ref(c) = std::get<std::string>(v); };
  return p;
}

std::vector<Parameter> make_table() {
  using C = SeriesConfig;
  const Stage S = Stage::sample, T = Stage::test, R = Stage::series;
  std::vector<Parameter> t;
  // [geometry]
  t.push_back(choice("geometry", "shape", {"cylinder", "square", "rectangle"}, S,
                     "the rings' cross-section: \"cylinder\" (box_radius; the paper's box), \"square\" (box_length) "
                     "or \"rectangle\" (box_length along the shear by box_width)",
                     [](auto& c) -> auto& { return c.box.shape; }));
  t.push_back(number("geometry", "box_radius", "m", open_closed(0, 1), S,
                     "cylinder: inner radius of both rings (lab box: 64 mm diameter)", [](auto& c) -> auto& { return c.box.box_radius; }));
  t.push_back(number("geometry", "box_length", "m", open_closed(0, 1), S,
                     "square and rectangle: inner side along the shear direction (square: both sides; BS 1377-7 60 or 100 mm)",
                     [](auto& c) -> auto& { return c.box.box_length; }));
  t.push_back(number("geometry", "box_width", "m", open_closed(0, 1), S,
                     "rectangle: inner side across the shear direction",
                     [](auto& c) -> auto& { return c.box.box_width; }));
  t.push_back(number("geometry", "ring_height", "m", open_closed(0, 1), S,
                     "height of each ring; the shear plane is at this height", [](auto& c) -> auto& { return c.box.ring_height; }));
  t.push_back(number("geometry", "rim_width", "m", open_closed(0, 1), S,
                     "width of the rim flanges around the rings at the shear plane (> shear_distance + 2 radius_max)",
                     [](auto& c) -> auto& { return c.box.rim_width; }));
  t.push_back(number("geometry", "disk_clearance", "m", open_closed(0, 1), S,
                     "gap between the loading disk and the rings (< radius_min)",
                     [](auto& c) -> auto& { return c.box.disk_clearance; }));
  t.push_back(choice("geometry", "disk_face", {"plate", "spheres"}, T,
                     "the loading disk's face: a smooth rigid plate (\"plate\"), or the plate faced with one hexagonal "
                     "layer of spheres that touch the soil as soil spheres do (\"spheres\": the paper's disk made of "
                     "spherical elements)",
                     [](auto& c) -> auto& { return c.box.disk_face; }));
  t.push_back(number("geometry", "disk_sphere_radius", "m", open_closed(0, 0.1), T,
                     "radius of the disk's face spheres (disk_face = \"spheres\"; < 6.46 radius_min, so that no "
                     "sphere passes between them)",
                     [](auto& c) -> auto& { return c.box.disk_sphere_radius; }));
  t.push_back(number("geometry", "sleeve_height", "m", open_closed(0, 1), S,
                     "upper-ring wall above the shear plane, holding the loose fill",
                     [](auto& c) -> auto& { return c.box.sleeve_height; }));
  // [particles]
  t.push_back(number("particles", "radius_min", "m", open_closed(0, 0.1), S, "smallest sphere radius",
                     [](auto& c) -> auto& { return c.box.radius_min; }));
  t.push_back(number("particles", "radius_max", "m", open_closed(0, 0.1), S, "largest sphere radius (>= radius_min)",
                     [](auto& c) -> auto& { return c.box.radius_max; }));
  t.push_back(choice("particles", "size_distribution", {"uniform_radius", "uniform_volume"}, S,
                     "radii uniform by number (\"uniform_radius\") or by volume (\"uniform_volume\")",
                     [](auto& c) -> auto& { return c.box.size_distribution; }));
  t.push_back(number("particles", "fill_porosity", "-", {0.2, 0.9, true, true}, S,
                     "spheres are generated until their volume is (1 - this) x both rings (paper: 0.415)",
                     [](auto& c) -> auto& { return c.box.fill_porosity; }));
  t.push_back(number("particles", "fill_height", "m", open_closed(0, 2), S,
                     "the loose fill is placed between the base and this height",
                     [](auto& c) -> auto& { return c.box.fill_height; }));
  t.push_back(choice("particles", "preparation", {"gravity_fill", "frictionless_deposition"}, S,
                     "how the fill becomes a bed: settled with the test's friction (\"gravity_fill\"), or deposited "
                     "and settled without friction, topped up until both rings hold fill_porosity, then friction restored "
                     "and settled again (\"frictionless_deposition\": the dense bed of the paper's porosity)",
                     [](auto& c) -> auto& { return c.box.preparation; }));
  t.push_back(integer("particles", "seed", 0, 4294967295.0, S, "packing seed", [](auto& c) -> auto& { return c.box.seed; }));
  // [material]: the Poisson ratio is read before the shear modulus, which sets E = 2 G (1 + nu).
  t.push_back(number("material", "poisson_ratio", "-", {-1.0, 0.5, true, true}, S, "Poisson's ratio nu (Table 1)",
                     [](auto& c) -> auto& { return c.box.soil.poisson_ratio; }));
  {
    Parameter g = base("material", "shear_modulus", "Pa", Kind::number, S, "shear modulus G (Table 1); E = 2 G (1 + nu)");
    g.lo = 0.0, g.hi = 1e12, g.lo_open = true;
    g.get = [](const C& c) { return Value(c.box.soil.shear_modulus()); };
    g.set = [](C& c, const Value& v) {
      c.box.soil.young_modulus = 2.0 * std::get<double>(v) * (1.0 + c.box.soil.poisson_ratio);
    };
    t.push_back(g);
  }
  t.push_back(number("material", "density", "kg/m^3", open_closed(0, 1e5), S, "particle density",
                     [](auto& c) -> auto& { return c.box.soil.density; }));
  // [contact]
  t.push_back(choice("contact", "law", law_names(), S, "registered contact law (shearbox verify --list-laws)",
                     [](auto& c) -> auto& { return c.box.law; }));
  t.push_back(number("contact", "restitution", "-", open_closed(0, 1), S, "coefficient of restitution e in (0, 1]",
                     [](auto& c) -> auto& { return c.box.restitution; }));
  t.push_back(number("contact", "friction_particle", "-", closed(0, 10), S, "ball-ball Coulomb coefficient",
                     [](auto& c) -> auto& { return c.box.friction_particle; }));
  t.push_back(number("contact", "friction_wall", "-", closed(0, 10), S, "ball-wall Coulomb coefficient",
                     [](auto& c) -> auto& { return c.box.friction_wall; }));
  {
    Parameter p = base("contact", "tensile_damping", "-", Kind::choice, S,
                       "damping force while the spheres separate: \"keep\" (EDEM) or \"clip\" (never attractive)");
    p.choices = {"keep", "clip"};
    p.get = [](const C& c) { return Value(std::string(c.box.tensile == TensileDamping::clip ? "clip" : "keep")); };
    p.set = [](C& c, const Value& v) {
      c.box.tensile = std::get<std::string>(v) == "clip" ? TensileDamping::clip : TensileDamping::keep;
    };
    t.push_back(p);
  }
  // [bonds]
  t.push_back(boolean("bonds", "enabled", S, "bond the sample (false: a cohesionless soil)",
                      [](auto& c) -> auto& { return c.box.bonds_enabled; }));
  t.push_back(choice("bonds", "stage", {"after_settling", "after_consolidation"}, S,
                     "when the bonds form: \"after_settling\" or \"after_consolidation\" (after the normal load)",
                     [](auto& c) -> auto& { return c.box.bond_stage; }));
  t.push_back(number("bonds", "contact_radius_factor", "-", closed(1, 10), S,
                     "R_contact / R (Table 1: 4/3; the text says 1.3)",
                     [](auto& c) -> auto& { return c.box.contact_radius_factor; }));
  t.push_back(number("bonds", "radius", "m", open_closed(0, 10), S,
                     "bond radius R_B (absolute), or a multiple of the smaller radius if radius_is_factor",
                     [](auto& c) -> auto& { return c.box.bond.radius; }));
  t.push_back(boolean("bonds", "radius_is_factor", S, "bonds.radius is a multiple of the smaller sphere's radius",
                      [](auto& c) -> auto& { return c.box.bond.radius_is_factor; }));
  t.push_back(number("bonds", "normal_stiffness", "N/m^3", positive, S, "normal stiffness per unit area S_n^B",
                     [](auto& c) -> auto& { return c.box.bond.normal_stiffness; }));
  t.push_back(number("bonds", "shear_stiffness", "N/m^3", positive, S, "shear stiffness per unit area S_t^B",
                     [](auto& c) -> auto& { return c.box.bond.shear_stiffness; }));
  t.push_back(number("bonds", "normal_strength", "Pa", positive, S, "critical normal stress sigma_c",
                     [](auto& c) -> auto& { return c.box.bond.normal_strength; }));
  t.push_back(number("bonds", "shear_strength", "Pa", positive, S, "critical shear stress tau_c",
                     [](auto& c) -> auto& { return c.box.bond.shear_strength; }));
  // [protocol]
  t.push_back(number("protocol", "dt", "s", open_closed(0, 1), S,
                     "time step (the paper's 1e-5 s; at most 0.2 x the Rayleigh time)", [](auto& c) -> auto& { return c.box.dt; }));
  t.push_back(number("protocol", "test_dt", "s", closed(0, 1), T,
                     "time step of the loading and the shear (0 = protocol.dt; at most 0.2 x the Rayleigh time)",
                     [](auto& c) -> auto& { return c.box.test_dt; }));
  t.push_back(choice("protocol", "profile", {"paper", "fast"}, T,
                     "the loading and the shear: the keys as given (\"paper\"), or \"fast\": the step 0.125 x min(the "
                     "Rayleigh time, the bonds' sqrt(m/k)) and the shear up to 4 x faster while the inertial number "
                     "stays <= 2.5e-4, records at the same displacements (test_dt must stay 0; docs/theory.md)",
                     [](auto& c) -> auto& { return c.box.protocol_profile; }));
  t.push_back(number("protocol", "settle_speed", "m/s", open_closed(0, 10), S,
                     "settled when the largest particle speed is below this", [](auto& c) -> auto& { return c.box.settle_speed; }));
  t.push_back(number("protocol", "settle_time_max", "s", open_closed(0, 1000), S, "cap of gravity-only settling",
                     [](auto& c) -> auto& { return c.box.settle_time_max; }));
  t.push_back(number("protocol", "settle_damping", "1/s", closed(0, 1e6), S,
                     "explicit damped phase after the cap if not settled (0 = none); reported",
                     [](auto& c) -> auto& { return c.box.settle_damping; }));
  t.push_back(number("protocol", "settle_damping_time_max", "s", closed(0, 1000), S, "cap of the damped phase",
                     [](auto& c) -> auto& { return c.box.settle_damping_time_max; }));
  t.push_back(number("protocol", "settle_shear_modulus", "Pa", closed(0, 1e12), S,
                     "G while filling and settling (0 = material.shear_modulus; calibrate uses the base G)",
                     [](auto& c) -> auto& { return c.box.settle_shear_modulus; }));
  t.push_back(number("protocol", "max_overlap_fraction", "-", open_closed(0, 2), T,
                     "guard: stop a test when an overlap exceeds this x the smaller radius",
                     [](auto& c) -> auto& { return c.box.max_overlap_fraction; }));
  t.push_back(number("protocol", "disk_mass", "kg", open_closed(0, 1000), T,
                     "loading disk (its weight is not added to the load)", [](auto& c) -> auto& { return c.box.disk_mass; }));
  t.push_back(number("protocol", "load_ramp_time", "s", closed(0, 100), T, "the normal load rises linearly over this time",
                     [](auto& c) -> auto& { return c.box.load_ramp_time; }));
  t.push_back(number("protocol", "load_hold_time", "s", closed(0, 100), T, "the full normal load is held this long before the shear",
                     [](auto& c) -> auto& { return c.box.load_hold_time; }));
  t.push_back(number("protocol", "shear_speed", "m/s", open_closed(0, 10), T, "upper-ring speed (10 x the lab rate of 0.083 mm/s)",
                     [](auto& c) -> auto& { return c.box.shear_speed; }));
  t.push_back(number("protocol", "shear_distance", "m", open_closed(0, 1), T, "upper-ring travel",
                     [](auto& c) -> auto& { return c.box.shear_distance; }));
  t.push_back(number("protocol", "record_interval", "s", open_closed(0, 100), T, "time-series sampling",
                     [](auto& c) -> auto& { return c.box.record_interval; }));
  t.push_back(boolean("protocol", "disk_moves_with_ring", T, "the loading disk moves with the upper ring (else held in x by the frame)",
                      [](auto& c) -> auto& { return c.box.disk_moves_with_ring; }));
  // [extensions]
  t.push_back(number("extensions", "machine_compliance", "N/m", closed(0, 1e15), T,
                     "stiffness k of the shear load train; recorded displacement = ring's + F/k (0 = rigid)",
                     [](auto& c) -> auto& { return c.box.extensions.machine_compliance; }));
  t.push_back(number("extensions", "seating_offset", "m", closed(0, 1), T,
                     "slack d0 before the ring engages; recorded displacement = ring's + d0",
                     [](auto& c) -> auto& { return c.box.extensions.seating_offset; }));
  t.push_back(number("extensions", "rolling_resistance", "-", fraction, S,
                     "mu_r, rolling-resistance torque between particles from the fill on (Ai et al. 2011 type A)",
                     [](auto& c) -> auto& { return c.box.extensions.rolling_resistance; }));
  t.push_back(number("extensions", "wall_rolling_resistance", "-", fraction, S,
                     "mu_r, the same torque between a particle and the rig's walls (rings, disk, base)",
                     [](auto& c) -> auto& { return c.box.extensions.wall_rolling_resistance; }));
  t.push_back(number("extensions", "box_friction", "-", fraction, T,
                     "ring-on-ring friction: recorded force = ring's + mu_b x normal load once moving",
                     [](auto& c) -> auto& { return c.box.extensions.box_friction; }));
  // [series]
  {
    Parameter p = base("series", "normal_loads", "N", Kind::number_list, R, "normal loads, distinct");
    p.lo = 0.0, p.hi = 1e7, p.lo_open = true;
    p.get = [](const C& c) { return Value(c.normal_loads); };
    p.set = [](C& c, const Value& v) { c.normal_loads = std::get<std::vector<double>>(v); };
    t.push_back(p);
  }
  {
    // Laboratories give the normal stress; it becomes a load on the shear area (series.area) as the file is
    // read (io/shear_config.cpp), and the resolved configuration keeps the loads it made.
    Parameter p = base("series", "normal_stresses", "kPa", Kind::number_list, R,
                       "normal stresses on the shear area (series.area), instead of series.normal_loads: each becomes "
                       "the load stress x area; the resolved configuration keeps the loads and an empty array here");
    p.lo = 0.0, p.hi = 1e5, p.lo_open = true, p.empty_allowed = true;
    p.get = [](const C& c) { return Value(c.normal_stresses); };
    p.set = [](C& c, const Value& v) { c.normal_stresses = std::get<std::vector<double>>(v); };
    t.push_back(p);
  }
  t.push_back(integer("series", "seeds", 1, 100, R, "packings per load: seed, seed + 1, ...", [](auto& c) -> auto& { return c.seeds; }));
  {
    // A square or rectangular box has one shear area, its section: the key reads "box" for these shapes.
    Parameter p = choice("series", "area", {"d64", "d60", "box"}, R,
                         "Mohr-Coulomb shear area: \"d64\" (the stated box), \"d60\" (what the paper's Table 3 implies) or "
                         "\"box\" (the box's section, pi box_radius^2; a square or rectangle always uses its section, its sides' "
                         "product: \"d64\" becomes \"box\" and \"d60\" is refused)",
                         [](auto& c) -> auto& { return c.area; });
    p.get = [](const C& c) { return Value(c.box.shape == "cylinder" ? c.area : std::string("box")); };
    t.push_back(p);
  }
  t.push_back(integer("series", "peak_window", 1, 1000, R, "records in the centred moving average that defines the primary peak",
                      [](auto& c) -> auto& { return c.peak_window; }));
  t.push_back(integer("series", "threads", 1, 64, R, "threads in all: tests run in parallel, one thread each",
                      [](auto& c) -> auto& { return c.threads; }));
  // [output]
  t.push_back(number("output", "vtk_interval", "s", closed(0, 1000), R,
                     "VTK snapshots (particles, bonds, walls; .pvd series) every this many seconds of simulated time; 0 = none",
                     [](auto& c) -> auto& { return c.vtk_interval; }));
  t.push_back(choice("output", "vtk_phases", {"shear", "load_and_shear", "all"}, R,
                     "phases with VTK frames: \"shear\", \"load_and_shear\" (the loading too, at negative times "
                     "before the shear) or \"all\" (the settling of each prepared sample too, in samples/)",
                     [](auto& c) -> auto& { return c.vtk_phases; }));
  t.push_back(choice("output", "figure_axes", {"force", "stress"}, R,
                     "figures in forces [N] (\"force\") or in stresses on the Mohr-Coulomb area [kPa] (\"stress\")",
                     [](auto& c) -> auto& { return c.figure_axes; }));
  return t;
}

std::string bracket(const Parameter& p) {
  auto end = [&](double v) {
    if (std::isinf(v)) return std::string(v > 0 ? "inf" : "-inf");
    return p.kind == Kind::integer ? format_value(p, Value(v)) : format_number(v);
  };
  return (p.lo_open ? "(" : "[") + end(p.lo) + ", " + end(p.hi) + (p.hi_open ? ")" : "]");
}
bool within(const Parameter& p, double x) {
  if (!std::isfinite(x)) return false;
  return (p.lo_open ? x > p.lo : x >= p.lo) && (p.hi_open ? x < p.hi : x <= p.hi);
}
}  // namespace

std::string Parameter::allowed() const {
  const std::string u = unit == "-" ? "" : " [" + unit + "]";
  switch (kind) {
    case Kind::number: return "a finite number in " + bracket(*this) + u;
    case Kind::integer: return "a whole number in " + bracket(*this);
    case Kind::boolean: return "true or false";
    case Kind::choice: {
      std::string s = "one of: ";
      for (std::size_t k = 0; k < choices.size(); ++k) s += (k ? ", " : "") + choices[k];
      return s;
    }
    case Kind::number_list:
      return std::string(empty_allowed ? "an array (empty: not used)" : "a non-empty array") + " of distinct finite numbers in " +
             bracket(*this) + u;
  }
  return "";
}

std::string Parameter::refuse(const Value& v) const {
  switch (kind) {
    case Kind::number:
      return within(*this, std::get<double>(v)) ? "" : "must be " + allowed();
    case Kind::integer: {
      const double x = std::get<double>(v);
      return within(*this, x) && x == std::floor(x) ? "" : "must be " + allowed();
    }
    case Kind::boolean: return "";
    case Kind::choice: {
      for (const auto& c : choices)
        if (c == std::get<std::string>(v)) return "";
      return "must be " + allowed();
    }
    case Kind::number_list: {
      const auto& a = std::get<std::vector<double>>(v);
      if (a.empty() && !empty_allowed) return "must be " + allowed();
      for (std::size_t k = 0; k < a.size(); ++k) {
        if (!within(*this, a[k])) return "entry " + format_number(a[k]) + " must be " + allowed();
        for (std::size_t m = 0; m < k; ++m)
          if (a[m] == a[k]) return "entry " + format_number(a[k]) + " appears twice; each load is one test";
      }
      return "";
    }
  }
  return "";
}

const std::vector<Parameter>& parameters() {
  static const std::vector<Parameter> table = make_table();
  return table;
}

const std::vector<std::string>& sections() {
  static const std::vector<std::string> s = [] {
    std::vector<std::string> out;
    for (const auto& p : parameters())
      if (out.empty() || out.back() != p.section) out.push_back(p.section);
    return out;
  }();
  return s;
}

const Parameter* find_parameter(const std::string& dotted_key) {
  for (const auto& p : parameters())
    if (p.name() == dotted_key) return &p;
  return nullptr;
}

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest form that reads back to the same bits
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string format_value(const Parameter& p, const Value& v) {
  switch (p.kind) {
    case Kind::number: return format_number(std::get<double>(v));
    case Kind::integer: {
      std::ostringstream o;
      o.precision(17);
      o << std::get<double>(v);
      return o.str();
    }
    case Kind::boolean: return std::get<bool>(v) ? "true" : "false";
    case Kind::choice: return "\"" + std::get<std::string>(v) + "\"";
    case Kind::number_list: {
      std::string s = "[";
      const auto& a = std::get<std::vector<double>>(v);
      for (std::size_t k = 0; k < a.size(); ++k) s += (k ? ", " : "") + format_number(a[k]);
      return s + "]";
    }
  }
  return "";
}

std::vector<std::string> differing_keys(const SeriesConfig& a, const SeriesConfig& b, const std::vector<Stage>& stages) {
  std::vector<std::string> out;
  for (const auto& p : parameters()) {
    bool wanted = stages.empty();
    for (Stage s : stages) wanted = wanted || s == p.stage;
    if (!wanted) continue;
    const std::string va = format_value(p, p.get(a)), vb = format_value(p, p.get(b));
    if (va != vb) out.push_back(p.name() + " = " + va + " (here " + vb + ")");
  }
  return out;
}

std::string parameters_markdown() {
  const SeriesConfig defaults;
  std::ostringstream o;
  o << "# Configuration reference\n\n"
    << "Every key of the shear-box TOML file (`shearbox series --config FILE`, `--set section.key=value`), generated\n"
    << "from the parameter table in `model/io/parameters.cpp` by `shearbox config --reference`. *Shapes* says what\n"
    << "the key acts on: `sample` keys make the settled, bonded sample (a saved sample given with `--sample` must\n"
    << "have the same ones), `test` keys act in each shear test, `series` keys in the analysis and outputs.\n"
    << "Defaults are the paper's parameters (Kotrocz & Kerenyi 2016, Table 1).\n";
  const char* stage_name[] = {"sample", "test", "series"};
  for (const auto& s : sections()) {
    o << "\n## [" << s << "]\n\n| key | default | unit | allowed | shapes | meaning |\n|---|---|---|---|---|---|\n";
    for (const auto& p : parameters())
      if (p.section == s)
        o << "| `" << p.key << "` | `" << format_value(p, p.get(defaults)) << "` | " << p.unit << " | " << p.allowed()
          << " | " << stage_name[static_cast<int>(p.stage)] << " | " << p.doc << " |\n";
  }
  return o.str();
}

}  // namespace dem::io

#include "io/state_codec.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "contact/registry.hpp"
#include "io/shear_config.hpp"

namespace dem::io {

namespace {
constexpr char magic[] = "SHEARBOX-SAMPLE";
constexpr char test_magic[] = "SHEARBOX-TEST\0\0";  // same length as the sample's
// 2: the energy audit; 3: a header with the payload's size and CRC-32 and the configuration's CRC-32,
// and the rolling-resistance setting (a reloaded sample had lost it).
// 4: the sample report and the bond breaks field by field (no padding bytes in the file), the report
// with the porosity in the rings and the settling after friction is restored.
// 5: rolling resistance is the pair materials' (sphere-sphere and sphere-wall), not a setting.
// 6: the box's shape (cylinder, square, rectangle) and rectangular walls.
constexpr std::uint32_t version = 7;

std::uint32_t crc32_of(const char* data, std::size_t n) {
  uLong crc = crc32(0L, Z_NULL, 0);
  while (n > 0) {  // zlib takes at most uInt bytes a call
    const uInt chunk = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data), chunk);
    data += chunk;
    n -= chunk;
  }
  return static_cast<std::uint32_t>(crc);
}
std::string hex(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "%08x", v);
  return b;
}

// Types stored as their bytes: trivially copyable ones, and the fixed-size Eigen vector (three doubles,
// no alignment padding: Vec3 is declared DontAlign) and the plain structs built from it.
template <class T>
constexpr bool bitwise = std::is_trivially_copyable_v<T> || std::is_same_v<T, Vec3> || std::is_same_v<T, ContactHistory> ||
                         std::is_same_v<T, ShearRecord>;
static_assert(sizeof(Vec3) == 3 * sizeof(double));

struct Writer {
  std::ostringstream o;
  template <class T>
  void pod(const T& v) {
    static_assert(bitwise<T>);
    o.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    static_assert(bitwise<T>);
    pod<std::uint64_t>(v.size());
    if (!v.empty()) o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    o.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
};

struct Reader {
  std::string data;
  std::size_t at = 0;
  std::string path;
  void need(std::size_t n) {
    if (at + n > data.size()) throw std::runtime_error(path + ": truncated or corrupt sample file");
  }
  template <class T>
  T pod() {
    static_assert(bitwise<T>);
    need(sizeof(T));
    T v;
    std::memcpy(static_cast<void*>(&v), data.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> vec() {
    const auto n = pod<std::uint64_t>();
    if (n > (data.size() - at) / std::max<std::size_t>(1, sizeof(T))) throw std::runtime_error(path + ": corrupt array size");
    static_assert(bitwise<T>);
    std::vector<T> v(n);
    if (n) std::memcpy(static_cast<void*>(v.data()), data.data() + at, n * sizeof(T));
    at += n * sizeof(T);
    return v;
  }
  std::string str() {
    const auto n = pod<std::uint64_t>();
    need(n);
    std::string s = data.substr(at, n);
    at += n;
    return s;
  }
};
// Bond breaks, field by field (the struct has padding after its failure mode).
void write_breaks(Writer& w, const std::vector<BondBreak>& v) {
  w.pod<std::uint64_t>(v.size());
  for (const BondBreak& b : v) {
    w.pod(b.time);
    w.pod(b.i);
    w.pod(b.j);
    w.pod(b.mode);
    w.pod(b.sigma);
    w.pod(b.tau);
    w.pod(b.position);
  }
}
std::vector<BondBreak> read_breaks(Reader& r) {
  const auto n = r.pod<std::uint64_t>();
  constexpr std::size_t bytes = 8 + 4 + 4 + 1 + 8 + 8 + 24;
  if (n > (r.data.size() - r.at) / bytes) throw std::runtime_error(r.path + ": corrupt array size");
  std::vector<BondBreak> v(n);
  for (BondBreak& b : v) {
    b.time = r.pod<double>();
    b.i = r.pod<std::uint32_t>();
    b.j = r.pod<std::uint32_t>();
    b.mode = r.pod<BondFailure>();
    if (static_cast<std::uint8_t>(b.mode) > static_cast<std::uint8_t>(BondFailure::shear_twist))
      throw std::runtime_error(r.path + ": corrupt bond break");
    b.sigma = r.pod<double>();
    b.tau = r.pod<double>();
    b.position = r.pod<Vec3>();
  }
  return v;
}
// The sample report, field by field: its bools would leave padding bytes of no defined value in the file.
void write_report(Writer& w, const SampleReport& r) {
  w.pod(r.particles);
  for (double v : {r.solid_volume_m3, r.bed_height_m, r.porosity, r.porosity_in_rings, r.porosity_lower_ring, r.settle_time_s, r.damped_time_s,
                   r.final_max_speed, r.friction_restored_settle_s})
    w.pod(v);
  w.pod(r.settled_by_gravity);
  w.pod(r.settled);
  w.pod(r.bonds_formed);
  w.pod(r.top_ups);
}
SampleReport read_report(Reader& r) {
  SampleReport s;
  s.particles = r.pod<std::size_t>();
  for (double* v : {&s.solid_volume_m3, &s.bed_height_m, &s.porosity, &s.porosity_in_rings, &s.porosity_lower_ring, &s.settle_time_s,
                    &s.damped_time_s, &s.final_max_speed, &s.friction_restored_settle_s})
    *v = r.pod<double>();
  s.settled_by_gravity = r.pod<bool>();
  s.settled = r.pod<bool>();
  s.bonds_formed = r.pod<std::size_t>();
  s.top_ups = r.pod<std::size_t>();
  return s;
}
}  // namespace

struct StateCodec {
  static void write(Writer& w, const System& s) {
    w.pod(s.settings.dt);
    w.pod(s.settings.gravity);
    w.pod(s.settings.skin);
    w.pod(s.settings.viscous_damping);
    w.pod(s.settings.particle_contacts);
    w.pod(s.settings.wall_merge_angle_deg);
    w.pod(s.settings.guard_interval);
    w.pod(s.settings.max_overlap_fraction);
    w.pod(s.settings.allow_large_dt);
    w.pod(s.settings.max_energy_gain);
    w.pod(s.time);
    w.pod(s.steps);
    w.str(std::string(law_name(s.law)));
    w.pod(std::visit([](const auto& l) { return l.tensile; }, s.law));
    const int nm = s.materials.size();
    w.pod(nm);
    for (int a = 0; a < nm; ++a) {
      const Material& m = s.materials.material(a);
      w.str(m.name);
      w.pod(m.young_modulus);
      w.pod(m.poisson_ratio);
      w.pod(m.density);
    }
    for (int a = 0; a < nm; ++a)
      for (int b = 0; b < nm; ++b) w.pod(s.materials.pair_material(a, b));
    const Particles& p = s.particles;
    for (const auto* v : {&p.x, &p.v, &p.w, &p.f, &p.t, &p.f_ext, &p.t_ext}) w.vec(*v);
    for (const auto* v : {&p.radius, &p.contact_radius, &p.mass, &p.inv_mass, &p.inv_inertia}) w.vec(*v);
    w.vec(p.material);
    w.vec(p.motion);
    w.pod<std::uint64_t>(s.walls.size());
    for (const Wall& wl : s.walls) {
      w.str(wl.name);
      w.pod(wl.shape);
      w.pod(wl.origin);
      w.pod(wl.axis);
      w.pod(wl.r_inner);
      w.pod(wl.r_outer);
      w.pod(wl.height);
      w.pod(wl.u);
      for (double v : {wl.half_u, wl.half_v, wl.hole_u, wl.hole_v}) w.pod(v);
      w.pod(wl.velocity);
      w.pod(wl.material);
      w.pod(wl.force);
    }
    const BondStore& b = s.bonds;
    w.vec(b.pair);
    for (const auto* v : {&b.radius, &b.area, &b.polar, &b.kn, &b.kt, &b.sigma_c, &b.tau_c, &b.tension, &b.twist}) w.vec(*v);
    w.vec(b.shear);
    w.vec(b.bending);
    w.vec(b.intact);
    write_breaks(w, b.breaks);
    const NeighbourList& n = s.neighbours_;
    w.pod(n.skin);
    w.vec(n.pairs_);
    w.vec(n.previous_);
    w.vec(n.x_at_build_);
    w.pod(n.builds_);
    w.vec(s.wall_cand_start_);
    w.vec(s.wall_cand_);
    w.vec(s.wall_origin_at_build_);
    w.vec(s.history_);
    w.vec(s.pair_f_);
    w.vec(s.pair_ti_);
    w.vec(s.pair_tj_);
    w.vec(s.touching_);
    w.vec(s.wall_history_);
    w.vec(s.wall_f_);
    w.vec(s.wall_touching_);
    w.pod(s.initialised_);
    for (double v : {s.wall_work_, s.wall_work_abs_, s.energy_ref_, s.energy_scale_}) w.pod(v);
    w.pod(s.energy_ref_set_);
  }

  static void read(Reader& r, System& s) {
    s.settings.dt = r.pod<double>();
    s.settings.gravity = r.pod<Vec3>();
    s.settings.skin = r.pod<double>();
    s.settings.viscous_damping = r.pod<double>();
    s.settings.particle_contacts = r.pod<bool>();
    s.settings.wall_merge_angle_deg = r.pod<double>();
    s.settings.guard_interval = r.pod<std::uint64_t>();
    s.settings.max_overlap_fraction = r.pod<double>();
    s.settings.allow_large_dt = r.pod<bool>();
    s.settings.max_energy_gain = r.pod<double>();
    s.time = r.pod<double>();
    s.steps = r.pod<std::uint64_t>();
    const std::string law = r.str();
    const auto tensile = r.pod<TensileDamping>();
    const auto made = make_law(law, tensile);
    if (!made) throw std::runtime_error(r.path + ": the sample names an unknown contact law '" + law + "'");
    s.law = *made;
    const int nm = r.pod<int>();
    if (nm < 0 || nm > 1000) throw std::runtime_error(r.path + ": corrupt material count");
    for (int a = 0; a < nm; ++a) {
      Material m;
      m.name = r.str();
      m.young_modulus = r.pod<double>();
      m.poisson_ratio = r.pod<double>();
      m.density = r.pod<double>();
      s.materials.add(m);
    }
    for (int a = 0; a < nm; ++a)
      for (int b = 0; b < nm; ++b) {
        const auto in = r.pod<PairMaterial>();
        if (b >= a) s.materials.set_pair_material(a, b, in);
      }
    s.materials.finalise();
    Particles& p = s.particles;
    for (auto* v : {&p.x, &p.v, &p.w, &p.f, &p.t, &p.f_ext, &p.t_ext}) *v = r.vec<Vec3>();
    for (auto* v : {&p.radius, &p.contact_radius, &p.mass, &p.inv_mass, &p.inv_inertia}) *v = r.vec<double>();
    p.material = r.vec<int>();
    p.motion = r.vec<Motion>();
    const auto nw = r.pod<std::uint64_t>();
    if (nw > max_walls) throw std::runtime_error(r.path + ": corrupt wall count");
    s.walls.resize(nw);
    for (Wall& wl : s.walls) {
      wl.name = r.str();
      wl.shape = r.pod<WallShape>();
      wl.origin = r.pod<Vec3>();
      wl.axis = r.pod<Vec3>();
      wl.r_inner = r.pod<double>();
      wl.r_outer = r.pod<double>();
      wl.height = r.pod<double>();
      wl.u = r.pod<Vec3>();
      for (double* v : {&wl.half_u, &wl.half_v, &wl.hole_u, &wl.hole_v}) *v = r.pod<double>();
      wl.velocity = r.pod<Vec3>();
      wl.material = r.pod<int>();
      wl.force = r.pod<Vec3>();
    }
    BondStore& b = s.bonds;
    b.pair = r.vec<Pair>();
    for (auto* v : {&b.radius, &b.area, &b.polar, &b.kn, &b.kt, &b.sigma_c, &b.tau_c, &b.tension, &b.twist}) *v = r.vec<double>();
    b.shear = r.vec<Vec3>();
    b.bending = r.vec<Vec3>();
    b.intact = r.vec<std::uint8_t>();
    b.breaks = read_breaks(r);
    b.incidence.build(b.pair, p.size());
    NeighbourList& n = s.neighbours_;
    n.skin = r.pod<double>();
    n.pairs_ = r.vec<Pair>();
    n.previous_ = r.vec<Pair>();
    n.x_at_build_ = r.vec<Vec3>();
    n.builds_ = r.pod<std::uint64_t>();
    n.incidence_.build(n.pairs_, p.size());
    s.wall_cand_start_ = r.vec<std::uint32_t>();
    s.wall_cand_ = r.vec<std::uint32_t>();
    s.index_wall_candidates();
    s.wall_origin_at_build_ = r.vec<Vec3>();
    s.history_ = r.vec<ContactHistory>();
    s.pair_f_ = r.vec<Vec3>();
    s.pair_ti_ = r.vec<Vec3>();
    s.pair_tj_ = r.vec<Vec3>();
    s.touching_ = r.vec<std::uint8_t>();
    s.wall_history_ = r.vec<ContactHistory>();
    s.wall_f_ = r.vec<Vec3>();
    s.wall_touching_ = r.vec<std::uint8_t>();
    s.initialised_ = r.pod<bool>();
    for (double* v : {&s.wall_work_, &s.wall_work_abs_, &s.energy_ref_, &s.energy_scale_}) *v = r.pod<double>();
    s.energy_ref_set_ = r.pod<bool>();
  }
};

// The configuration of a shear box, field by field and bit for bit (a text round trip would not keep
// E, which the TOML gives through G). A field added to ShearBoxConfig changes its size: add it here.
static_assert(sizeof(ShearBoxConfig) == 632 && sizeof(Material) == 56 && sizeof(BondParams) == 48 &&
                  sizeof(ShearBoxConfig::Extensions) == 40,
              "ShearBoxConfig changed: encode and decode the new field in encode_config and decode_config");
namespace {
template <class F>
void each_number(ShearBoxConfig& c, F&& f) {  // every double of the configuration, in one fixed order
  for (double* v : {&c.box_radius, &c.box_length, &c.box_width, &c.ring_height, &c.rim_width, &c.disk_clearance, &c.disk_sphere_radius,
                    &c.sleeve_height, &c.radius_min, &c.radius_max, &c.contact_radius_factor, &c.fill_porosity,
                    &c.fill_height, &c.soil.young_modulus, &c.soil.poisson_ratio, &c.soil.density, &c.restitution,
                    &c.friction_particle, &c.friction_wall, &c.bond.normal_stiffness, &c.bond.shear_stiffness,
                    &c.bond.normal_strength, &c.bond.shear_strength, &c.bond.radius, &c.dt, &c.test_dt,
                    &c.settle_speed, &c.settle_time_max, &c.settle_damping, &c.settle_damping_time_max,
                    &c.settle_shear_modulus, &c.max_overlap_fraction, &c.disk_mass, &c.load_ramp_time,
                    &c.load_hold_time, &c.shear_speed, &c.shear_distance, &c.record_interval,
                    &c.extensions.machine_compliance, &c.extensions.seating_offset,
                    &c.extensions.rolling_resistance, &c.extensions.box_friction,
                    &c.extensions.wall_rolling_resistance})
    f(*v);
}
}  // namespace

std::string encode_config(const ShearBoxConfig& config) {
  ShearBoxConfig c = config;
  Writer w;
  for (const std::string* t : {&c.shape, &c.disk_face, &c.size_distribution, &c.preparation, &c.soil.name, &c.law, &c.bond_stage, &c.protocol_profile})
    w.str(*t);
  w.pod(c.seed);
  w.pod(c.tensile);
  w.pod(c.bonds_enabled);
  w.pod(c.bond.radius_is_factor);
  w.pod(c.disk_moves_with_ring);
  each_number(c, [&](double& v) { w.pod(v); });
  return w.o.str();
}

ShearBoxConfig decode_config(std::string bytes, const std::string& origin) {
  Reader r;
  r.data = std::move(bytes);
  r.path = origin;
  ShearBoxConfig c;
  for (std::string* t : {&c.shape, &c.disk_face, &c.size_distribution, &c.preparation, &c.soil.name, &c.law, &c.bond_stage, &c.protocol_profile})
    *t = r.str();
  c.seed = r.pod<unsigned>();
  c.tensile = r.pod<TensileDamping>();
  c.bonds_enabled = r.pod<bool>();
  c.bond.radius_is_factor = r.pod<bool>();
  c.disk_moves_with_ring = r.pod<bool>();
  each_number(c, [&](double& v) { v = r.pod<double>(); });
  if (r.at != r.data.size()) throw std::runtime_error(origin + ": trailing bytes after the configuration");
  return c;
}

namespace {
// Layout of a framed state: magic (16 bytes) | version (u32) | payload size (u64) | payload CRC-32 (u32) |
// configuration CRC-32 (u32) | payload (the configuration text first, then the state).
std::string framed(const char* file_magic, const std::string& config_text, const Writer& body) {
  const std::string payload = body.o.str();
  Writer w;
  w.o.write(file_magic, sizeof magic);
  w.pod(version);
  w.pod<std::uint64_t>(payload.size());
  w.pod(crc32_of(payload.data(), payload.size()));
  w.pod(crc32_of(config_text.data(), config_text.size()));
  w.o.write(payload.data(), static_cast<std::streamsize>(payload.size()));
  return w.o.str();
}
}  // namespace

std::string encode_sample(const Sample& sample, const std::string& config_text) {
  Writer w;
  w.str(config_text);
  write_report(w, sample.report);
  StateCodec::write(w, sample.system);
  return framed(magic, config_text, w);
}
void save_sample(const std::string& path, const Sample& sample, const std::string& config_text) {
  write_atomic(path, encode_sample(sample, config_text));
}

namespace {
std::string read_file(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read the " + std::string(what) + " file " + path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
// path: where the bytes came from (a file, or a message), for the messages.
Reader open_state(std::string bytes, const std::string& path, const char* expected_magic, const char* what) {
  Reader r;
  r.path = path;
  r.data = std::move(bytes);
  r.need(sizeof magic);
  if (std::memcmp(r.data.data(), expected_magic, sizeof magic) != 0)
    throw std::runtime_error(path + " is not a shearbox " + what + " file");
  r.at = sizeof magic;
  if (const auto v = r.pod<std::uint32_t>(); v != version)
    throw std::runtime_error(path + ": " + what + " file version " + std::to_string(v) + ", this build reads version " +
                             std::to_string(version) + " (make the file again with this build)");
  const auto size = r.pod<std::uint64_t>();
  const auto crc = r.pod<std::uint32_t>();
  const auto config_crc = r.pod<std::uint32_t>();
  if (size != r.data.size() - (r.at + 0))
    throw std::runtime_error(path + ": corrupt " + what + " file: its header gives a payload of " + std::to_string(size) +
                             " bytes, the file holds " + std::to_string(r.data.size() - r.at) + " (truncated or damaged)");
  if (const auto actual = crc32_of(r.data.data() + r.at, r.data.size() - r.at); actual != crc)
    throw std::runtime_error(path + ": corrupt " + what + " file: the payload's CRC-32 is " + hex(actual) +
                             ", its header says " + hex(crc) + " (the file was damaged after it was written)");
  const std::size_t payload_at = r.at;
  const std::string cfg = r.str();
  if (crc32_of(cfg.data(), cfg.size()) != config_crc)
    throw std::runtime_error(path + ": corrupt " + what + " file: its configuration does not match the header's hash");
  r.at = payload_at;
  return r;
}
}  // namespace

Sample load_sample(const std::string& path, std::string* config_text) {
  return decode_sample(read_file(path, "sample"), path, config_text);
}
Sample decode_sample(std::string bytes, const std::string& origin, std::string* config_text) {
  const std::string& path = origin;
  Reader r = open_state(std::move(bytes), origin, magic, "sample");
  Sample s;
  const std::string cfg = r.str();
  if (config_text) *config_text = cfg;
  s.report = read_report(r);
  StateCodec::read(r, s.system);
  if (r.at != r.data.size()) throw std::runtime_error(path + ": trailing bytes after the sample");
  return s;
}

void save_shear_state(const std::string& path, const ShearTestState& st, const std::string& config_text) {
  write_atomic(path, encode_shear_state(st, config_text));
}
std::string encode_shear_state(const ShearTestState& st, const std::string& config_text) {
  Writer w;
  w.str(config_text);
  for (double v : {st.normal_load_N, st.disk_vz, st.x0, st.z0, st.t_start, st.normal_sum}) w.pod(v);
  w.pod(st.phase);
  w.pod(st.step);
  w.pod(st.breaks_before);
  const ShearResult& res = st.result;
  for (double v : {res.normal_load_N, res.bed_height_loaded_m, res.mean_normal_force_N, res.max_overlap_ratio}) w.pod(v);
  for (std::size_t v : {res.bonds_at_shear_start, res.bonds_crossing_plane, res.bonds_formed_at_load, res.max_escaped})
    w.pod<std::uint64_t>(v);
  w.vec(res.records);
  write_breaks(w, res.breaks);
  StateCodec::write(w, st.system);
  return framed(test_magic, config_text, w);
}

ShearTestState load_shear_state(const std::string& path, std::string* config_text) {
  return decode_shear_state(read_file(path, "shear-test checkpoint"), path, config_text);
}
ShearTestState decode_shear_state(std::string bytes, const std::string& origin, std::string* config_text) {
  const std::string& path = origin;
  Reader r = open_state(std::move(bytes), origin, test_magic, "shear-test checkpoint");
  ShearTestState st;
  const std::string cfg = r.str();
  if (config_text) *config_text = cfg;
  for (double* v : {&st.normal_load_N, &st.disk_vz, &st.x0, &st.z0, &st.t_start, &st.normal_sum}) *v = r.pod<double>();
  const auto phase = r.pod<std::uint8_t>();
  if (phase > static_cast<std::uint8_t>(ShearTestState::Phase::done)) throw std::runtime_error(path + ": corrupt phase");
  st.phase = static_cast<ShearTestState::Phase>(phase);
  st.step = r.pod<std::uint64_t>();
  st.breaks_before = r.pod<std::uint64_t>();
  ShearResult& res = st.result;
  for (double* v : {&res.normal_load_N, &res.bed_height_loaded_m, &res.mean_normal_force_N, &res.max_overlap_ratio})
    *v = r.pod<double>();
  for (std::size_t* v : {&res.bonds_at_shear_start, &res.bonds_crossing_plane, &res.bonds_formed_at_load, &res.max_escaped})
    *v = r.pod<std::uint64_t>();
  res.records = r.vec<ShearRecord>();
  res.breaks = read_breaks(r);
  StateCodec::read(r, st.system);
  if (r.at != r.data.size()) throw std::runtime_error(path + ": trailing bytes after the checkpoint");
  if (st.breaks_before > st.system.bonds.breaks.size()) throw std::runtime_error(path + ": corrupt break count");
  return st;
}

}  // namespace dem::io

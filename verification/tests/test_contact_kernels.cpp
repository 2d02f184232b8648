// The SIMD contact kernels (model/contact/contact_kernel.hpp) against the scalar pass of the other laws
// (integrate/contact_pass.hpp: the contact state, the registered law's own evaluate, the torques), between
// spheres and at walls. Every kernel this processor runs, for both Hertz-Mindlin laws and both
// tensile-damping options, must give the scalar passes' bits for the history, the force, the torques and
// the touching flags, however the contacts are split into blocks. It kills a reordered or fused operation (a different rounding), a branch of
// the law turned into the wrong select (sliding, tensile clip, rolling on or off), a lane that reads or
// writes another pair's data, a partial batch, and a contact that ends without clearing its slots.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>

#include "contact/contact_kernel.hpp"
#include "contact/hertz_mindlin.hpp"
#include "integrate/contact_pass.hpp"
#include "materials/materials.hpp"

namespace {

using dem::Vec3;

struct Case {
  std::vector<Vec3> x, v, w, vp, wp;
  std::vector<double> radius, inv_mass;
  std::vector<int> material;
  std::vector<std::uint32_t> pair;  // i, j
  dem::MaterialTable materials;
  std::vector<Vec3> history, f, ti, tj;
  std::vector<std::uint8_t> touching;
};

// 1201 spheres in chains, each touching or missing its neighbour by up to 2 % of their reach; pairs of
// first and second neighbours (2399, not a multiple of any batch width), two materials in three pair
// tables (rolling resistance on in two). Some neighbours are both at rest (no rolling: a zero relative
// spin), some spheres move fast (separating contacts whose damping outweighs the elastic force: tensile),
// some pairs spin about their axis only; one stretch of the chain lies and moves in a plane (components
// that are exactly zero, of either sign, through every operation; that a negation flips the sign of a
// zero as the scalar law does is caught by the bond kernels' test, which shares the lanes' negation),
// and some pairs lie exactly along x with a history along x (projected to exactly zero). The histories range from none to sliding, and the touching flags of pairs apart are set
// at random (contacts that end now).
Case make_case(dem::TangentialSpring spring) {
  Case c;
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(-1.0, 1.0), r(0.0012, 0.0023), one(0.0, 1.0);
  dem::Material soil{"soil", 1e8, 0.3, 2600.0}, grit{"grit", 4e8, 0.2, 2200.0};
  const int m0 = c.materials.add(soil), m1 = c.materials.add(grit);
  c.materials.set_pair_material(m0, m0, {0.5, 0.5, 0.1});
  c.materials.set_pair_material(m0, m1, {0.3, 0.3, 0.0});
  c.materials.set_pair_material(m1, m1, {0.7, 0.8, 0.05});
  c.materials.finalise();
  const std::size_t n = 1201;
  Vec3 at(0.0, 0.0, 0.0);
  auto planar = [](std::size_t k) { return k >= 600 && k < 680; };
  auto along_x = [](std::size_t k) { return k % 37 == 5; };  // sphere k + 1 lies exactly along x from k
  for (std::size_t k = 0; k < n; ++k) {
    const double rad = r(rng);
    if (k > 0) {
      Vec3 dir = Vec3(u(rng), u(rng), u(rng)).normalized();
      if (planar(k)) dir = Vec3(u(rng), u(rng), 0.0).normalized();
      if (along_x(k - 1)) dir = Vec3(1.0, 0.0, 0.0);
      at += dir * (c.radius.back() + rad) * (1.0 + 0.02 * u(rng));
    }
    c.x.push_back(at);
    c.radius.push_back(rad);
    c.material.push_back(one(rng) < 0.6 ? m0 : m1);
    const double rho = c.material.back() == m0 ? 2600.0 : 2200.0;
    c.inv_mass.push_back(1.0 / (rho * 4.0 / 3.0 * 3.141592653589793 * rad * rad * rad));
    const double speed = k % 7 == 3 ? 1.0 : 0.01;
    c.v.push_back(speed * Vec3(u(rng), u(rng), u(rng)));
    c.w.push_back(5.0 * Vec3(u(rng), u(rng), u(rng)));
    c.vp.push_back(c.v.back() + 1e-4 * Vec3(u(rng), u(rng), u(rng)));
    c.wp.push_back(c.w.back() + 0.1 * Vec3(u(rng), u(rng), u(rng)));
    if (planar(k)) {
      c.v.back().z() = c.vp.back().z() = 0.0;
      c.w.back().x() = c.w.back().y() = c.wp.back().x() = c.wp.back().y() = 0.0;
    }
    if (k % 11 == 4 || k % 11 == 5) c.v.back() = c.w.back() = c.vp.back() = c.wp.back() = Vec3::Zero();
  }
  for (std::size_t k = 0; k + 1 < n; ++k)
    if (k % 13 == 6 && k % 11 != 4 && k % 11 != 5 && (k + 1) % 11 != 4 && (k + 1) % 11 != 5 && !planar(k) &&
        !planar(k + 1)) {  // spins about the pair's axis only
      const Vec3 axis = (c.x[k + 1] - c.x[k]).normalized();
      c.w[k] = c.wp[k] = 3.0 * axis;
      c.w[k + 1] = c.wp[k + 1] = -2.0 * axis;
    }
  for (std::size_t k = 0; k + 1 < n; ++k) {
    c.pair.insert(c.pair.end(), {std::uint32_t(k), std::uint32_t(k + 1)});
    if (k + 2 < n) c.pair.insert(c.pair.end(), {std::uint32_t(k), std::uint32_t(k + 2)});
  }
  const std::size_t np = c.pair.size() / 2;
  c.history.assign(np, Vec3::Zero());
  c.f.assign(np, Vec3::Zero());
  c.ti.assign(np, Vec3::Zero());
  c.tj.assign(np, Vec3::Zero());
  c.touching.assign(np, 0);
  // Tangential displacements of up to 20 um (sticking to sliding at these overlaps); as spring forces for
  // the incremental law, times a stiffness of the order of St.
  const double scale = spring == dem::TangentialSpring::total_displacement ? 2e-5 : 2e-5 * 5e4;
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint32_t i = c.pair[2 * k], j = c.pair[2 * k + 1];
    const Vec3 nij = (c.x[j] - c.x[i]).normalized();
    const bool touch = dem::spheres_touch(c.x[i], c.x[j], c.radius[i], c.radius[j]);
    if (touch || k % 3 == 0) {  // pairs apart and flagged: contacts that end now, with slots to clear
      c.touching[k] = 1;
      if (k % 5 != 1) c.history[k] = dem::into_tangent_plane(scale * one(rng) * Vec3(u(rng), u(rng), u(rng)), nij);
      if (k % 17 == 8) c.history[k] = scale * nij;
      if (j == i + 1 && i % 37 == 5) c.history[k] = scale * nij;  // along x: projected to exactly zero
      if (planar(i) && planar(j)) c.history[k].z() = 0.0;
      if (!touch) c.f[k] = c.ti[k] = c.tj[k] = Vec3(u(rng), u(rng), u(rng));
    }
  }
  return c;
}

dem::PairArrays arrays(Case& c, double dt, dem::TensileDamping tensile) {
  auto flat = [](auto& v) { return reinterpret_cast<decltype(v.data()->data())>(v.data()); };
  return {c.pair.data(), flat(c.x), flat(c.v), flat(c.w), flat(c.vp), flat(c.wp), c.radius.data(), c.inv_mass.data(),
          c.material.data(), c.materials.pair_table(), static_cast<std::size_t>(c.materials.size()), flat(c.history),
          c.touching.data(), flat(c.f), flat(c.ti), flat(c.tj), dt, tensile};
}

// What a pass over the case exercises: its touching pairs evaluated once more, on copies of the history.
struct Seen {
  std::size_t touching = 0, ended = 0, tensile = 0, rolling = 0, sliding = 0;
  std::size_t not_rolling = 0;         // rolling resistance on and Fn > 0, but no relative rolling
  std::size_t history_projected = 0;   // a history that the turn into the tangent plane makes zero
  // One touching contact evaluated to f: its normal force, rolling moment and whether it slides.
  void count(const dem::PairParams& p, const dem::ContactState& s, const dem::ContactForce& f) {
    ++touching;
    tensile += f.normal <= 0.0;
    rolling += f.rolling.squaredNorm() > 0.0;
    sliding += f.tangential.norm() >= (1.0 - 1e-9) * p.mu * dem::HertzNormal::terms(p, s).fn_elastic;
    not_rolling += p.mu_r > 0.0 && f.normal > 0.0 && f.rolling.squaredNorm() == 0.0;
  }
};
template <class Law>
Seen seen_by(const Law& law, Case& c, double dt) {
  const dem::PairArrays a = arrays(c, dt, law.tensile);
  Seen seen;
  for (std::size_t k = 0; k < c.touching.size(); ++k) {
    const std::uint32_t i = c.pair[2 * k], j = c.pair[2 * k + 1];
    if (!dem::spheres_touch(c.x[i], c.x[j], c.radius[i], c.radius[j])) {
      seen.ended += c.touching[k];
      continue;
    }
    const dem::ContactState s = dem::pair_state(dem::sphere_view(a, i), dem::sphere_view(a, j), dt);
    const dem::PairParams& p = c.materials.pair(c.material[i], c.material[j]);
    dem::ContactHistory h{c.history[k]};
    const dem::ContactForce f = law.evaluate(p, s, h);
    seen.count(p, s, f);
    seen.history_projected += c.history[k].squaredNorm() > 0.0 && dem::into_tangent_plane(c.history[k], s.n).squaredNorm() == 0.0;
  }
  return seen;
}

// Sphere-wall touches of the same spheres: 1501 touches (not a multiple of any batch width) with three
// walls of two materials, two of them moving, overlaps up to 2 % of the radius, normals at random, the
// same range of histories; the slots of a particle's touches are in increasing order, as the system
// lists them, and their geometry and torques are in a list of their own (entries, here in reverse order).
struct WallCase {
  std::vector<std::uint32_t> slot, entry;
  std::vector<double> overlap;
  std::vector<Vec3> normal, history, f, t, wall_velocity;
  std::vector<int> wall_material;
  std::vector<double> mass;
};
constexpr std::size_t case_walls = 3;
WallCase make_wall_case(const Case& c, dem::TangentialSpring spring) {
  WallCase wc;
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> u(-1.0, 1.0), one(0.0, 1.0);
  const std::size_t n = c.radius.size(), slots = n * case_walls;
  const std::size_t touches = 1501;
  wc.overlap.assign(touches, 0.0);
  wc.normal.assign(touches, Vec3::Zero());
  wc.t.assign(touches, Vec3::Zero());
  wc.history.assign(slots, Vec3::Zero());
  wc.f.assign(slots, Vec3::Zero());
  wc.wall_velocity = {Vec3::Zero(), Vec3(0.0, 0.0, -1e-3), Vec3(8.3e-4, 0.0, 0.0)};
  wc.wall_material = {0, 1, 0};
  for (std::size_t i = 0; i < n; ++i) wc.mass.push_back(1.0 / c.inv_mass[i]);
  const double scale = spring == dem::TangentialSpring::total_displacement ? 2e-5 : 2e-5 * 5e4;
  for (std::size_t k = 0; wc.slot.size() < touches; ++k) {
    const std::size_t slot = k % slots;  // in order, skipping about a third of them
    if (one(rng) < 0.35) continue;
    const std::size_t i = slot / case_walls, e = touches - 1 - wc.slot.size();
    wc.slot.push_back(static_cast<std::uint32_t>(slot));
    wc.entry.push_back(static_cast<std::uint32_t>(e));
    wc.overlap[e] = (k % 19 == 7 ? 1e-6 : 0.02) * one(rng) * c.radius[i];
    wc.normal[e] = Vec3(u(rng), u(rng), u(rng)).normalized();
    if (k % 5 != 1) wc.history[slot] = dem::into_tangent_plane(scale * one(rng) * Vec3(u(rng), u(rng), u(rng)), wc.normal[e]);
    if (k % 17 == 8) wc.history[slot] = scale * wc.normal[e];
  }
  return wc;
}
dem::WallTouchArrays wall_arrays(Case& c, WallCase& wc, double dt, dem::TensileDamping tensile) {
  auto flat = [](auto& v) { return reinterpret_cast<decltype(v.data()->data())>(v.data()); };
  return {wc.slot.data(), wc.entry.data(), case_walls, wc.overlap.data(), flat(wc.normal), flat(c.v), flat(c.w), flat(c.vp), flat(c.wp),
          c.radius.data(), wc.mass.data(), c.material.data(), flat(wc.wall_velocity), wc.wall_material.data(),
          c.materials.wall_pair_table(), static_cast<std::size_t>(c.materials.size()), flat(wc.history), flat(wc.f),
          flat(wc.t), dt, tensile};
}
template <class Law>
Seen wall_seen_by(const Law& law, Case& c, WallCase& wc, double dt) {
  const dem::WallTouchArrays a = wall_arrays(c, wc, dt, law.tensile);
  Seen seen;
  for (std::size_t t = 0; t < wc.slot.size(); ++t) {
    const std::size_t slot = wc.slot[t], e = wc.entry[t], i = slot / case_walls, w = slot % case_walls;
    const dem::ContactState s =
        dem::wall_state(dem::sphere_view(a, i), wc.mass[i], wc.overlap[e], wc.normal[e], wc.wall_velocity[w], dt);
    const dem::PairParams& p = c.materials.wall_pair(c.material[i], wc.wall_material[w]);
    dem::ContactHistory h{wc.history[slot]};
    const dem::ContactForce f = law.evaluate(p, s, h);
    seen.count(p, s, f);
  }
  return seen;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

template <class Law>
void check_law() {
  const double dt = 1e-5;
  for (dem::TensileDamping tensile : {dem::TensileDamping::keep, dem::TensileDamping::clip}) {
    Law law;
    law.tensile = tensile;
    const Case start = make_case(Law::spring);
    // Two passes of the scalar law: the second starts from the first's history and flags.
    Case ref = start;
    const Seen seen = seen_by(law, ref, dt);
    const std::size_t np = start.touching.size();
    dem::scalar_contact_pass(law, arrays(ref, dt, tensile), 0, np);
    const Case after_one = ref;
    dem::scalar_contact_pass(law, arrays(ref, dt, tensile), 0, np);
    INFO(Law::name << ", tensile " << (tensile == dem::TensileDamping::clip ? "clip" : "keep") << ": " << seen.touching
                   << " touching, " << seen.ended << " ended, " << seen.tensile << " with Fn <= 0, " << seen.rolling
                   << " rolling, " << seen.not_rolling << " not rolling with mu_r > 0, " << seen.sliding << " sliding, "
                   << seen.history_projected
                   << " histories projected to zero");
    REQUIRE(seen.touching > 600);
    REQUIRE(seen.ended > 100);
    REQUIRE(seen.tensile > 10);
    REQUIRE(seen.rolling > 100);
    REQUIRE(seen.sliding > 100);
    REQUIRE(seen.touching - seen.sliding > 100);
    REQUIRE(seen.not_rolling > 5);
    REQUIRE(seen.history_projected > 5);

    const auto kernels = dem::contact_kernels(Law::spring);
    REQUIRE(std::string(kernels.front().name) == "sse2");
    for (const dem::ContactKernel& kernel : kernels)
      for (std::size_t blocks : {1, 2, 3}) {
        INFO("kernel " << kernel.name << " (" << kernel.lanes << " lanes), the pairs in " << blocks << " block(s)");
        Case run = start;
        for (int pass = 0; pass < 2; ++pass) {
          const dem::PairArrays a = arrays(run, dt, tensile);
          for (std::size_t b = 0; b < blocks; ++b) kernel.run(a, np * b / blocks, np * (b + 1) / blocks);
          const Case& want = pass == 0 ? after_one : ref;
          CHECK(same_bits(run.history, want.history));
          CHECK(same_bits(run.f, want.f));
          CHECK(same_bits(run.ti, want.ti));
          CHECK(same_bits(run.tj, want.tj));
          CHECK(same_bits(run.touching, want.touching));
        }
      }

    // The same at walls.
    Case particles = start;
    const WallCase wall_start = make_wall_case(particles, Law::spring);
    WallCase wall_ref = wall_start;
    const Seen at_walls = wall_seen_by(law, particles, wall_ref, dt);
    INFO("at walls: " << at_walls.touching << " touches, " << at_walls.tensile << " with Fn <= 0, " << at_walls.rolling
                      << " rolling, " << at_walls.sliding << " sliding");
    REQUIRE(at_walls.tensile > 10);
    REQUIRE(at_walls.rolling > 100);
    REQUIRE(at_walls.sliding > 100);
    REQUIRE(at_walls.touching - at_walls.sliding > 100);
    const std::size_t nt = wall_ref.slot.size();
    dem::scalar_wall_pass(law, wall_arrays(particles, wall_ref, dt, tensile), 0, nt);
    const WallCase wall_after_one = wall_ref;
    dem::scalar_wall_pass(law, wall_arrays(particles, wall_ref, dt, tensile), 0, nt);
    for (const dem::ContactKernel& kernel : kernels)
      for (std::size_t blocks : {1, 2, 3}) {
        INFO("kernel " << kernel.name << " at walls, the touches in " << blocks << " block(s)");
        WallCase run = wall_start;
        for (int pass = 0; pass < 2; ++pass) {
          const dem::WallTouchArrays a = wall_arrays(particles, run, dt, tensile);
          for (std::size_t b = 0; b < blocks; ++b) kernel.walls(a, nt * b / blocks, nt * (b + 1) / blocks);
          const WallCase& want = pass == 0 ? wall_after_one : wall_ref;
          CHECK(same_bits(run.history, want.history));
          CHECK(same_bits(run.f, want.f));
          CHECK(same_bits(run.t, want.t));
        }
      }
  }
}

}  // namespace

TEST_CASE("every contact kernel gives the scalar law's bits", "[verification]") {
  std::string names;
  for (const dem::ContactKernel& k : dem::contact_kernels(dem::TangentialSpring::total_displacement))
    names += std::string(" ") + k.name;
  WARN("contact kernels this processor runs, all tested:" << names);
  check_law<dem::HertzMindlinEDEM>();
  check_law<dem::HertzMindlinIncremental>();
}

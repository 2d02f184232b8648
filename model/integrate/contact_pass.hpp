#pragma once
// The contact passes with any contact law, contact by contact, sphere-sphere and sphere-wall: the
// contact state (geometry and relative velocities), the law, the torques. The Hertz-Mindlin laws run
// the same passes on SIMD batches with the same bits (contact/contact_kernel.hpp); these serve every
// other law and are the kernels' reference in the verification tests.
#include "contact/contact_kernel.hpp"
#include "contact/contact_law.hpp"

namespace dem {

struct SphereView {
  Vec3 x, v, w, vp, wp;  // position, half-step velocity and spin, predicted end-of-step ones (ContactState)
  double radius, inv_mass;
};

[[gnu::always_inline]] inline ContactState pair_state(const SphereView& i, const SphereView& j, double dt) {
  ContactState s;
  const Vec3 d = j.x - i.x;
  const double dist = d.norm();
  s.overlap = i.radius + j.radius - dist;
  s.n = d / dist;
  const double half = 0.5 * s.overlap;
  const double ri = i.radius - half, rj = j.radius - half;
  s.vrel = (i.v + i.w.cross(ri * s.n)) - (j.v - j.w.cross(rj * s.n));
  s.vrel_damping = (i.vp + i.wp.cross(ri * s.n)) - (j.vp - j.wp.cross(rj * s.n));
  s.wrel_damping = i.wp - j.wp;
  s.Rstar = 1.0 / (1.0 / i.radius + 1.0 / j.radius);
  s.mstar = 1.0 / (i.inv_mass + j.inv_mass);
  s.dt = dt;
  return s;
}

// A sphere touching a wall: the wall is the limit of a huge, rigid, heavy sphere, so R* = R, m* = m and
// the lever arm is R - overlap/2 as between spheres; walls translate only (n towards the wall).
[[gnu::always_inline]] inline ContactState wall_state(const SphereView& i, double mass, double overlap, const Vec3& n,
                                                      const Vec3& wall_velocity, double dt) {
  const double lever = i.radius - 0.5 * overlap;
  ContactState s;
  s.overlap = overlap;
  s.n = n;
  s.vrel = i.v + i.w.cross(lever * n) - wall_velocity;
  s.vrel_damping = i.vp + i.wp.cross(lever * n) - wall_velocity;
  s.wrel_damping = i.wp;
  s.Rstar = i.radius;
  s.mstar = mass;
  s.dt = dt;
  return s;
}

// Whether two spheres at xi, xj with radii ri, rj are in contact: not at least their reach apart.
[[gnu::always_inline]] inline bool spheres_touch(const Vec3& xi, const Vec3& xj, double ri, double rj) {
  const double reach = ri + rj;
  return !((xj - xi).squaredNorm() >= reach * reach);
}

inline Vec3 load3(const double* a, std::size_t k) { return {a[3 * k], a[3 * k + 1], a[3 * k + 2]}; }
inline void store3(double* a, std::size_t k, const Vec3& v) {
  a[3 * k] = v.x();
  a[3 * k + 1] = v.y();
  a[3 * k + 2] = v.z();
}

inline SphereView sphere_view(const PairArrays& a, std::size_t i) {
  return {load3(a.x, i), load3(a.v, i), load3(a.w, i), load3(a.v_pred, i), load3(a.w_pred, i), a.radius[i], a.inv_mass[i]};
}
inline SphereView sphere_view(const WallTouchArrays& a, std::size_t i) {  // no position or inverse mass
  return {Vec3::Zero(), load3(a.v, i), load3(a.w, i), load3(a.v_pred, i), load3(a.w_pred, i), a.radius[i], 0.0};
}

// One step of the pairs [begin, end): pairs apart are cleared, touching ones evaluated with the law.
template <class Law>
void scalar_contact_pass(const Law& law, const PairArrays& a, std::size_t begin, std::size_t end) {
  for (std::size_t k = begin; k < end; ++k) {
    const std::uint32_t i = a.pair[2 * k], j = a.pair[2 * k + 1];
    if (!spheres_touch(load3(a.x, i), load3(a.x, j), a.radius[i], a.radius[j])) {
      if (a.touching[k]) {  // the contact just ended (the history of a pair apart is zero)
        a.touching[k] = 0;
        store3(a.history, k, Vec3::Zero());
        for (double* slot : {a.f, a.t_i, a.t_j}) store3(slot, k - a.out_begin, Vec3::Zero());
      }
      continue;
    }
    const ContactState s = pair_state(sphere_view(a, i), sphere_view(a, j), a.dt);
    ContactHistory h{load3(a.history, k)};
    const ContactForce c = law.evaluate(a.params[static_cast<std::size_t>(a.material[i]) * a.materials + a.material[j]], s, h);
    const double half = 0.5 * s.overlap;
    a.touching[k] = 1;
    store3(a.history, k, h.tangential);
    store3(a.f, k - a.out_begin, c.on_i(s.n));
    store3(a.t_i, k - a.out_begin, ((a.radius[i] - half) * s.n).cross(c.tangential) + c.rolling);
    store3(a.t_j, k - a.out_begin, ((a.radius[j] - half) * s.n).cross(c.tangential) - c.rolling);
  }
}

// One step of the sphere-wall touches [begin, end) with the law.
template <class Law>
void scalar_wall_pass(const Law& law, const WallTouchArrays& a, std::size_t begin, std::size_t end) {
  for (std::size_t t = begin; t < end; ++t) {
    const std::size_t slot = a.slot[t], entry = a.entry[t], i = slot / a.walls, w = slot % a.walls;
    const Vec3 n = load3(a.normal, entry);
    const ContactState s = wall_state(sphere_view(a, i), a.mass[i], a.overlap[entry], n, load3(a.wall_velocity, w), a.dt);
    ContactHistory h{load3(a.history, slot)};
    const ContactForce c =
        law.evaluate(a.params[static_cast<std::size_t>(a.material[i]) * a.materials + a.wall_material[w]], s, h);
    store3(a.history, slot, h.tangential);
    store3(a.f, slot, c.on_i(n));
    store3(a.t, entry, ((a.radius[i] - 0.5 * s.overlap) * n).cross(c.tangential) + c.rolling);
  }
}

}  // namespace dem

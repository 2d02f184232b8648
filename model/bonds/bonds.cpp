#include "bonds/bonds.hpp"

#include "core/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dem {

const char* failure_name(BondFailure f) {
  switch (f) {
    case BondFailure::none: return "none";
    case BondFailure::tension_bending: return "tension_bending";
    case BondFailure::shear_twist: return "shear_twist";
  }
  return "?";
}

std::size_t BondStore::intact_count() const {
  return static_cast<std::size_t>(std::count(intact.begin(), intact.end(), std::uint8_t{1}));
}

double BondStore::energy(std::size_t k) const {
  if (!intact[k]) return 0.0;
  const double A = area[k], J = polar[k];
  return tension[k] * tension[k] / (2.0 * kn[k] * A) + shear[k].squaredNorm() / (2.0 * kt[k] * A) +
         twist[k] * twist[k] / (2.0 * kt[k] * J) + bending[k].squaredNorm() / (kn[k] * J);
}

double BondStore::total_energy() const {
  double e = 0.0;
  for (std::size_t k = 0; k < size(); ++k) e += energy(k);
  return e;
}

double BondStore::sigma(std::size_t k) const {
  return tension[k] / area[k] + 2.0 * bending[k].norm() * radius[k] / polar[k];
}
double BondStore::tau(std::size_t k) const {
  return shear[k].norm() / area[k] + std::abs(twist[k]) * radius[k] / polar[k];
}

void BondStore::clear() { *this = BondStore{}; }

namespace {
void push_bond(BondStore& b, const Particles& p, std::uint32_t i, std::uint32_t j, const BondParams& prm) {
  if (!(prm.normal_stiffness > 0.0 && prm.shear_stiffness > 0.0 && prm.normal_strength > 0.0 &&
        prm.shear_strength > 0.0 && prm.radius > 0.0))
    throw std::invalid_argument("bond parameters: stiffnesses, strengths and radius must all be > 0");
  const double rb = prm.radius_is_factor ? prm.radius * std::min(p.radius[i], p.radius[j]) : prm.radius;
  b.pair.push_back({i, j});
  b.radius.push_back(rb);
  b.area.push_back(pi * rb * rb);
  b.polar.push_back(0.5 * pi * rb * rb * rb * rb);
  b.kn.push_back(prm.normal_stiffness);
  b.kt.push_back(prm.shear_stiffness);
  b.sigma_c.push_back(prm.normal_strength);
  b.tau_c.push_back(prm.shear_strength);
  b.tension.push_back(0.0);
  b.shear.push_back(Vec3::Zero());
  b.twist.push_back(0.0);
  b.bending.push_back(Vec3::Zero());
  b.intact.push_back(1);
}
}  // namespace

std::size_t form_bonds(BondStore& bonds, const Particles& p, const BondParams& params, std::size_t among_first) {
  const std::vector<Pair> candidates = find_pairs(p.x, p.contact_radius, 0.0);
  std::vector<Pair> existing = bonds.pair;
  std::sort(existing.begin(), existing.end());
  std::size_t formed = 0;
  for (const Pair& c : candidates) {
    if (c.j >= among_first || std::binary_search(existing.begin(), existing.end(), c)) continue;
    push_bond(bonds, p, c.i, c.j, params);
    ++formed;
  }
  bonds.incidence.build(bonds.pair, p.size());
  return formed;
}

void add_bond(BondStore& bonds, const Particles& p, std::size_t a, std::size_t b, const BondParams& params) {
  if (a == b || a >= p.size() || b >= p.size()) throw std::invalid_argument("add_bond: bad particle ids");
  push_bond(bonds, p, static_cast<std::uint32_t>(std::min(a, b)), static_cast<std::uint32_t>(std::max(a, b)), params);
  bonds.incidence.build(bonds.pair, p.size());
}

void update_bonds(BondStore& b, const Particles& p, double dt, double time, BondOutput& out) {
  const std::size_t nb = b.size();
  out.f_i.assign(nb, Vec3::Zero());
  out.t_i.assign(nb, Vec3::Zero());
  out.t_j.assign(nb, Vec3::Zero());
  out.broke.assign(nb, 0);
  auto& broke = out.broke;

#pragma omp parallel for schedule(static) if (parallel_worthwhile(nb))
  for (std::size_t k = 0; k < nb; ++k) {
    if (!b.intact[k]) continue;
    const std::uint32_t i = b.pair[k].i, j = b.pair[k].j;
    const Vec3 d = p.x[j] - p.x[i];
    const double dist = d.norm();
    const Vec3 n = d / dist;
    // Common contact point: lever arms r_i = R_i - overlap/2, r_j = R_j - overlap/2, r_i + r_j = dist.
    const double half_overlap = 0.5 * (p.radius[i] + p.radius[j] - dist);
    const double ri = p.radius[i] - half_overlap, rj = p.radius[j] - half_overlap;

    // Turn the stored shear force and moments with the pair: by the mean spin over dt, then back into
    // the plane normal to the current axis (this keeps a rigidly rotating bond free of spurious load).
    const Vec3 wmean = 0.5 * (p.w[i] + p.w[j]);
    const double wm = wmean.norm();
    Vec3 shear = b.shear[k], bending = b.bending[k];
    if (wm > 0.0) {
      const AxisRotation turn(wmean / wm, wm * dt);
      shear = turn(shear);
      bending = turn(bending);
    }
    shear = into_tangent_plane(shear, n);
    bending = into_tangent_plane(bending, n);

    const Vec3 vrel = (p.v[i] + p.w[i].cross(ri * n)) - (p.v[j] - p.w[j].cross(rj * n));
    const double vn = vrel.dot(n);
    const Vec3 vt = vrel - vn * n;
    const Vec3 wrel = p.w[i] - p.w[j];
    const double wn = wrel.dot(n);
    const Vec3 wt = wrel - wn * n;

    const double A = b.area[k], J = b.polar[k];
    const double tension = b.tension[k] - b.kn[k] * A * vn * dt;
    shear -= b.kt[k] * A * dt * vt;
    const double twist = b.twist[k] - b.kt[k] * J * wn * dt;
    bending -= b.kn[k] * 0.5 * J * dt * wt;

    b.tension[k] = tension;
    b.shear[k] = shear;
    b.twist[k] = twist;
    b.bending[k] = bending;

    if (b.sigma(k) >= b.sigma_c[k] || b.tau(k) >= b.tau_c[k]) {
      broke[k] = 1;
      continue;
    }
    const Vec3 f = tension * n + shear;
    out.f_i[k] = f;
    out.t_i[k] = twist * n + bending + (ri * n).cross(shear);
    out.t_j[k] = -twist * n - bending + (rj * n).cross(shear);
  }

  // Breaks are logged in bond order, so the log is the same for any thread count.
  for (std::size_t k = 0; k < nb; ++k) {
    if (!broke[k]) continue;
    const double s = b.sigma(k), t = b.tau(k);
    const std::uint32_t i = b.pair[k].i, j = b.pair[k].j;
    const Vec3 d = p.x[j] - p.x[i];
    const double dist = d.norm();
    const double ri = p.radius[i] - 0.5 * (p.radius[i] + p.radius[j] - dist);
    const BondFailure mode = s >= b.sigma_c[k] ? BondFailure::tension_bending : BondFailure::shear_twist;
    b.breaks.push_back({time, i, j, mode, s, t, p.x[i] + d * (ri / dist)});
    b.intact[k] = 0;
    b.tension[k] = 0.0;
    b.shear[k] = Vec3::Zero();
    b.twist[k] = 0.0;
    b.bending[k] = Vec3::Zero();
  }
}

}  // namespace dem

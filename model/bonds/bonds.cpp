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

void update_bonds(BondStore& b, const Particles& p, double dt, double time, BondOutput& out, const BondKernel& kernel) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Pair) == 2 * sizeof(std::uint32_t));
  const std::size_t nb = b.size();
  out.f_i.assign(nb, Vec3::Zero());
  out.t_i.assign(nb, Vec3::Zero());
  out.t_j.assign(nb, Vec3::Zero());
  out.broke.assign(nb, 0);
  auto& broke = out.broke;
  auto flat = [](auto& v) { return reinterpret_cast<decltype(v.data()->data())>(v.data()); };
  const BondArrays a{reinterpret_cast<const std::uint32_t*>(b.pair.data()), b.intact.data(),
                     flat(p.x), flat(p.v), flat(p.w), p.radius.data(),
                     b.radius.data(), b.area.data(), b.polar.data(), b.kn.data(), b.kt.data(), b.sigma_c.data(), b.tau_c.data(),
                     b.tension.data(), flat(b.shear), b.twist.data(), flat(b.bending),
                     flat(out.f_i), flat(out.t_i), flat(out.t_j), broke.data(), dt};
  // Each thread takes one contiguous block of bonds; a bond's lanes never mix with another's, so the
  // bits do not depend on how the bonds are split into blocks and batches.
  in_thread_blocks(nb, [&](std::size_t begin, std::size_t end) { kernel.run(a, begin, end); });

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

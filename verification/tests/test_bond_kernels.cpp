// The SIMD bond kernels (model/bonds/bond_kernel.hpp) against the scalar bond law they replace, written
// here once more in plain Eigen (docs/theory.md, the bond model): every kernel this processor runs, on one
// and on two threads, must give the scalar law's bits for the advanced bond state, the per-bond loads and
// the breaks. It kills a reordered or fused operation (a different rounding), a lane that reads or writes
// another bond's data, a partial batch or a skipped broken bond handled wrongly, and a thread split that
// changes a result.
#include <catch2/catch.hpp>
#include <omp.h>

#include <cstring>
#include <random>

#include "bonds/bonds.hpp"
#include "core/parallel.hpp"

namespace {

// The scalar law, bond by bond, as update_bonds computed it before the kernels.
void scalar_law(dem::BondStore& b, const dem::Particles& p, double dt, dem::BondOutput& out) {
  using dem::Vec3;
  const std::size_t nb = b.size();
  out.f_i.assign(nb, Vec3::Zero());
  out.t_i.assign(nb, Vec3::Zero());
  out.t_j.assign(nb, Vec3::Zero());
  out.broke.assign(nb, 0);
  for (std::size_t k = 0; k < nb; ++k) {
    if (!b.intact[k]) continue;
    const std::uint32_t i = b.pair[k].i, j = b.pair[k].j;
    const Vec3 d = p.x[j] - p.x[i];
    const double dist = d.norm();
    const Vec3 n = d / dist;
    const double half_overlap = 0.5 * (p.radius[i] + p.radius[j] - dist);
    const double ri = p.radius[i] - half_overlap, rj = p.radius[j] - half_overlap;
    const Vec3 wmean = 0.5 * (p.w[i] + p.w[j]);
    const double wm = wmean.norm();
    Vec3 shear = b.shear[k], bending = b.bending[k];
    if (wm > 0.0) {
      const dem::AxisRotation turn(wmean / wm, wm * dt);
      shear = turn(shear);
      bending = turn(bending);
    }
    shear = dem::into_tangent_plane(shear, n);
    bending = dem::into_tangent_plane(bending, n);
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
      out.broke[k] = 1;
      continue;
    }
    out.f_i[k] = tension * n + shear;
    out.t_i[k] = twist * n + bending + (ri * n).cross(shear);
    out.t_j[k] = -twist * n - bending + (rj * n).cross(shear);
  }
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// 1003 bonds (not a multiple of any batch width) in chains that share spheres, with loaded histories, a
// few broken already, some about to break, some without spin (no turn), some with opposite spins (a zero
// mean spin), some turning too fast for the small-turn series (the C library's cosine and sine), some
// with no shear history, some whose history lies along the axis (projected to zero) and whose spheres
// move along it only, and a chain of fresh bonds at rest (zero loads: signed zeros).
struct Case {
  dem::Particles p;
  dem::BondStore bonds;
};
Case make_case() {
  Case c;
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> u(-1.0, 1.0), r(0.0012, 0.0023);
  const dem::BondParams prm{4e9, 2e9, 3e5, 3e5, 0.6, true};
  dem::Vec3 at(0.0, 0.0, 0.0);
  for (std::size_t k = 0; c.p.size() < 1004; ++k) {
    const double rad = r(rng);
    const bool axis_aligned = k % 37 == 5;
    if (k % 9 == 0) at += dem::Vec3(0.01, 0.0, 0.0);  // a new chain
    const dem::Vec3 dir = axis_aligned ? dem::Vec3(1.0, 0.0, 0.0) : dem::Vec3(dem::Vec3(u(rng), u(rng), u(rng)).normalized());
    const std::size_t a = c.p.add(at, rad, 2600.0, 0, 1e-3 * dem::Vec3(u(rng), u(rng), u(rng)));
    c.p.w[a] = (k % 11 == 3 || axis_aligned) ? dem::Vec3(dem::Vec3::Zero()) : dem::Vec3(5.0 * dem::Vec3(u(rng), u(rng), u(rng)));
    if (k % 19 == 6) c.p.w[a] *= 400.0;  // a turn beyond core/small_turn.hpp's series in some lanes (wm dt > 0.01)
    if (axis_aligned) c.p.v[a] = dem::Vec3(2e-3 * u(rng), 0.0, 0.0);  // motion along the axis only
    if (k >= 500 && k < 540) c.p.v[a] = c.p.w[a] = dem::Vec3::Zero();  // a chain at rest
    at += dir * (rad + r(rng)) * (1.0 + 0.01 * u(rng));
  }
  for (std::size_t i = 0; i + 1 < c.p.size(); ++i) {
    if (i % 23 == 7) c.p.w[i + 1] = -c.p.w[i];
    dem::add_bond(c.bonds, c.p, i, i + 1, prm);
  }
  for (std::size_t k = 0; k < c.bonds.size(); ++k) {
    const dem::Vec3 n = (c.p.x[k + 1] - c.p.x[k]).normalized();
    const double F = 0.5 * c.bonds.area[k] * prm.normal_strength;
    c.bonds.tension[k] = F * u(rng);
    const double M = 0.2 * F * c.bonds.radius[k];
    c.bonds.twist[k] = M * u(rng);
    c.bonds.shear[k] = k % 13 == 2 ? dem::Vec3::Zero() : dem::into_tangent_plane(0.5 * F * dem::Vec3(u(rng), u(rng), u(rng)), n);
    c.bonds.bending[k] = dem::into_tangent_plane(M * dem::Vec3(u(rng), u(rng), u(rng)), n);
    if (k % 37 == 5) c.bonds.shear[k] = F * n;  // along the axis: into the tangent plane, it vanishes
    if (k % 17 == 4) c.bonds.tension[k] = 1.2 * c.bonds.area[k] * prm.normal_strength;  // breaks now
    if (k % 29 == 11) c.bonds.intact[k] = 0;
    if (k >= 500 && k < 539) {  // freshly formed: no load yet, zero twist (its negation is -0)
      c.bonds.tension[k] = c.bonds.twist[k] = 0.0;
      c.bonds.shear[k] = c.bonds.bending[k] = dem::Vec3::Zero();
    }
  }
  return c;
}

}  // namespace

TEST_CASE("every bond kernel gives the scalar law's bits", "[verification]") {
  const Case start = make_case();
  const double dt = 2e-5;
  std::size_t fast_turns = 0;  // bonds whose turn takes the C library's path: some, not most
  for (std::size_t k = 0; k < start.bonds.size(); ++k)
    fast_turns += 0.5 * (start.p.w[start.bonds.pair[k].i] + start.p.w[start.bonds.pair[k].j]).norm() * dt > dem::small_turn_max;
  CHECK(fast_turns > 20);
  CHECK(fast_turns < start.bonds.size() / 4);
  Case ref = start;
  dem::BondOutput ref_out;
  std::vector<dem::BondOutput> ref_steps;
  std::vector<dem::BondBreak> reference_breaks;
  for (int s = 0; s < 3; ++s) {
    scalar_law(ref.bonds, ref.p, dt, ref_out);
    for (std::size_t k = 0; k < ref.bonds.size(); ++k)  // what update_bonds does with a break
      if (ref_out.broke[k]) {
        const dem::Vec3 d = ref.p.x[ref.bonds.pair[k].j] - ref.p.x[ref.bonds.pair[k].i];
        const double dist = d.norm();
        const std::uint32_t i = ref.bonds.pair[k].i, j = ref.bonds.pair[k].j;
        const double ri = ref.p.radius[i] - 0.5 * (ref.p.radius[i] + ref.p.radius[j] - dist);
        const double sg = ref.bonds.sigma(k), ta = ref.bonds.tau(k);
        reference_breaks.push_back({0.1 * s, i, j,
                                    sg >= ref.bonds.sigma_c[k] ? dem::BondFailure::tension_bending : dem::BondFailure::shear_twist,
                                    sg, ta, ref.p.x[i] + d * (ri / dist)});
        ref.bonds.intact[k] = 0;
        ref.bonds.tension[k] = ref.bonds.twist[k] = 0.0;
        ref.bonds.shear[k] = ref.bonds.bending[k] = dem::Vec3::Zero();
      }
    ref_steps.push_back(ref_out);
  }
  std::size_t broke = 0;
  for (const auto& o : ref_steps)
    for (auto f : o.broke) broke += f;
  REQUIRE(broke > 30);
  REQUIRE(broke < start.bonds.size() / 4);

  const auto kernels = dem::bond_kernels();
  REQUIRE(std::string(kernels.front().name) == "sse2");
  std::string names;
  for (const dem::BondKernel& k : kernels) names += std::string(" ") + k.name;
  WARN("bond kernels this processor runs, all tested:" << names);
  const int threads_before = omp_get_max_threads();
  const std::size_t threshold_before = dem::parallel_threshold();
  for (const dem::BondKernel& kernel : kernels)
    for (int threads : {1, 2}) {
      INFO("kernel " << kernel.name << " (" << kernel.lanes << " lanes), " << threads << " thread(s)");
      omp_set_num_threads(threads);
      dem::parallel_threshold() = 1;
      Case run = start;
      dem::BondOutput out;
      for (int s = 0; s < 3; ++s) {
        dem::update_bonds(run.bonds, run.p, dt, 0.1 * s, out, kernel);
        CHECK(same_bits(out.f_i, ref_steps[s].f_i));
        CHECK(same_bits(out.t_i, ref_steps[s].t_i));
        CHECK(same_bits(out.t_j, ref_steps[s].t_j));
        CHECK(same_bits(out.broke, ref_steps[s].broke));
      }
      CHECK(same_bits(run.bonds.tension, ref.bonds.tension));
      CHECK(same_bits(run.bonds.shear, ref.bonds.shear));
      CHECK(same_bits(run.bonds.twist, ref.bonds.twist));
      CHECK(same_bits(run.bonds.bending, ref.bonds.bending));
      CHECK(same_bits(run.bonds.intact, ref.bonds.intact));
      REQUIRE(run.bonds.breaks.size() == broke);
      for (std::size_t q = 0; q < broke; ++q) {  // field by field: the struct has padding
        const dem::BondBreak &x = run.bonds.breaks[q], &y = reference_breaks[q];
        CHECK((x.i == y.i && x.j == y.j && x.mode == y.mode && same_bits(std::vector<double>{x.time, x.sigma, x.tau},
                                                                          std::vector<double>{y.time, y.sigma, y.tau}) &&
               same_bits(std::vector<dem::Vec3>{x.position}, std::vector<dem::Vec3>{y.position})));
      }
    }
  omp_set_num_threads(threads_before);
  dem::parallel_threshold() = threshold_before;
}

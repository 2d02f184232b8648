// System-level checks that hold for any contact law: neighbour search against brute force (also after
// many steps and rebuilds), conservation of linear and angular momentum in a wall-free cloud, symmetry
// under swapping the two bodies, frame independence under a rigid rotation, and a wall as the limit of
// a huge, rigid, heavy sphere.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "catalogue/catalogue.hpp"
#include "integrate/system.hpp"

namespace dem::verification {

namespace {

// A seeded, non-overlapping polydisperse cloud in a cube, drifting towards its centre so that it collides.
System cloud(const AnyLaw& law, std::size_t n, unsigned seed) {
  System s;
  s.law = law;
  const int m = s.materials.add({"rubbery", 1.0e7, 0.3, 1500.0});
  s.materials.set_pair_material(m, m, {0.7, 0.4});
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double rmin = 0.002, rmax = 0.0045;
  const double side = std::cbrt(n * 4.0 / 3.0 * pi * std::pow(rmax, 3) / 0.25);
  while (s.particles.size() < n) {
    const double r = rmin + (rmax - rmin) * u(rng);
    const Vec3 x(side * u(rng), side * u(rng), side * u(rng));
    bool free = true;
    for (std::size_t k = 0; k < s.particles.size() && free; ++k)
      free = (s.particles.x[k] - x).norm() > s.particles.radius[k] + r;
    if (!free) continue;
    const Vec3 c = Vec3::Constant(side / 2);
    const Vec3 v = -30.0 * (x - c) + 2.0 * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    const Vec3 w = 50.0 * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    s.particles.add(x, r, 1500.0, m, v, w);
  }
  s.settings.dt = 0.1 * rayleigh_time(s.materials.material(m), rmin);
  return s;
}

std::vector<Pair> brute_force_touching(const Particles& p) {
  std::vector<Pair> out;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j)
      if ((p.x[j] - p.x[i]).norm() < p.radius[i] + p.radius[j]) out.push_back({i, j});
  return out;
}

std::vector<CaseResult> neighbours(const AnyLaw& law) {
  std::vector<CaseResult> out;
  // Static: find_pairs equals the brute-force list for a random polydisperse set, for two cutoffs.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> x(1500);
  std::vector<double> reach(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    x[k] = Vec3(0.1 * u(rng), 0.07 * u(rng), 0.05 * u(rng));
    reach[k] = 0.001 + 0.004 * u(rng);
  }
  for (double skin : {0.0, 0.002}) {
    std::vector<Pair> brute;
    for (std::uint32_t i = 0; i < x.size(); ++i)
      for (std::uint32_t j = i + 1; j < x.size(); ++j) {
        const double c = reach[i] + reach[j] + skin;
        if ((x[j] - x[i]).squaredNorm() < c * c) brute.push_back({i, j});
      }
    const std::vector<Pair> grid = find_pairs(x, reach, skin);
    CaseResult r = check_abs("neighbours/static/skin=" + std::to_string(skin).substr(0, 5),
                             "pairs differing from brute force", 0.0,
                             grid == brute ? 0.0 : std::max<double>(1.0, std::abs(double(grid.size()) - brute.size())),
                             0.0);
    out.push_back(r);
  }
  // Dynamic: while a cloud collides (many rebuilds), the contacts the system sees equal brute force.
  System s = cloud(law, 600, 11);
  s.initialise();
  double mismatches = 0;
  for (int check_no = 0; check_no < 20; ++check_no) {
    s.run(100);
    const auto brute = brute_force_touching(s.particles);
    if (s.contact_count() != brute.size()) mismatches += 1;
    for (const Pair& b : brute)
      if (!std::binary_search(s.neighbour_pairs().begin(), s.neighbour_pairs().end(), b)) mismatches += 1;
  }
  out.push_back(check_abs("neighbours/dynamic", "contacts missed or miscounted over 2000 steps", 0.0, mismatches, 0.0));
  out.push_back(at_least("neighbours/dynamic/rebuilds", "neighbour rebuilds", 5.0, double(s.neighbour_builds())));
  return out;
}

std::vector<CaseResult> momentum(const AnyLaw& law) {
  System s = cloud(law, 600, 3);
  auto totals = [&](Vec3& P, Vec3& L, double& pscale, double& lscale) {
    P = L = Vec3::Zero();
    pscale = lscale = 0.0;
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
      const Vec3 p = s.particles.mass[i] * s.particles.v[i];
      const Vec3 l = s.particles.x[i].cross(p) + s.particles.inertia(i) * s.particles.w[i];
      P += p;
      L += l;
      pscale += p.norm();
      lscale += s.particles.x[i].norm() * p.norm() + (s.particles.inertia(i) * s.particles.w[i]).norm();
    }
  };
  Vec3 P0, L0, P1, L1;
  double ps, ls, ps1, ls1;
  s.initialise();
  totals(P0, L0, ps, ls);
  std::size_t max_contacts = 0;
  for (int k = 0; k < 30; ++k) {
    s.run(100);
    max_contacts = std::max(max_contacts, s.contact_count());
  }
  totals(P1, L1, ps1, ls1);
  return {check_abs("momentum/linear", "|P(t) - P(0)| / sum |m v| [-]", 0.0, (P1 - P0).norm() / ps, 1e-13),
          check_abs("momentum/angular", "|L(t) - L(0)| / sum |L_i| [-] (orbital + spin)", 0.0, (L1 - L0).norm() / ls,
                    1e-13),
          at_least("momentum/collisions", "peak contacts during the run", 100.0, double(max_contacts))};
}

// Two spheres in an oblique, spinning, frictional, damped impact, stored as [a, b] or [b, a].
System pair_system(const AnyLaw& law, bool swapped, const Mat3& Q) {
  System s;
  s.law = law;
  const int ma = s.materials.add({"a", 7.0e10, 0.3, 2700.0});
  const int mb = s.materials.add({"b", 2.0e11, 0.25, 7800.0});
  s.materials.set_pair_material(ma, mb, {0.6, 0.3});
  struct B {
    Vec3 x, v, w;
    double r, rho;
    int m;
  };
  const B a{Vec3(0, 0, 0), Vec3(0.3, 0.1, 0.5), Vec3(5, -20, 3), 0.010, 2700.0, ma};
  const B b{Vec3(0.004, 0.001, 0.0149), Vec3(-0.1, 0.2, -0.4), Vec3(-8, 2, 10), 0.006, 7800.0, mb};
  for (const B& q : swapped ? std::vector<B>{b, a} : std::vector<B>{a, b})
    s.particles.add(Q * q.x, q.r, q.rho, q.m, Q * q.v, Q * q.w);
  s.settings.dt = 2e-8;
  s.settings.skin = 0.002;
  return s;
}

// Rolling resistance (Ai et al. 2011 type A, the law's rolling part, mu_r of the pair material): two
// equal free spheres pressed together and spinning in opposite senses about y roll on each other without
// slip (their contact points move together, as in Chung & Ooi test 7), so only the rolling moments act:
// M_i = -mu_r R* Fn w_r/|w_r| on i and -M_i on j, with Fn the Hertz force and w_r = w_i - w_j without its
// twist along n. The spheres also twist against each other about n (z), which the model leaves alone.
// At a wall: a sphere spinning about y on a frictionless plane gets -mu_r R Fn along y (R* = R).
std::vector<CaseResult> rolling_resistance(const AnyLaw& law) {
  std::vector<CaseResult> out;
  const double r = 0.01, overlap = 2.0e-6, mu_r = 0.1, w = 30.0, twist = 20.0;
  {
    System s;
    s.law = law;
    const int m = s.materials.add({"a", 7.0e10, 0.3, 2700.0});
    s.materials.set_pair_material(m, m, {0.5, 0.5, mu_r});
    s.particles.add(Vec3(0, 0, 0), r, 2700.0, m, Vec3::Zero(), Vec3(0, w, twist));
    s.particles.add(Vec3(0, 0, 2 * r - overlap), r, 2700.0, m, Vec3::Zero(), Vec3(0, -w, -twist));
    s.settings.dt = 1e-8;
    s.initialise();
    const PairParams& p = s.materials.pair(m, m);
    const double Rstar = 0.5 * r;
    const double d = 2 * r - (s.particles.x[1] - s.particles.x[0]).norm();  // the overlap as stored (round-off)
    const double moment = mu_r * Rstar * 4.0 / 3.0 * p.Estar * std::sqrt(Rstar) * std::pow(d, 1.5);
    const Vec3 ti = s.particles.t[0], tj = s.particles.t[1];
    out.push_back(check_rel("rolling_resistance/moment_on_i", "-M_i . y / (mu_r R* Fn) [-]", 1.0, -ti.y() / moment, 1e-12));
    out.push_back(check_rel("rolling_resistance/moment_on_j", "M_j . y / (mu_r R* Fn) [-]", 1.0, tj.y() / moment, 1e-12));
    out.push_back(check_abs("rolling_resistance/twist_not_resisted", "|M_i . n| / (mu_r R* Fn) [-]", 0.0,
                            std::abs(ti.z()) / moment, 1e-12));
    out.push_back(check_abs("rolling_resistance/no_tangential_force", "|Ft on i| / Fn [-]", 0.0,
                            std::hypot(s.particles.f[0].x(), s.particles.f[0].y()) / (moment / (mu_r * Rstar)), 1e-12));
  }
  {
    System s;
    s.law = law;
    const int m = s.materials.add({"a", 7.0e10, 0.3, 2700.0});
    s.materials.set_pair_material(m, m, {0.5, 0.0, mu_r});
    s.particles.add(Vec3(0, 0, r - overlap), r, 2700.0, m, Vec3::Zero(), Vec3(0, w, 0));
    s.walls.push_back(make_plane("floor", Vec3::Zero(), Vec3::UnitZ(), m));
    s.settings.dt = 1e-8;
    s.initialise();
    const PairParams& p = s.materials.wall_pair(m, m);
    const double d = r - s.particles.x[0].z();
    const double moment = mu_r * r * 4.0 / 3.0 * p.Estar * std::sqrt(r) * std::pow(d, 1.5);
    out.push_back(check_rel("rolling_resistance/wall_moment", "-M . y / (mu_r R Fn) on a plane [-]", 1.0,
                            -s.particles.t[0].y() / moment, 1e-12));
  }
  return out;
}

std::vector<CaseResult> symmetry(const AnyLaw& law) {
  std::vector<CaseResult> out;
  // Swapping the storage order must change no number (bitwise).
  System s1 = pair_system(law, false, Mat3::Identity()), s2 = pair_system(law, true, Mat3::Identity());
  s1.initialise();
  s2.initialise();
  double differences = 0;
  std::size_t touched = 0;
  for (int k = 0; k < 3000; ++k) {
    s1.step();
    s2.step();
    touched += s1.contact_count();
    for (int q = 0; q < 2; ++q) {
      const int r = 1 - q;
      differences += (s1.particles.x[q] != s2.particles.x[r]) + (s1.particles.v[q] != s2.particles.v[r]) +
                     (s1.particles.w[q] != s2.particles.w[r]) + (s1.particles.f[q] != s2.particles.f[r]) +
                     (s1.particles.t[q] != s2.particles.t[r]);
    }
  }
  out.push_back(check_abs("symmetry/swap_order", "state entries differing bitwise over 3000 steps", 0.0, differences, 0.0));
  out.push_back(at_least("symmetry/contact_steps", "steps in contact", 100.0, double(touched)));
  return out;
}

std::vector<CaseResult> frame_independence(const AnyLaw& law) {
  const Mat3 Q = Eigen::AngleAxisd(1.234, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  System s1 = pair_system(law, false, Mat3::Identity()), s2 = pair_system(law, false, Q);
  s1.initialise();
  s2.initialise();
  double worst_f = 0, worst_t = 0, worst_x = 0, fscale = 0, tscale = 0;
  for (int k = 0; k < 3000; ++k) {
    s1.step();
    s2.step();
    for (int q = 0; q < 2; ++q) {
      worst_f = std::max(worst_f, (Q * s1.particles.f[q] - s2.particles.f[q]).norm());
      worst_t = std::max(worst_t, (Q * s1.particles.t[q] - s2.particles.t[q]).norm());
      worst_x = std::max(worst_x, (Q * s1.particles.x[q] - s2.particles.x[q]).norm());
      fscale = std::max(fscale, s1.particles.f[q].norm());
      tscale = std::max(tscale, s1.particles.t[q].norm());
    }
  }
  return {check_abs("frame_independence/force", "max |Q F - F_rot| / max |F| over the impact", 0.0, worst_f / fscale, 1e-9),
          check_abs("frame_independence/torque", "max |Q T - T_rot| / max |T|", 0.0, worst_t / tscale, 1e-9),
          check_abs("frame_independence/position", "max |Q x - x_rot| [m]", 0.0, worst_x, 1e-12)};
}

std::vector<CaseResult> wall_limit(const AnyLaw& law) {
  // A sphere pressed obliquely into a plane, and the same sphere against a sphere 1e6 times larger,
  // 1e20 times stiffer and heavier. Same motion for 200 steps; compare the force and torque on the sphere.
  // The big sphere's size is a compromise between its curvature (R* = R (1 - 1e-6)) and the round-off
  // of |x_j - x_i| ~ 1e4 m against a 1e-5 m overlap (eps 1e4 / 1e-5 ~ 2e-7): both well below 1e-5.
  auto run = [&](bool wall) {
    System s;
    s.law = law;
    const int m = s.materials.add({"a", 7.0e10, 0.3, 2700.0});
    const int h = s.materials.add({"huge", 7.0e30, 0.3, 2.7e23});
    s.materials.set_pair_material(m, m, {0.5, 0.3});
    s.materials.set_pair_material(m, h, {0.5, 0.3});
    const double R = 0.01, big = 1e4;
    s.particles.add(Vec3(0, 0, R - 1e-5), R, 2700.0, m, Vec3(0.05, 0.02, -0.01), Vec3(1, 2, -3));
    if (wall) {
      s.walls.push_back(make_plane("plane", Vec3::Zero(), Vec3::UnitZ(), m));
    } else {
      s.particles.add(Vec3(0, 0, -big), big, 2.7e23, h);
      s.particles.motion[1] = Motion::fixed;
    }
    s.settings.dt = 1e-8;
    s.settings.skin = 1e-3;
    s.initialise();
    s.run(200);
    return std::pair{s.particles.f[0], s.particles.t[0]};
  };
  const auto [fw, tw] = run(true);
  const auto [fs, ts] = run(false);
  return {check_abs("wall_limit/force", "|F_wall - F_sphere| / |F_wall|", 0.0, (fw - fs).norm() / fw.norm(), 1e-5),
          check_abs("wall_limit/torque", "|T_wall - T_sphere| / |T_wall|", 0.0, (tw - ts).norm() / tw.norm(), 1e-5)};
}

}  // namespace

std::vector<Group> system_groups() {
  return {
      {"neighbours", "cell-grid neighbour search equals brute force, static and after many rebuilds", neighbours},
      {"momentum", "linear and angular momentum of a colliding wall-free cloud (600 spheres)", momentum},
      {"symmetry", "swapping the two bodies changes no number", symmetry},
      {"frame_independence", "a rigid rotation of the set-up rotates the forces and changes nothing else",
       frame_independence},
      {"wall_limit", "a wall equals a huge, rigid, heavy sphere", wall_limit},
      {"rolling_resistance", "counter-rolling spheres: rolling moments mu_r R* Fn, equal and opposite, twist free; "
                             "and at a wall",
       rolling_resistance},
  };
}

}  // namespace dem::verification

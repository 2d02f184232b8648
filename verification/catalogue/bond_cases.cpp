// Bond checks (docs/theory.md, the bond model; docs/verification.md): stiffness and strength of two bonded spheres, no break in compression,
// the bonded-chain cantilever against the exact discrete beam, objectivity under rigid-body motion,
// order independence, energy conservation, and the paper's bond breaking at tau_c / S_t.
#include <cmath>
#include <string>

#include "catalogue/catalogue.hpp"
#include "integrate/system.hpp"

namespace dem::verification {

namespace {

// Two-sphere parameters of the bond checks (docs/verification.md): R = 5 mm, R_B = R, S_n = 1e10, S_t = 5e9 N/m^3, sigma_c = tau_c = 1 MPa.
constexpr double R5 = 0.005;
BondParams spec_bond() { return {1e10, 5e9, 1e6, 1e6, R5, false}; }
constexpr double kA = 1e10 * pi * R5 * R5;                   // axial  S_n A = 7.853982e5 N/m
constexpr double kS = 5e9 * pi * R5 * R5;                    // shear  S_t A = 3.926991e5 N/m
constexpr double kT = 5e9 * 0.5 * pi * R5 * R5 * R5 * R5;    // twist  S_t J = 4.908739 N m/rad
constexpr double kB = 1e10 * 0.25 * pi * R5 * R5 * R5 * R5;  // bend   S_n J/2 = 4.908739 N m/rad

// Two bonded spheres touching along x, both moved by the test (Motion::fixed), contacts off.
System bonded_pair(const BondParams& b, double R = R5, double distance = 2 * R5, double rho = 2500.0) {
  System s;
  const int m = s.materials.add({"bonded", 1e8, 0.3, rho});
  s.particles.add(Vec3(0, 0, 0), R, rho, m);
  s.particles.add(Vec3(distance, 0, 0), R, rho, m);
  add_bond(s.bonds, s.particles, 0, 1, b);
  s.settings.particle_contacts = false;
  return s;
}

// Imposes relative motion: sphere 1 translates with v1; the spins are +-w/2 (pure relative rotation w).
void impose(System& s, const Vec3& v1, const Vec3& w) {
  for (int k = 0; k < 2; ++k) s.particles.motion[k] = Motion::fixed;
  s.particles.v[0] = Vec3::Zero();
  s.particles.v[1] = v1;
  s.particles.w[0] = -0.5 * w;
  s.particles.w[1] = 0.5 * w;
}

std::vector<CaseResult> bond_stiffness(const AnyLaw&) {
  std::vector<CaseResult> out;
  const double dt = 1e-6, steps = 100;
  struct Mode {
    const char* name;
    Vec3 v, w;
    double k;
  };
  const double u = 1e-7 / (steps * dt);  // 1e-7 m (or rad) in 100 steps: 0.1 % of the break value
  for (const Mode& m : {Mode{"axial", Vec3(-u, 0, 0), Vec3::Zero(), kA}, Mode{"shear", Vec3(0, u, 0), Vec3::Zero(), kS},
                        Mode{"twist", Vec3::Zero(), Vec3(u * 1e3, 0, 0), kT},
                        Mode{"bending", Vec3::Zero(), Vec3(0, 0, u * 1e3), kB}}) {
    System s = bonded_pair(spec_bond());
    s.settings.dt = dt;
    s.initialise();
    impose(s, m.v, m.w);
    s.run(static_cast<std::uint64_t>(steps));
    const double disp = (m.v.norm() + m.w.norm()) * steps * dt;
    double load = 0.0;
    if (std::string(m.name) == "axial" || std::string(m.name) == "shear") load = s.particles.f[1].norm();
    else if (std::string(m.name) == "twist") load = std::abs(s.bonds.twist[0]);
    else load = s.bonds.bending[0].norm();
    out.push_back(check_rel(std::string("bond_pair/stiffness/") + m.name,
                            std::string(m.name) + " stiffness [N/m or N m/rad]", m.k, load / disp, 1e-6));
  }
  return out;
}

std::vector<CaseResult> bond_strength(const AnyLaw&) {
  std::vector<CaseResult> out;
  // Ramp each mode at 1/2000 of its break value per step; break within one increment of the analytic value.
  struct Mode {
    const char* name;
    Vec3 dir_v, dir_w;
    double at, load;  // analytic break displacement (m or rad) and load (N or N m)
  };
  const double dt = 1e-6;
  for (const Mode& m : {Mode{"tension", Vec3(1, 0, 0), Vec3::Zero(), 1.0e-4, 78.54},
                        Mode{"shear", Vec3(0, 1, 0), Vec3::Zero(), 2.0e-4, 78.54},
                        Mode{"twist", Vec3::Zero(), Vec3(1, 0, 0), 0.04, 0.19635},
                        Mode{"bending", Vec3::Zero(), Vec3(0, 1, 0), 0.02, 0.098175}}) {
    System s = bonded_pair(spec_bond());
    s.settings.dt = dt;
    s.initialise();
    const double rate = m.at / 2000.0 / dt;
    impose(s, m.dir_v * rate, m.dir_w * rate);
    std::uint64_t k = 0;
    while (s.bonds.intact[0] && k < 4000) {
      s.step();
      ++k;
    }
    const double at = static_cast<double>(k) * rate * dt;
    const std::string name = std::string("bond_pair/break/") + m.name;
    out.push_back(check_rel(name + "/at", std::string(m.name) + " at break [m or rad]", m.at, at, 5e-3));
    double load = 0.0;
    if (!s.bonds.breaks.empty()) {
      const BondBreak& b = s.bonds.breaks.front();
      const double A = pi * R5 * R5, J = 0.5 * pi * std::pow(R5, 4);
      if (std::string(m.name) == "tension") load = b.sigma * A;
      else if (std::string(m.name) == "shear") load = b.tau * A;
      else if (std::string(m.name) == "twist") load = b.tau * J / R5;
      else load = b.sigma * J / (2 * R5);
      const bool right_mode = (std::string(m.name) == "tension" || std::string(m.name) == "bending")
                                  ? b.mode == BondFailure::tension_bending
                                  : b.mode == BondFailure::shear_twist;
      if (!right_mode) load = -1.0;  // a break by the wrong criterion fails the case
    }
    out.push_back(check_rel(name + "/load", std::string(m.name) + " load at break [N or N m]", m.load, load, 5e-3));
  }
  // Pure compression to 10 x the tensile strength (785.4 N, 1 mm) never breaks the bond.
  System s = bonded_pair(spec_bond());
  s.settings.dt = dt;
  s.initialise();
  impose(s, Vec3(-1e-3 / 2000 / dt, 0, 0), Vec3::Zero());
  double worst_sigma = -1e300;
  for (int k = 0; k < 2000; ++k) {
    s.step();
    worst_sigma = std::max(worst_sigma, s.bonds.sigma(0));
  }
  out.push_back(check_rel("bond_pair/compression/load", "compressive force reached [N]", 785.4,
                          -s.bonds.tension[0], 1e-3));
  out.push_back(check_abs("bond_pair/compression/intact", "bonds broken in compression", 0.0,
                          double(s.bonds.breaks.size()), 0.0));
  out.push_back(check_abs("bond_pair/compression/sigma_max", "max sigma [Pa] (<= 0 in pure compression)", 0.0,
                          std::max(0.0, worst_sigma), 0.0));
  return out;
}

// Cantilever of n bonds (n+1 spheres on x, spacing L = 2R), sphere 0 clamped, force P along y on the last.
std::vector<CaseResult> cantilever(const AnyLaw&) {
  std::vector<CaseResult> out;
  const double L = 0.01, P = 0.1, rho = 2500.0;
  for (int n : {1, 2, 5, 10, 20}) {
    System s;
    const int m = s.materials.add({"bonded", 1e8, 0.3, rho});
    for (int k = 0; k <= n; ++k) s.particles.add(Vec3(k * L, 0, 0), R5, rho, m);
    for (int k = 0; k < n; ++k) add_bond(s.bonds, s.particles, k, k + 1, spec_bond());
    s.particles.motion[0] = Motion::fixed;
    s.particles.f_ext[n] = Vec3(0, P, 0);
    s.settings.particle_contacts = false;
    // Exact small-deformation solution of the discrete chain (docs/verification.md).
    const double w_exact = P * L * L * n * (4.0 * n * n - 1.0) / (12.0 * kB) + n * P / kS;
    const double th_exact = P * L * n * n / (2.0 * kB);
    // Viscous damping about critical for an estimate of the lowest mode that errs low (all free mass
    // on the tip spring), then steps until the tip stops moving (relative change < 1e-8 per 1000 steps).
    const double mass = s.particles.mass[1];
    const double omega1 = std::sqrt((P / w_exact) / (n * mass));
    s.settings.viscous_damping = 2.0 * omega1;
    s.settings.dt = 5e-6;
    s.initialise();
    double theta = 0.0, previous = 0.0;
    for (int chunk = 0; chunk < 2000; ++chunk) {
      for (int k = 0; k < 1000; ++k) {
        s.step();
        theta += s.particles.w[n].z() * s.settings.dt;
      }
      const double w = s.particles.x[n].y();
      if (chunk > 2 && std::abs(w - previous) < 1e-8 * std::abs(w)) break;
      previous = w;
    }
    const std::string name = "cantilever/n=" + std::to_string(n);
    out.push_back(check_rel(name + "/tip_deflection", "w_tip [m]", w_exact, s.particles.x[n].y(), 5e-3));
    out.push_back(check_rel(name + "/tip_rotation", "theta_tip [rad]", th_exact, theta, 5e-3));
  }
  return out;
}

Mat3 rotation(const Vec3& omega, double t) {
  const double a = omega.norm() * t;
  return a == 0.0 ? Mat3::Identity() : Mat3(Eigen::AngleAxisd(a, omega.normalized()).toRotationMatrix());
}

// Imposes a rigid motion (rotation omega about c, plus drift vc) at time t on positions x0.
void rigid_motion(System& s, const std::vector<Vec3>& x0, const Vec3& c, const Vec3& omega, const Vec3& vc, double t) {
  const Mat3 Q = rotation(omega, t);
  for (std::size_t i = 0; i < x0.size(); ++i) {
    const Vec3 r = Q * (x0[i] - c);
    s.particles.x[i] = c + vc * t + r;
    s.particles.v[i] = vc + omega.cross(r);
    s.particles.w[i] = omega;
  }
  s.time = t;
}

std::vector<CaseResult> objectivity(const AnyLaw&) {
  std::vector<CaseResult> out;
  const Vec3 omega = 2.0 * pi * Vec3(1, 2, 3).normalized();  // one turn per second
  const Vec3 vc(0.01, -0.02, 0.005);
  const double dt = 1e-4, turns = 3.0;
  const BondParams bp = spec_bond();
  const double Fscale = bp.shear_strength * pi * R5 * R5, Mscale = bp.shear_strength * 0.5 * pi * std::pow(R5, 3);

  // (1) An unloaded pair and a 12-sphere cluster under rigid motion: no bond load may appear.
  for (int cluster = 0; cluster < 2; ++cluster) {
    System s;
    const int m = s.materials.add({"bonded", 1e8, 0.3, 2500.0});
    if (cluster) {
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 2; ++b)
          for (int c = 0; c < 2; ++c)
            s.particles.add(Vec3(0.0095 * a + 0.0003 * b, 0.0095 * b + 0.0002 * c, 0.0095 * c + 0.0001 * a), R5,
                            2500.0, m, Vec3::Zero(), Vec3::Zero(), 1.3 * R5);
      form_bonds(s.bonds, s.particles, bp);
    } else {
      s.particles.add(Vec3::Zero(), R5, 2500.0, m);
      s.particles.add(Vec3(0.006, 0.007, -0.002), R5, 2500.0, m);
      add_bond(s.bonds, s.particles, 0, 1, bp);
    }
    for (auto& mo : s.particles.motion) mo = Motion::fixed;
    s.settings.particle_contacts = false;
    s.settings.dt = dt;
    s.settings.allow_large_dt = true;  // the motion is imposed, not integrated
    const std::vector<Vec3> x0 = s.particles.x;
    Vec3 c = Vec3::Zero();
    for (const Vec3& x : x0) c += x / double(x0.size());
    rigid_motion(s, x0, c, omega, vc, 0.0);
    s.initialise();
    double worst = 0.0;
    const auto steps = static_cast<std::uint64_t>(turns / dt);
    for (std::uint64_t k = 1; k <= steps; ++k) {
      rigid_motion(s, x0, c, omega, vc, k * dt);
      s.evaluate_forces();
      for (std::size_t b = 0; b < s.bonds.size(); ++b)
        worst = std::max({worst, std::abs(s.bonds.tension[b]) / Fscale, s.bonds.shear[b].norm() / Fscale,
                          std::abs(s.bonds.twist[b]) / Mscale, s.bonds.bending[b].norm() / Mscale});
    }
    const std::string name = cluster ? "objectivity/cluster" : "objectivity/pair";
    out.push_back(check_abs(name, "max bond load / strength scale over 3 turns", 0.0, worst, 1e-9));
    if (cluster) out.push_back(at_least(name + "/bonds", "bonds in the cluster", 10.0, double(s.bonds.size())));
  }

  // (2) A loaded pair rotated rigidly keeps its loads, turned with it.
  {
    System s = bonded_pair(bp);
    s.settings.dt = 1e-6;
    s.initialise();
    impose(s, Vec3(2e-5, 3e-5, -1e-5) / (100 * 1e-6), Vec3(2e-3, -3e-3, 4e-3) / (100 * 1e-6));
    s.run(100);
    const double T0 = s.bonds.tension[0], M0 = s.bonds.twist[0];
    const Vec3 S0 = s.bonds.shear[0], B0 = s.bonds.bending[0];
    const std::vector<Vec3> x0 = s.particles.x;
    const Vec3 c = 0.5 * (x0[0] + x0[1]);
    s.settings.dt = dt;
    s.settings.allow_large_dt = true;  // the motion is imposed, not integrated
    const auto steps = static_cast<std::uint64_t>(turns / dt);
    for (std::uint64_t k = 1; k <= steps; ++k) {
      rigid_motion(s, x0, c, omega, vc, k * dt);
      s.evaluate_forces();
    }
    const Mat3 Q = rotation(omega, steps * dt);
    const double err = std::max({std::abs(s.bonds.tension[0] - T0) / std::abs(T0), std::abs(s.bonds.twist[0] - M0) / std::abs(M0),
                                 (s.bonds.shear[0] - Q * S0).norm() / S0.norm(),
                                 (s.bonds.bending[0] - Q * B0).norm() / B0.norm()});
    out.push_back(check_abs("objectivity/loaded_pair", "max relative change of the turned loads over 3 turns", 0.0, err,
                            1e-9));
  }

  // (3) Swapping the storage order of a freely vibrating, spinning bonded pair changes no number.
  {
    auto run = [&](bool swapped) {
      System s;
      const int m = s.materials.add({"bonded", 1e8, 0.3, 2500.0});
      const Vec3 xa(0, 0, 0), xb(0.0098, 0.001, 0.0005);
      const Vec3 va(0.01, -0.02, 0.03), vb(-0.02, 0.01, 0.0), wa(3, 1, -2), wb(-1, 4, 2);
      if (swapped) {
        s.particles.add(xb, 0.004, 2500.0, m, vb, wb);
        s.particles.add(xa, R5, 2500.0, m, va, wa);
      } else {
        s.particles.add(xa, R5, 2500.0, m, va, wa);
        s.particles.add(xb, 0.004, 2500.0, m, vb, wb);
      }
      add_bond(s.bonds, s.particles, 0, 1, bp);
      s.settings.dt = 1e-6;
      s.initialise();
      s.run(5000);
      return s;
    };
    const System a = run(false), b = run(true);
    double diff = 0;
    for (int q = 0; q < 2; ++q)
      diff += (a.particles.x[q] != b.particles.x[1 - q]) + (a.particles.v[q] != b.particles.v[1 - q]) +
              (a.particles.w[q] != b.particles.w[1 - q]) + (a.particles.f[q] != b.particles.f[1 - q]) +
              (a.particles.t[q] != b.particles.t[1 - q]);
    out.push_back(check_abs("objectivity/swap_order", "state entries differing bitwise after 5000 steps", 0.0, diff, 0.0));
  }
  return out;
}

std::vector<CaseResult> bond_energy(const AnyLaw&) {
  // Undamped pair, 0.5 mm apart (no overlap, so no contact), vibrating in all modes; strengths out of reach.
  BondParams bp{1e10, 5e9, 1e12, 1e12, R5, false};
  System s = bonded_pair(bp, R5, 2 * R5 + 5e-4);
  s.particles.v[0] = Vec3(1e-3, -2e-3, 1e-3);
  s.particles.v[1] = Vec3(-1e-3, 2e-3, -1e-3);
  s.particles.w[0] = Vec3(0.3, 0.2, -0.4);
  s.particles.w[1] = Vec3(-0.1, 0.5, 0.2);
  const double omega_max = std::sqrt(2.0 * kA / s.particles.mass[0]);
  s.settings.dt = 2.0 * pi / omega_max / 200.0;
  s.initialise();
  const double e0 = s.kinetic_energy();
  const double omega_min = std::sqrt(2.0 * kT / s.particles.inertia(0));
  const auto steps = static_cast<std::uint64_t>(100.0 * 2.0 * pi / omega_min / s.settings.dt);
  double worst = 0.0;
  for (std::uint64_t k = 0; k < steps; ++k) {
    s.step();
    worst = std::max(worst, std::abs(s.kinetic_energy() + s.bonds.total_energy() - e0) / e0);
  }
  return {check_abs("bond_energy/undamped_pair", "max |E(t) - E(0)| / E(0) over 100 periods", 0.0, worst, 1e-3)};
}

std::vector<CaseResult> paper_bond(const AnyLaw&) {
  // The paper's bond (Table 1): R_B = 1.2 mm, S = 1.2e7 N/m^3, tau_c = 3.869e4 Pa, between R = 3 mm spheres.
  std::vector<CaseResult> out;
  const double R = 0.003, d0 = 2 * R, u = 3e-3, dt = 1e-4;  // 0.3 um per step
  for (double S : {1.2e7, 1.193e7}) {
    BondParams bp{S, S, 7.738e4, 3.869e4, 1.2e-3, false};
    // (a) Sphere 1 moved on a circle about sphere 0 at constant speed, spins held at zero: pure shear.
    System s = bonded_pair(bp, R, d0, 1800.0);
    for (auto& mo : s.particles.motion) mo = Motion::fixed;
    s.settings.dt = dt;
    s.settings.allow_large_dt = true;  // the motion is imposed, not integrated
    s.initialise();
    std::uint64_t k = 0;
    while (s.bonds.intact[0] && k < 100000) {
      ++k;
      const double phi = u * k * dt / d0;
      s.particles.x[1] = d0 * Vec3(std::cos(phi), std::sin(phi), 0);
      s.particles.v[1] = u * Vec3(-std::sin(phi), std::cos(phi), 0);
      s.time = k * dt;
      s.evaluate_forces();
    }
    const std::string tag = S == 1.2e7 ? "S=1.2e7" : "S=1.193e7";
    out.push_back(check_rel("paper_bond/" + tag + "/arc", "shear displacement at break [m] = tau_c/S_t", 3.869e4 / S,
                            u * k * dt, 1e-2));
    if (S == 1.193e7)
      out.push_back(check_rel("paper_bond/eq11", "shear displacement at break [m] vs the paper's 3.243e-3", 3.243e-3,
                              u * k * dt, 1e-2));
    // (b) Sphere 1 translated across the initial axis (spins zero): the axis turns, so the bond's shear
    // displacement is d0 asinh(s/d0) for an offset s; it breaks at s = d0 sinh(tau_c/(S_t d0)).
    System s2 = bonded_pair(bp, R, d0, 1800.0);
    s2.settings.dt = dt;
    s2.settings.allow_large_dt = true;  // the motion is imposed (Motion::fixed), not integrated
    s2.initialise();
    impose(s2, Vec3(0, u, 0), Vec3::Zero());
    k = 0;
    while (s2.bonds.intact[0] && k < 100000) {
      s2.step();
      ++k;
    }
    out.push_back(check_rel("paper_bond/" + tag + "/straight", "offset at break [m] = d0 sinh(tau_c/(S_t d0))",
                            d0 * std::sinh(3.869e4 / S / d0), u * k * dt, 1e-2));
  }
  return out;
}

}  // namespace

std::vector<Group> bond_groups() {
  // The bond law does not depend on the contact law (contacts are off in these cases): law_independent.
  return {
      {"bond_stiffness", "two bonded spheres: axial, shear, twist, bending stiffness (docs/verification.md)", bond_stiffness, true},
      {"bond_strength", "two bonded spheres: each failure mode at its analytic load; none in compression",
       bond_strength, true},
      {"cantilever", "bonded-chain cantilever against the exact discrete beam, n = 1 ... 20", cantilever, true},
      {"objectivity", "bonds under rigid-body motion, loaded pair turned, order swapped", objectivity, true},
      {"bond_energy", "undamped bonded pair conserves kinetic + bond energy", bond_energy, true},
      {"paper_bond", "the paper's bond breaks at tau_c / S_t (Eq. 11)", paper_bond, true},
  };
}

}  // namespace dem::verification

// The model extensions of the diagnosis (docs/diagnosis.md), each against a closed form or a limiting case:
//  - rolling resistance (Ai et al. 2011 type A): a sphere spinning on a fixed sphere without friction
//    is slowed at the constant rate mu_r R* F_n / I and stops at t = I w0 / (mu_r R* F_n); a spin about
//    the contact normal (twisting) is not resisted; mu_r = 0 leaves the spin alone;
//  - the load train: ring-on-ring friction adds mu_b N; a compliant load train in series with a linear
//    specimen of stiffness k_s records k_s k / (k_s + k); a seating slack shifts the curve by d0.
#include <catch2/catch.hpp>

#include <cmath>

#include "experiments/load_train.hpp"
#include "integrate/system.hpp"

using namespace dem;

namespace {
// A sphere of radius r resting under gravity on a fixed sphere of radius R, at the Hertz equilibrium.
System spinning_pair(double mu_r, const Vec3& w0) {
  System s;
  const int m = s.materials.add({"a", 1e7, 0.3, 2000.0});
  s.materials.set_pair_material(m, m, {0.5, 0.0, mu_r});  // frictionless: only the rolling torque acts
  const double r = 0.005, R = 0.05, Rstar = r * R / (r + R);
  const double mass = 2000.0 * 4.0 / 3.0 * pi * r * r * r;
  const double Estar = 1e7 / (2.0 * (1.0 - 0.3 * 0.3));
  const double d = std::pow(mass * 9.81 / (4.0 / 3.0 * Estar * std::sqrt(Rstar)), 2.0 / 3.0);
  s.particles.add(Vec3::Zero(), R, 2000.0, m);
  s.particles.motion[0] = Motion::fixed;
  s.particles.add(Vec3(0, 0, R + r - d), r, 2000.0, m);
  s.particles.w[1] = w0;
  s.settings.gravity = Vec3(0, 0, -9.81);
  s.settings.dt = 0.05 * rayleigh_time(s.materials.material(m), r);
  s.initialise();
  return s;
}
}  // namespace

TEST_CASE("rolling resistance (type A) slows a spin at mu_r R* F_n / I and stops it", "[verification]") {
  const double mu_r = 0.1, r = 0.005, R = 0.05, Rstar = r * R / (r + R);
  const double mass = 2000.0 * 4.0 / 3.0 * pi * r * r * r, inertia = 0.4 * mass * r * r;
  const double rate = mu_r * Rstar * mass * 9.81 / inertia;  // [rad/s^2]
  System s = spinning_pair(mu_r, Vec3(10.0, 0, 0));
  const double t_half = 0.5 * 10.0 / rate;
  s.run(static_cast<std::uint64_t>(std::llround(t_half / s.settings.dt)));
  CHECK(s.particles.w[1].x() == Approx(10.0 - rate * t_half).epsilon(0.01));
  CHECK(std::abs(s.particles.w[1].y()) < 1e-9);
  s.run(static_cast<std::uint64_t>(std::llround(t_half / s.settings.dt)) + 2000);
  // Stopped: type A then chatters within one step's change of spin, M dt / I.
  CHECK(s.particles.w[1].norm() <= 2.0 * rate * s.settings.dt);
}

TEST_CASE("rolling resistance: twisting is not resisted, and mu_r = 0 is the paper's model", "[verification]") {
  System twist = spinning_pair(0.1, Vec3(0, 0, 10.0));
  twist.run(5000);
  CHECK(twist.particles.w[1].z() == Approx(10.0).epsilon(1e-9));
  System off = spinning_pair(0.0, Vec3(10.0, 0, 0));
  off.run(5000);
  CHECK(off.particles.w[1].x() == Approx(10.0).epsilon(1e-9));
}

TEST_CASE("load train: box friction, machine compliance and seating offset against closed forms", "[verification]") {
  std::vector<double> x, f;
  const double ks = 2e4;  // a linear specimen [N/m]
  for (int k = 0; k <= 100; ++k) {
    x.push_back(1e-5 * k);
    f.push_back(ks * x.back());
  }
  ShearBoxConfig::Extensions none;
  const RecordedCurve same = record_through_load_train(none, 100.0, x, f);
  CHECK(same.displacement_m == x);
  CHECK(same.shear_force_N == f);

  ShearBoxConfig::Extensions box;
  box.box_friction = 0.1;
  const RecordedCurve b = record_through_load_train(box, 200.0, x, f);
  CHECK(b.shear_force_N[0] == 0.0);  // not moving yet: no sliding friction
  CHECK(b.shear_force_N[50] == Approx(f[50] + 20.0));

  ShearBoxConfig::Extensions spring;
  spring.machine_compliance = 5e4;
  const RecordedCurve c = record_through_load_train(spring, 100.0, x, f);
  const double slope = (c.shear_force_N[100] - c.shear_force_N[0]) / (c.displacement_m[100] - c.displacement_m[0]);
  CHECK(slope == Approx(ks * 5e4 / (ks + 5e4)).epsilon(1e-12));

  ShearBoxConfig::Extensions slack;
  slack.seating_offset = 3e-4;
  const RecordedCurve d = record_through_load_train(slack, 100.0, x, f, x);
  REQUIRE(d.displacement_m.size() == x.size() + 1);
  CHECK(d.displacement_m[0] == 0.0);
  CHECK(d.shear_force_N[0] == 0.0);
  CHECK(d.displacement_m[1] == Approx(3e-4));  // engages at d0 ...
  CHECK(d.shear_force_N[1] == 0.0);
  CHECK(d.displacement_m[51] == Approx(x[50] + 3e-4));  // ... then the ring's curve, shifted
  CHECK(d.shear_force_N[51] == f[50]);
  CHECK(d.dilation_m.size() == d.displacement_m.size());
}

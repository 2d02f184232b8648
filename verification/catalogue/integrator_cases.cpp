// Integrator checks: free fall (exact under velocity Verlet), a sphere sliding into rolling on a rough
// plane (t = 2 v0/(7 mu g), v = 5 v0/7), energy of elastic frictionless impacts, and the order of
// convergence in dt of an elastic impact (docs/verification.md).
#include <cmath>
#include <string>

#include "catalogue/catalogue.hpp"
#include "experiments/impact.hpp"
#include "integrate/system.hpp"

namespace dem::verification {

namespace {

Material al_alloy() { return {"al_alloy", 7.0e10, 0.30, 2699.0}; }

std::vector<CaseResult> free_fall(const AnyLaw& law) {
  System s;
  s.law = law;
  const int m = s.materials.add(al_alloy());
  s.particles.add(Vec3(0, 0, 10.0), 0.01, 2699.0, m, Vec3(0.3, 0, 2.0));
  s.settings.gravity = Vec3(0, 0, -9.81);
  s.settings.dt = 1e-4;
  s.settings.allow_large_dt = true;  // no contact: the Rayleigh limit does not apply to free flight
  s.initialise();
  const int n = 10000;
  s.run(n);
  const double t = n * 1e-4;
  const double z = 10.0 + 2.0 * t - 0.5 * 9.81 * t * t, vz = 2.0 - 9.81 * t;
  return {check_rel("free_fall/height", "z(t) [m] after 1e4 steps", z, s.particles.x[0].z(), 1e-12),
          check_rel("free_fall/velocity", "vz(t) [m/s]", vz, s.particles.v[0].z(), 1e-12),
          check_rel("free_fall/horizontal", "x(t) [m]", 0.3 * t, s.particles.x[0].x(), 1e-12)};
}

std::vector<CaseResult> sliding_to_rolling(const AnyLaw& law) {
  const double R = 0.01, v0 = 1.0, mu = 0.3, g = 9.81;
  System s;
  s.law = law;
  const Material mat = al_alloy();
  const int m = s.materials.add(mat);
  s.materials.set_pair_material(m, m, {0.5, mu});
  // Start at the static overlap m g = 4/3 E* sqrt(R) d^{3/2}, so there is no bounce to wait out.
  const double mass = mat.density * 4.0 / 3.0 * pi * R * R * R;
  const double d = std::pow(mass * g / (4.0 / 3.0 * wall_young(mat) * std::sqrt(R)), 2.0 / 3.0);
  s.particles.add(Vec3(0, 0, R - d), R, mat.density, m, Vec3(v0, 0, 0));
  s.walls.push_back(make_plane("floor", Vec3::Zero(), Vec3::UnitZ(), m));
  s.settings.gravity = Vec3(0, 0, -g);
  s.settings.dt = 0.1 * rayleigh_time(mat, R);
  s.initialise();
  const double t_expected = 2.0 * v0 / (7.0 * mu * g);
  double t_roll = -1.0, v_roll = 0.0;
  while (s.time < 2.0 * t_expected) {
    s.step();
    const double slip = s.particles.v[0].x() - R * s.particles.w[0].y();
    if (slip < 1e-3 * v0) {
      t_roll = s.time;
      v_roll = s.particles.v[0].x();
      break;
    }
  }
  return {check_rel("sliding_to_rolling/time", "t at which slip stops [s]", t_expected, t_roll, 1e-2),
          check_rel("sliding_to_rolling/velocity", "v at rolling [m/s]", 5.0 * v0 / 7.0, v_roll, 1e-2)};
}

ImpactSetup elastic_impact(bool wall, double steps) {
  ImpactSetup s;
  s.wall = wall;
  s.body1.radius = 0.01;
  s.body1.position = Vec3(0, 0, 0.0101);
  s.body1.velocity = Vec3(0.5, 0, -2.0);
  s.body1.spin = Vec3(0, 20, 0);
  s.body2 = s.body1;
  s.body2.radius = 0.006;
  s.body2.position = Vec3(0.003, 0, -0.006);
  s.body2.velocity = Vec3(-0.2, 0, 1.0);
  s.body2.spin = Vec3::Zero();
  s.restitution = 1.0;
  s.friction = 0.0;
  s.steps_per_contact = steps;
  return s;
}

std::vector<CaseResult> energy(const AnyLaw& law) {
  std::vector<CaseResult> out;
  for (bool wall : {false, true}) {
    const ImpactResult r = run_impact(elastic_impact(wall, 200), law);
    out.push_back(check_rel(std::string("energy/elastic_frictionless/") + (wall ? "wall" : "spheres"),
                            "kinetic energy after [J] (before as expected)", r.energy_before_J, r.energy_after_J,
                            1e-4));
  }
  return out;
}

std::vector<CaseResult> convergence(const AnyLaw& law) {
  // |e_out - 1| for an elastic head-on wall impact at 25 ... 400 steps per contact; least-squares slope in log-log.
  std::vector<double> lx, ly;
  for (double steps : {25.0, 50.0, 100.0, 200.0, 400.0}) {
    ImpactSetup s = elastic_impact(true, steps);
    s.body1.velocity = Vec3(0, 0, -2.0);
    s.body1.spin = Vec3::Zero();
    const ImpactResult r = run_impact(s, law);
    lx.push_back(std::log(r.dt));
    ly.push_back(std::log(std::abs(r.restitution_normal - 1.0)));
  }
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < lx.size(); ++k) {
    mx += lx[k] / lx.size();
    my += ly[k] / ly.size();
  }
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < lx.size(); ++k) {
    sxy += (lx[k] - mx) * (ly[k] - my);
    sxx += (lx[k] - mx) * (lx[k] - mx);
  }
  const double order = sxy / sxx;
  return {check_abs("convergence/elastic_impact", "fitted order of |e_out - 1| in dt (accept 1.8 ... 3)", 2.4, order,
                    0.6)};
}

}  // namespace

std::vector<Group> integrator_groups() {
  return {
      {"free_fall", "free fall is exact under velocity Verlet", free_fall},
      {"sliding_to_rolling", "sphere sliding on a rough plane rolls at 5 v0/7 after 2 v0/(7 mu g)", sliding_to_rolling},
      {"energy", "elastic frictionless impacts conserve kinetic energy", energy},
      {"convergence", "second-order convergence in dt of an elastic impact", convergence},
  };
}

}  // namespace dem::verification

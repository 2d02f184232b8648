// Simulation guards: each stops the run with a message naming the step, the particle or contact and
// the quantity.
#include <catch2/catch.hpp>
#include <cmath>

#include "integrate/system.hpp"

using namespace dem;

namespace {
System two_spheres() {
  System s;
  const int m = s.materials.add({"a", 1e7, 0.3, 2000.0});
  s.particles.add(Vec3(0, 0, 0), 0.005, 2000.0, m);
  s.particles.add(Vec3(0.011, 0, 0), 0.005, 2000.0, m);
  s.settings.dt = 1e-6;
  s.settings.guard_interval = 10;
  return s;
}
// Runs up to `steps` steps; the message of the guard that stopped the run, or "" if none did.
std::string guard_message(System& s, std::uint64_t steps) {
  try {
    s.run(steps);
  } catch (const SimulationError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("guard: a non-finite velocity stops the run naming the particle", "[verification]") {
  System s = two_spheres();
  s.initialise();
  s.particles.v[1] = Vec3(std::nan(""), 0, 0);
  CHECK_THROWS_MATCHES(s.run(10), SimulationError,
                       Catch::Matchers::Predicate<SimulationError>([](const SimulationError& e) {
                         const std::string m = e.what();
                         return m.find("step 10") != std::string::npos && m.find("particle 1") != std::string::npos &&
                                m.find("non-finite") != std::string::npos;
                       }));
}

TEST_CASE("guard: an overlap above the stated fraction of the radius stops the run", "[verification]") {
  System s = two_spheres();
  s.settings.max_overlap_fraction = 0.2;
  s.particles.motion[0] = s.particles.motion[1] = Motion::fixed;
  s.particles.v[1] = Vec3(-1.0, 0, 0);  // driven into sphere 0 at 1 m/s
  s.initialise();
  const std::string message = guard_message(s, 5000);
  CHECK_THAT(message, Catch::Contains("contact of particles 0 and 1") && Catch::Contains("overlaps") &&
                          Catch::Contains("0.2 x the smaller radius"));
}

TEST_CASE("guard: dt above 0.2 x the Rayleigh time is refused unless allowed", "[verification]") {
  System s = two_spheres();
  s.settings.dt = 1e-3;
  CHECK_THROWS_WITH(s.initialise(), Catch::Contains("settings.dt") && Catch::Contains("Rayleigh"));
  System t = two_spheres();
  t.settings.dt = 1e-3;
  t.settings.allow_large_dt = true;
  CHECK_NOTHROW(t.initialise());
}

TEST_CASE("energy: the Hertz strain energy is the integral of the Hertz force", "[verification]") {
  // Simpson's rule on F(d) = 4/3 E* sqrt(R*) d^{3/2} from 0 to delta against 8/15 E* sqrt(R*) delta^{5/2}.
  const double E = 3e7, R = 0.004, delta = 2e-4;
  const int n = 2000;
  PairParams p;
  p.Estar = E;
  ContactState st;
  st.Rstar = R;
  double sum = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    st.overlap = delta * k / n;
    sum += w * HertzNormal::terms(p, st).fn_elastic;
  }
  st.overlap = delta;
  CHECK(sum * delta / n / 3.0 == Approx(HertzNormal::energy(p, st)).epsilon(1e-6));
  CHECK(HertzNormal::energy(p, st) == Approx(8.0 / 15.0 * E * std::sqrt(R) * std::pow(delta, 2.5)).epsilon(1e-14));
}

TEST_CASE("energy audit: a rigid wall that hits a resting sphere elastically gives it 2v and does that work",
          "[verification]") {
  // Closed form (wall of infinite mass, e = 1): the sphere leaves at twice the wall's speed, so the wall
  // did the work 1/2 m (2v)^2 = 2 m v^2 and the audit's balance E - W stays at its start value.
  System s;
  const int m = s.materials.add({"a", 1e7, 0.3, 2000.0});
  s.materials.set_pair_material(m, m, {1.0, 0.0});
  const double R = 0.005, v = 0.2, mass = 2000.0 * 4.0 / 3.0 * pi * R * R * R;
  s.particles.add(Vec3(0, 0, 0.0051), R, 2000.0, m);
  s.walls.push_back(make_plane("piston", Vec3::Zero(), Vec3::UnitZ(), m));
  s.walls[0].velocity = Vec3(0, 0, v);
  s.settings.dt = 0.05 * rayleigh_time(s.materials.material(m), R);
  s.settings.guard_interval = 10;
  s.initialise();
  const double e0 = s.kinetic_energy() + s.elastic_energy();
  while (s.time < 0.01) s.step();
  REQUIRE(s.wall_contact_count() == 0);  // the contact is over
  CHECK(s.particles.v[0].z() == Approx(2.0 * v).epsilon(1e-3));
  CHECK(s.wall_work() == Approx(2.0 * mass * v * v).epsilon(2e-3));
  CHECK(s.kinetic_energy() - e0 == Approx(s.wall_work()).epsilon(2e-3));
}

TEST_CASE("guard: energy growing without work input (dt above the stable limit) stops the run", "[verification]") {
  // Two bonded spheres, no contact law: a linear spring of stiffness K = S_n A between two masses m,
  // omega = sqrt(2K/m). Velocity Verlet is stable only for omega dt < 2; at omega dt = 2.5 the
  // stretch grows without bound and no wall does work, so the energy audit must stop it - long before
  // any value becomes non-finite.
  System s;
  const int m = s.materials.add({"a", 1e7, 0.3, 2000.0});
  const double R = 0.005, mass = 2000.0 * 4.0 / 3.0 * pi * R * R * R;
  s.particles.add(Vec3(0, 0, 0), R, 2000.0, m);
  s.particles.add(Vec3(2 * R + 1e-5, 0, 0), R, 2000.0, m);
  const BondParams bond{1e9, 1e9, 1e30, 1e30, 0.5 * R, false};
  add_bond(s.bonds, s.particles, 0, 1, bond);
  s.particles.v[1] = Vec3(0.01, 0, 0);
  const double K = bond.normal_stiffness * pi * bond.radius * bond.radius;
  s.settings.particle_contacts = false;
  s.settings.allow_large_dt = true;
  s.settings.dt = 2.5 / std::sqrt(2.0 * K / mass);
  s.settings.guard_interval = 1;
  s.initialise();
  const std::string message = guard_message(s, 10000);
  CHECK_THAT(message, Catch::Contains("energy grew") && Catch::Contains("unstable"));
  CHECK(std::isfinite(s.kinetic_energy()));

  // The same pair at omega dt = 0.2 runs 10000 steps without a stop: the audit has no false alarm.
  System t = s;
  t.particles.x[1] = Vec3(2 * R + 1e-5, 0, 0);
  t.bonds.clear();
  add_bond(t.bonds, t.particles, 0, 1, bond);
  t.particles.v[0] = Vec3::Zero();
  t.particles.v[1] = Vec3(0.01, 0, 0);
  t.settings.dt = 0.2 / std::sqrt(2.0 * K / mass);
  t.time = 0;
  t.initialise();
  CHECK_NOTHROW(t.run(10000));
}

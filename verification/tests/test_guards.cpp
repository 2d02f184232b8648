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
  std::string message;
  try {
    s.run(5000);
  } catch (const SimulationError& e) {
    message = e.what();
  }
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

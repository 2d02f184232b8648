// Contact history across neighbour-list rebuilds, and `run_impact` with random valid inputs
// against the Hertz closed forms (Johnson 1985; docs/verification.md).
#include <catch2/catch.hpp>
#include <random>

#include "contact/hertz_closed_form.hpp"
#include "contact/registry.hpp"
#include "experiments/impact.hpp"
#include "integrate/system.hpp"
#include "per_law.hpp"

using namespace dem;

namespace {
// A sphere rolling and sliding over a resting one for many steps; the skin decides how often the
// neighbour list is rebuilt. The contact's tangential history must survive every rebuild.
System grazing_pair(const AnyLaw& law, double skin) {
  System s;
  s.law = law;
  const int m = s.materials.add({"a", 1e8, 0.3, 2000.0});
  s.materials.set_pair_material(m, m, {0.5, 0.8});
  s.particles.add(Vec3(0, 0, 0), 0.01, 2000.0, m);
  s.particles.add(Vec3(0.0, 0.0, 0.0199), 0.01, 2000.0, m, Vec3(0.2, 0.05, -0.01), Vec3(3, -2, 1));
  s.particles.motion[0] = Motion::fixed;
  s.settings.dt = 2e-7;
  s.settings.skin = skin;
  return s;
}

void history_survives_rebuilds(const AnyLaw& law, const std::string&) {
  System often = grazing_pair(law, 1e-6), never = grazing_pair(law, 0.05);
  often.initialise();
  never.initialise();
  int rebuilds_in_contact = 0;
  for (int k = 0; k < 4000; ++k) {
    const auto builds = often.neighbour_builds();
    often.step();
    never.step();
    REQUIRE(often.contact_count() == never.contact_count());
    if (often.neighbour_builds() > builds && never.contact_count() == 1 &&
        never.pair_history(0).tangential.norm() > 0.0)
      ++rebuilds_in_contact;
  }
  CHECK(rebuilds_in_contact > 20);
  CHECK(never.neighbour_builds() == 1);
  // Bitwise: a lost history would change the tangential force at the next step.
  CHECK(often.particles.x[1] == never.particles.x[1]);
  CHECK(often.particles.v[1] == never.particles.v[1]);
  CHECK(often.particles.w[1] == never.particles.w[1]);
  CHECK(often.particles.f[1] == never.particles.f[1]);
}

void random_impacts_are_hertzian(const AnyLaw&, const std::string& law_name) {
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto logu = [&](double lo, double hi) { return lo * std::pow(hi / lo, u(rng)); };
  for (int draw = 0; draw < 20; ++draw) {
    ImpactSetup s;
    s.law = law_name;
    s.wall = draw % 2 == 0;
    s.restitution = 1.0;
    s.friction = 0.0;
    for (ImpactBody* b : {&s.body1, &s.body2}) {
      b->radius = logu(1e-4, 0.1);
      b->density = logu(500, 10000);
      b->young_modulus = logu(1e6, 3e11);
      b->poisson_ratio = -0.5 + 0.99 * u(rng);
    }
    const double v = logu(0.01, 10.0);
    s.body1.position = Vec3(0, 0, s.body1.radius * 1.001);
    s.body1.velocity = Vec3(0, 0, -v);
    s.body2.position = Vec3(0, 0, -s.body2.radius);
    s.body2.velocity = Vec3::Zero();
    s.steps_per_contact = 400;
    const ImpactResult r = run_impact(s);
    INFO("draw " << draw << " wall " << s.wall << " v " << v);
    CHECK(r.max_normal_force_N == Approx(r.hertz_max_force_N).epsilon(5e-3));
    CHECK(r.max_overlap_m == Approx(r.hertz_max_overlap_m).epsilon(5e-3));
    CHECK(r.contact_duration_s == Approx(r.hertz_duration_s).epsilon(5e-3));
    CHECK(r.restitution_normal == Approx(1.0).margin(1e-3));
    // The closed forms themselves, recomputed here from the inputs.
    const double E1 = s.body1.young_modulus / (1 - s.body1.poisson_ratio * s.body1.poisson_ratio);
    const double m1 = s.body1.density * 4.0 / 3.0 * pi * std::pow(s.body1.radius, 3);
    if (s.wall) CHECK(r.hertz_max_overlap_m == Approx(std::pow(15 * m1 * v * v / (16 * E1 * std::sqrt(s.body1.radius)), 0.4)));
  }
}

const auto history_cases =
    dem::testing::enrol_per_law("tangential history is carried across neighbour-list rebuilds", "[verification]",
                                history_survives_rebuilds);
const auto impact_cases = dem::testing::enrol_per_law("random valid impacts agree with the Hertz closed forms",
                                                      "[verification]", random_impacts_are_hertzian);
}  // namespace

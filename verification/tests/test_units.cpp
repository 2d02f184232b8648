// Unit checks that are not catalogue cases: the checks' own logic, mixing typos, bad input.
#include <catch2/catch.hpp>
#include <cmath>

#include "catalogue/catalogue.hpp"
#include "contact/registry.hpp"
#include "experiments/impact.hpp"
#include "materials/materials.hpp"

using namespace dem;

TEST_CASE("the paper's misprinted G* fails the hand-value check", "[verification]") {
  const Material a{"a", 7.0e10, 0.3, 2700}, b{"b", 2.0e11, 0.25, 7800};
  const double hand = 1.1762234824616676e10;
  CHECK(verification::check_rel("g", "G*", hand, mixed_shear(a, b), 1e-12).pass);
  // As printed: G* = (1-nu_i)/G_i + (1-nu_j)/G_j, no inverse.
  const double misprint = (1 - a.poisson_ratio) / a.shear_modulus() + (1 - b.poisson_ratio) / b.shear_modulus();
  CHECK_FALSE(verification::check_rel("g", "G*", hand, misprint, 1e-12).pass);
  // Even with the inverse, (1-nu) in place of (2-nu) is wrong.
  CHECK_FALSE(verification::check_rel("g", "G*", hand, 1.0 / misprint, 1e-12).pass);
}

TEST_CASE("a check never passes on NaN and respects its tolerance", "[verification]") {
  CHECK_FALSE(verification::check_rel("x", "q", 1.0, std::nan(""), 1.0).pass);
  CHECK(verification::check_rel("x", "q", 1.0, 1.004, 5e-3).pass);
  CHECK_FALSE(verification::check_rel("x", "q", 1.0, 1.006, 5e-3).pass);
  CHECK(verification::at_least("x", "q", 80, 80).pass);
  CHECK_FALSE(verification::at_least("x", "q", 80, 79.9).pass);
}

TEST_CASE("damping ratio: closed form and range", "[verification]") {
  CHECK(damping_ratio(1.0) == 0.0);
  CHECK(damping_ratio(0.5) == Approx(std::log(0.5) / std::sqrt(std::log(0.5) * std::log(0.5) + M_PI * M_PI)));
  CHECK_THROWS(damping_ratio(0.0));
  CHECK_THROWS(damping_ratio(1.2));
}

TEST_CASE("Rayleigh time: a hand value, and the shear modulus that gives a time back", "[verification]") {
  // EDEM's T_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766): R = 2 mm, rho = 2600 kg/m^3, nu = 0.3, G = 1e7 Pa.
  Material m{"soil", 2.0 * 1e7 * 1.3, 0.3, 2600.0};
  const double hand = M_PI * 2e-3 * std::sqrt(2600.0 / 1e7) / (0.1631 * 0.3 + 0.8766);
  CHECK(rayleigh_time(m, 2e-3) == Approx(hand).epsilon(1e-14));
  // Kills: an inverse that forgets the square, or the Poisson term.
  CHECK(shear_modulus_for_rayleigh_time(m, 2e-3, hand) == Approx(1e7).epsilon(1e-12));
  m.young_modulus = 2.0 * shear_modulus_for_rayleigh_time(m, 1e-3, 2.5e-5) * 1.3;
  CHECK(rayleigh_time(m, 1e-3) == Approx(2.5e-5).epsilon(1e-12));
}

TEST_CASE("the registry names every law and finds them by name", "[verification]") {
  const auto names = law_names();
  REQUIRE(names.size() == std::tuple_size_v<AllLaws>);
  for (const auto& n : names) {
    const auto law = make_law(n);
    REQUIRE(law.has_value());
    CHECK(law_name(*law) == n);
  }
  CHECK_FALSE(make_law("no_such_law").has_value());
}

TEST_CASE("impact set-ups with bad values are rejected, naming the key", "[verification]") {
  ImpactSetup s;
  s.wall = true;
  s.body1.position = Vec3(0, 0, 0.0101);
  s.body1.velocity = Vec3(0, 0, -1);
  auto message = [&](ImpactSetup t) {
    try {
      validate(t);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(message(s).empty());
  ImpactSetup t = s;
  t.body1.radius = -1;
  CHECK_THAT(message(t), Catch::Contains("impact.body1.radius") && Catch::Contains("-1"));
  t = s;
  t.body1.density = 0;
  CHECK_THAT(message(t), Catch::Contains("impact.body1.density"));
  t = s;
  t.restitution = 1.5;
  CHECK_THAT(message(t), Catch::Contains("impact.contact.restitution") && Catch::Contains("(0, 1]"));
  t = s;
  t.body1.poisson_ratio = 0.5;
  CHECK_THAT(message(t), Catch::Contains("impact.body1.poisson_ratio") && Catch::Contains("(-1, 0.5)"));
  t = s;
  t.friction = -0.1;
  CHECK_THAT(message(t), Catch::Contains("impact.contact.friction"));
  t = s;
  t.law = "bogus";
  CHECK_THAT(message(t), Catch::Contains("impact.contact.law") && Catch::Contains("hertz_mindlin"));
  t = s;
  t.dt = 1e-3;  // far above 0.2 T_R
  CHECK_THROWS_WITH(run_impact(t), Catch::Contains("impact.dt") && Catch::Contains("Rayleigh"));
  t.allow_large_dt = true;
  CHECK_NOTHROW(validate(t));
}

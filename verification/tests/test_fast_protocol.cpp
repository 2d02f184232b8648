// The fast protocol's choices against their closed forms (docs/theory.md, the fast protocol): the
// step from the Rayleigh time and the bonds, the speed from the inertial number, the records at the
// same displacements. Hand numbers, no simulation.
#include <catch2/catch.hpp>

#include <cmath>

#include "experiments/shear_box.hpp"

using namespace dem;

namespace {
constexpr double pi_ = 3.14159265358979323846;
// T_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766) (Li et al. 2005, as docs/theory.md).
double rayleigh(double r, double rho, double G, double nu) { return pi_ * r * std::sqrt(rho / G) / (0.1631 * nu + 0.8766); }
ShearBoxConfig fast(ShearBoxConfig c) {
  c.protocol_profile = "fast";
  return c;
}
}  // namespace

TEST_CASE("fast protocol: the paper's specimen, step by the Rayleigh time and four times the speed", "[fast_protocol]") {
  const ShearBoxConfig paper;  // the paper's parameters: G 2.88 MPa, r 2-4.5 mm, bonds 1.2e7 N/m^3, R_B 1.2 mm
  SECTION("the paper profile is the configuration itself") {
    // Kills: a paper profile that changes the test.
    const ShearBoxConfig t = test_protocol(paper, 400.0);
    CHECK(t.test_dt == paper.test_dt);
    CHECK(t.shear_speed == paper.shear_speed);
    CHECK(t.record_interval == paper.record_interval);
  }
  const ShearBoxConfig t = test_protocol(fast(paper), 400.0);
  // Kills: a step from another radius than the smallest, or another fraction; bonds this soft
  // (sqrt(m/k) ~ 1 ms) do not limit it.
  // (0.175 T_R = 2.97e-5 s moved the paper's 600 N peak by -3.1 %, 2.5e-5 s by -0.1 %.)
  CHECK(t.test_dt == Approx(0.125 * rayleigh(0.002, 1800.0, 2.88e6, 0.3)).epsilon(1e-12));
  CHECK(t.test_dt == Approx(2.122e-5).epsilon(1e-3));  // 0.125 x 1.697e-4 s
  // I = v sqrt(rho A / F) / 10 = 0.83e-3 sqrt(1800 pi 0.032^2 / 400) / 10 = 9.9e-6: the factor is capped at 4.
  CHECK(inertial_number(paper, paper.shear_speed, 400.0) == Approx(0.83e-3 * std::sqrt(1800.0 * pi_ * 0.032 * 0.032 / 400.0) / 10.0));
  CHECK(t.shear_speed == Approx(4.0 * 0.83e-3));
  // Kills: records left at the paper's interval (four times fewer per millimetre).
  CHECK(t.record_interval == Approx(0.01 / 4.0));
  CHECK(t.protocol_profile == "paper");  // resolved: applying it again changes nothing
  CHECK(test_protocol(t, 400.0).shear_speed == t.shear_speed);
}

TEST_CASE("fast protocol: stiff bonds limit the step, the inertial number limits the speed", "[fast_protocol]") {
  ShearBoxConfig c;  // the reduced specimen's numbers (data/synthetic/reduced.toml)
  c.box_radius = 0.016;
  c.radius_min = 0.0015;
  c.radius_max = 0.0025;
  c.bond.normal_stiffness = c.bond.shear_stiffness = 4e8;
  c.shear_speed = 2e-2;
  c.record_interval = 2e-4;
  const double m = 1800.0 * 4.0 / 3.0 * pi_ * std::pow(0.0015, 3), k = 4e8 * pi_ * 1.2e-3 * 1.2e-3;
  // Kills: the bonds ignored (the step would be 0.125 T_R = 1.59e-5 s; at 2.2e-5 s the peaks moved by -1.4 %),
  // or the bond's mode taken from the largest sphere.
  CHECK(bond_time(c) == Approx(std::sqrt(m / k)).epsilon(1e-12));
  const ShearBoxConfig t = test_protocol(fast(c), 50.0);
  CHECK(t.test_dt == Approx(0.125 * std::sqrt(m / k)).epsilon(1e-12));
  CHECK(t.test_dt < 0.125 * rayleigh(0.0015, 1800.0, 2.88e6, 0.3));
  // At 150 N, I0 = 2e-2 sqrt(1800 pi 0.016^2 / 150) / 10 = 1.96e-4: the factor is 2.5e-4 / I0 = 1.27, not 4.
  const ShearBoxConfig t150 = test_protocol(fast(c), 150.0);
  const double I0 = 2e-2 * std::sqrt(1800.0 * pi_ * 0.016 * 0.016 / 150.0) / 10.0;
  CHECK(t150.shear_speed == Approx(2e-2 * 2.5e-4 / I0).epsilon(1e-12));
  CHECK(inertial_number(t150, t150.shear_speed, 150.0) == Approx(2.5e-4).epsilon(1e-12));
  CHECK(t150.record_interval * t150.shear_speed == Approx(c.record_interval * c.shear_speed));
  // At 50 N, I0 = 3.40e-4 is already above the limit: the configured speed.
  CHECK(t.shear_speed == c.shear_speed);
  SECTION("a configured speed beyond the limit is never lowered") {
    // Kills: a factor below 1 (a "fast" profile slower than the configuration).
    ShearBoxConfig quick = fast(c);
    quick.shear_speed = 0.2;
    CHECK(test_protocol(quick, 50.0).shear_speed == 0.2);
  }
  SECTION("without bonds the Rayleigh time alone sets the step") {
    ShearBoxConfig loose = fast(c);
    loose.bonds_enabled = false;
    CHECK(test_protocol(loose, 50.0).test_dt == Approx(0.125 * rayleigh(0.0015, 1800.0, 2.88e6, 0.3)).epsilon(1e-12));
  }
  SECTION("a stiffer material gets a smaller step") {
    // Kills: a step fixed once (a calibration's probes of a larger G would run beyond 0.2 T_R).
    ShearBoxConfig stiff = fast(c);
    stiff.bonds_enabled = false;
    stiff.soil.young_modulus *= 4.0;
    CHECK(test_protocol(stiff, 50.0).test_dt == Approx(0.125 * rayleigh(0.0015, 1800.0, 4 * 2.88e6, 0.3)).epsilon(1e-12));
  }
}

TEST_CASE("fast protocol: refusals name the key", "[fast_protocol]") {
  ShearBoxConfig c;
  c.protocol_profile = "quick";
  CHECK_THROWS_WITH(validate(c), Catch::Contains("protocol.profile") && Catch::Contains("paper, fast"));
  c.protocol_profile = "fast";
  c.test_dt = 2e-5;
  CHECK_THROWS_WITH(validate(c), Catch::Contains("protocol.test_dt") && Catch::Contains("profile"));
}

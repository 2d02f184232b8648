// The porosity of the rings (ring_region_porosity) against spherical-cap closed forms: the part of a sphere
// of radius r below a plane at a height a below its top is V - pi a^2 (3 r - a) / 3.
#include <catch2/catch.hpp>

#include <cmath>

#include "experiments/shear_box.hpp"

namespace {
constexpr double pi = 3.14159265358979323846;
dem::Particles one_sphere(double z, double r) {
  dem::Particles p;
  p.add(dem::Vec3(0.001, -0.002, z), r, 1000.0, 0, dem::Vec3::Zero(), dem::Vec3::Zero(), r);
  return p;
}
double solid_of(double porosity, double R, double H) { return (1.0 - porosity) * pi * R * R * H; }
}  // namespace

TEST_CASE("porosity of the rings: a sphere wholly inside counts whole", "[verification]") {
  const double R = 0.02, H = 0.03, r = 0.004;
  const double phi = dem::ring_region_porosity(one_sphere(0.015, r), pi * R * R, H);
  CHECK(solid_of(phi, R, H) == Approx(4.0 / 3.0 * pi * r * r * r).epsilon(1e-12));
}

TEST_CASE("porosity of the rings: a sphere cut by the top plane counts by its part below it", "[verification]") {
  const double R = 0.02, H = 0.03, r = 0.004;
  // Centre on the plane: half. (Counting spheres by their centre gives all or nothing.)
  CHECK(solid_of(dem::ring_region_porosity(one_sphere(H, r), pi * R * R, H), R, H) ==
        Approx(2.0 / 3.0 * pi * r * r * r).epsilon(1e-12));
  // Centre r/2 below the plane: the cap above has a = r/2, volume 5 pi r^3 / 24, so 27 pi r^3 / 24 is inside.
  // (Taking the cap instead of its complement gives 5/24.)
  CHECK(solid_of(dem::ring_region_porosity(one_sphere(H - 0.5 * r, r), pi * R * R, H), R, H) ==
        Approx(27.0 / 24.0 * pi * r * r * r).epsilon(1e-12));
  // Wholly above: nothing.
  CHECK(dem::ring_region_porosity(one_sphere(H + 1.01 * r, r), pi * R * R, H) == 1.0);
}

TEST_CASE("porosity of the rings: the base plane cuts too", "[verification]") {
  // A sphere pressed 0.7 r into the base (centre at 0.3 r): the cap below z = 0 (a = 0.7 r) is outside.
  // (A region cut only at its top would count the whole sphere.)
  const double R = 0.02, H = 0.03, r = 0.004, a = 0.7 * r;
  const double inside = 4.0 / 3.0 * pi * r * r * r - pi * a * a * (3.0 * r - a) / 3.0;
  CHECK(solid_of(dem::ring_region_porosity(one_sphere(0.3 * r, r), pi * R * R, H), R, H) == Approx(inside).epsilon(1e-12));
}

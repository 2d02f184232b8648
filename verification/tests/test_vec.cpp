// The vector helpers of core/vec.hpp against closed forms: Rodrigues' rotation and the projection that
// puts a turned history back into the tangent plane.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "core/vec.hpp"

using dem::AxisRotation;
using dem::Vec3;

TEST_CASE("axis rotation: Rodrigues' formula against closed forms", "[verification]") {
  const double pi = std::acos(-1.0);
  // A quarter turn about +z takes +x to +y (a sign slip in the sin term gives -y).
  const Vec3 q = AxisRotation(Vec3::UnitZ(), 0.5 * pi)(Vec3::UnitX());
  CHECK(q.x() == Approx(0.0).margin(1e-15));
  CHECK(q.y() == Approx(1.0).epsilon(1e-15));
  // About a tilted axis by 0.3 rad: the part along the axis is kept (kills a missing k (k.v)(1 - cos a)
  // term), the length is kept, and the part normal to the axis turns by exactly the angle.
  const Vec3 k = Vec3(1.0, 2.0, -2.0) / 3.0, v(0.4, -1.1, 0.7);
  const double a = 0.3;
  const AxisRotation turn(k, a);
  const Vec3 w = turn(v);
  CHECK(w.dot(k) == Approx(v.dot(k)).epsilon(1e-14));
  CHECK(w.norm() == Approx(v.norm()).epsilon(1e-14));
  const Vec3 pv = v - k * v.dot(k), pw = w - k * w.dot(k);
  CHECK(std::acos(pv.normalized().dot(pw.normalized())) == Approx(a).epsilon(1e-12));
  CHECK(pv.cross(pw).dot(k) > 0.0);  // counter-clockwise about k
  // One rotation turns every vector the same way: two vectors keep their dot product.
  const Vec3 u(-0.2, 0.5, 1.9);
  CHECK(turn(u).dot(w) == Approx(u.dot(v)).epsilon(1e-14));
}

TEST_CASE("into the tangent plane: normal to n with the length kept", "[verification]") {
  const Vec3 n = Vec3(0.0, 0.6, 0.8), v(1.0, 2.0, 0.5);
  const Vec3 p = dem::into_tangent_plane(v, n);
  CHECK(p.dot(n) == Approx(0.0).margin(1e-15));
  CHECK(p.norm() == Approx(v.norm()).epsilon(1e-15));
  CHECK(dem::into_tangent_plane(n * 2.0, n).norm() == 0.0);  // all along n: nothing left to keep
}

TEST_CASE("the small-turn cosine and sine: within one ulp of the C library's", "[verification]") {
  // core/small_turn.hpp's series up to 0.01 rad: a wrong last coefficient shows only near the top of the
  // range (cos's a^6/720 is 1.4e-15 there, 13 ulps; sin's a^7/5040 taken as a^7/720, 10 ulps), so the
  // whole range is swept, both signs; beyond it the C library's values come back unchanged.
  int worst_c = 0, worst_s = 0;
  for (int k = -1000; k <= 1000; ++k) {
    const double a = dem::small_turn_max * k / 1000.0;
    const dem::CosSin cs = dem::turn_cos_sin(a);
    const auto ulps = [](double x, double ref) {
      return ref == 0.0 ? (x == 0.0 ? 0 : 1000) : int(std::abs(x - ref) / std::abs(std::nextafter(ref, 2.0 * ref) - ref) + 0.5);
    };
    worst_c = std::max(worst_c, ulps(cs.c, std::cos(a)));
    worst_s = std::max(worst_s, ulps(cs.s, std::sin(a)));
  }
  CHECK(worst_c <= 1);
  CHECK(worst_s <= 1);
  for (double a : {0.0100001, 0.3, -2.0, 7.5}) {
    CHECK(dem::turn_cos_sin(a).c == std::cos(a));
    CHECK(dem::turn_cos_sin(a).s == std::sin(a));
  }
  CHECK(std::isnan(dem::turn_cos_sin(std::nan("")).c));
}

// Wall primitives: closest-point contact geometry against hand-computed cases, and prescribed motion.
#include <catch2/catch.hpp>

#include "integrate/system.hpp"
#include "walls/walls.hpp"

using namespace dem;

TEST_CASE("plane: one-sided overlap and normal", "[verification]") {
  const Wall w = make_plane("floor", Vec3(0, 0, 1), Vec3(0, 0, 2), 0);
  WallTouch t;
  REQUIRE(touch(w, Vec3(5, -3, 1.004), 0.005, t));
  CHECK(t.overlap == Approx(0.001));
  CHECK(t.n == Vec3(0, 0, -1));
  CHECK_FALSE(touch(w, Vec3(0, 0, 1.006), 0.005, t));
}

TEST_CASE("disc: face, rim edge, and beyond the rim", "[verification]") {
  const Wall w = make_disc("lid", Vec3(0, 0, 0), Vec3(0, 0, 1), 0.03, 0);
  WallTouch t;
  // Over the face, from below: overlap R - |z|, normal towards the disc (+z).
  REQUIRE(touch(w, Vec3(0.01, 0.0, -0.004), 0.005, t));
  CHECK(t.overlap == Approx(0.001));
  CHECK(t.n.z() == Approx(1.0));
  // Beside the rim, in its plane: the edge point (0.03, 0, 0) is the closest.
  REQUIRE(touch(w, Vec3(0.034, 0.0, 0.0), 0.005, t));
  CHECK(t.overlap == Approx(0.001));
  CHECK(t.n.x() == Approx(-1.0));
  // Diagonally off the rim edge: distance sqrt(0.003^2 + 0.003^2).
  REQUIRE(touch(w, Vec3(0.033, 0.0, 0.003), 0.005, t));
  CHECK(t.overlap == Approx(0.005 - std::sqrt(2.0) * 0.003));
  CHECK_FALSE(touch(w, Vec3(0.036, 0.0, 0.0), 0.005, t));
}

TEST_CASE("annulus: the hole is open, its inner edge is a wall", "[verification]") {
  const Wall w = make_annulus("rim", Vec3(0, 0, 0.0127), Vec3(0, 0, 1), 0.032, 0.040, 0);
  WallTouch t;
  CHECK_FALSE(touch(w, Vec3(0.0, 0.0, 0.0127), 0.005, t));  // in the hole, far from the edge
  REQUIRE(touch(w, Vec3(0.029, 0.0, 0.0127), 0.005, t));    // 3 mm inside the inner edge
  CHECK(t.overlap == Approx(0.002));
  CHECK(t.n.x() == Approx(1.0));
  REQUIRE(touch(w, Vec3(0.0, 0.035, 0.0167), 0.005, t));    // above the ring face
  CHECK(t.overlap == Approx(0.001));
  CHECK(t.n.z() == Approx(-1.0));
}

TEST_CASE("inner cylinder: lateral surface and its rims", "[verification]") {
  const Wall w = make_cylinder("ring", Vec3(0, 0, 0), Vec3(0, 0, 1), 0.032, 0.0127, 0);
  WallTouch t;
  REQUIRE(touch(w, Vec3(0.0, 0.028, 0.006), 0.005, t));
  CHECK(t.overlap == Approx(0.001));
  CHECK(t.n.y() == Approx(1.0));
  CHECK_FALSE(touch(w, Vec3(0.0, 0.026, 0.006), 0.005, t));
  // Above the top rim: the closest point is the rim circle at z = 0.0127.
  REQUIRE(touch(w, Vec3(0.0, 0.030, 0.0147), 0.005, t));
  CHECK(t.overlap == Approx(0.005 - std::sqrt(0.002 * 0.002 + 0.002 * 0.002)));
}

TEST_CASE("rectangle: face, edges, corner, and a tilted in-plane direction", "[verification]") {
  // A face of a square box: x = 0.03, |y| <= 0.03 (u), |z - 0.01| <= 0.01 (v = axis x u = z).
  const Wall w = make_rectangle("face", Vec3(0.03, 0, 0.01), Vec3(1, 0, 0), Vec3(0, 1, 0), 0.03, 0.01, 0);
  WallTouch t;
  REQUIRE(touch(w, Vec3(0.026, 0.02, 0.005), 0.005, t));  // over the face, from inside the box
  CHECK(t.overlap == Approx(0.001));
  CHECK(t.n.x() == Approx(1.0));
  // Beyond the top edge (z = 0.02): the edge point is the closest (a face taken as an infinite plane
  // would give overlap 0.002 here; one with u and v swapped would not reach the edge at 0.02).
  REQUIRE(touch(w, Vec3(0.027, 0.0, 0.023), 0.005, t));
  CHECK(t.overlap == Approx(0.005 - std::sqrt(0.003 * 0.003 + 0.003 * 0.003)));
  // Off the corner (y = 0.03, z = 0.02), diagonally: distance sqrt(3) 0.002.
  REQUIRE(touch(w, Vec3(0.028, 0.032, 0.022), 0.005, t));
  CHECK(t.overlap == Approx(0.005 - std::sqrt(3.0) * 0.002));
  CHECK_FALSE(touch(w, Vec3(0.026, 0.036, 0.01), 0.005, t));  // beside the face, past its side
  // In-plane direction given off the plane: only its part in the plane counts.
  const Wall tilted = make_rectangle("t", Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(1, 0, 5), 0.02, 0.01, 0);
  CHECK(tilted.u.isApprox(Vec3(1, 0, 0)));
  CHECK(touch(tilted, Vec3(0.019, 0.0, 0.003), 0.005, t));
  CHECK_FALSE(touch(tilted, Vec3(0.0, 0.019, 0.0), 0.005, t));  // beyond half_v = 0.01 along y
  CHECK_THROWS_AS(make_rectangle("bad", Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(1, 0, 0), 0.02, 0.01, 0, 0.03, 0.005),
                  std::invalid_argument);
}

TEST_CASE("rectangle with a hole: a rim frame whose opening is free and whose inner edges are walls",
          "[verification]") {
  // The rim of a 60 x 40 mm box at z = 0.0127: opening |x| < 0.03, |y| < 0.02, frame out to 0.05 x 0.04.
  const Wall w =
      make_rectangle("rim", Vec3(0, 0, 0.0127), Vec3(0, 0, 1), Vec3(1, 0, 0), 0.05, 0.04, 0, 0.03, 0.02);
  WallTouch t;
  CHECK_FALSE(touch(w, Vec3(0.0, 0.0, 0.0127), 0.005, t));  // in the opening, far from its edges
  // 3 mm inside the edge x = 0.03, nearer it than y = 0.02: the edge x = 0.03 pushes back along -x.
  REQUIRE(touch(w, Vec3(0.027, 0.0, 0.0127), 0.005, t));
  CHECK(t.overlap == Approx(0.002));
  CHECK(t.n.x() == Approx(1.0));
  // Nearer the long edge y = 0.02 (gap 0.002 against 0.004 to x = 0.03): that edge, not the other.
  REQUIRE(touch(w, Vec3(0.026, 0.018, 0.0127), 0.005, t));
  CHECK(t.overlap == Approx(0.003));
  CHECK(t.n.y() == Approx(1.0));
  REQUIRE(touch(w, Vec3(0.04, 0.0, 0.0167), 0.005, t));  // above the frame
  CHECK(t.overlap == Approx(0.001));
  CHECK(t.n.z() == Approx(-1.0));
}

TEST_CASE("a moving wall drags a resting sphere through friction", "[verification]") {
  System s;
  const int m = s.materials.add({"a", 1e7, 0.3, 2000.0});
  s.materials.set_pair_material(m, m, {0.5, 0.5});
  const double R = 0.005, mass = 2000.0 * 4.0 / 3.0 * pi * R * R * R;
  const double d = std::pow(mass * 9.81 / (4.0 / 3.0 * wall_young(s.materials.material(m)) * std::sqrt(R)), 2.0 / 3.0);
  s.particles.add(Vec3(0, 0, R - d), R, 2000.0, m);
  s.walls.push_back(make_plane("belt", Vec3::Zero(), Vec3::UnitZ(), m));
  s.walls[0].velocity = Vec3(0.1, 0, 0);  // a horizontal belt: moving in its own plane
  s.settings.gravity = Vec3(0, 0, -9.81);
  s.settings.dt = 0.1 * rayleigh_time(s.materials.material(m), R);
  s.initialise();
  // Sliding phase: the sphere is accelerated by mu g (and spun); it must gain speed along +x.
  s.run(200);
  CHECK(s.particles.v[0].x() > 0.0);
  CHECK(s.walls[0].force.x() < 0.0);  // the reaction on the belt opposes its motion
  CHECK(s.walls[0].force.x() == Approx(-s.particles.f[0].x()).epsilon(1e-9));
}

TEST_CASE("a sphere on the seam of two stacked rings is one contact, not two", "[verification]") {
  // Lower ring z in [0, 12.7 mm], upper ring above it, flush: a sphere pressed against the wall at the
  // seam must feel the force of one flat wall. Compare with a single tall ring.
  auto radial_force = [](bool split, double merge_deg) {
    System s;
    const int m = s.materials.add({"a", 1e7, 0.3, 2000.0});
    s.materials.set_pair_material(m, m, {0.5, 0.5});
    if (split) {
      s.walls.push_back(make_cylinder("lower", Vec3::Zero(), Vec3::UnitZ(), 0.032, 0.0127, m));
      s.walls.push_back(make_cylinder("upper", Vec3(0, 0, 0.0127), Vec3::UnitZ(), 0.032, 0.0127, m));
      s.walls.push_back(make_annulus("rim", Vec3(0, 0, 0.0127), Vec3::UnitZ(), 0.032, 0.045, m));
    } else {
      s.walls.push_back(make_cylinder("ring", Vec3::Zero(), Vec3::UnitZ(), 0.032, 0.0254, m));
    }
    s.particles.add(Vec3(0.032 - 0.003 + 1e-5, 0, 0.0127 + 2e-4), 0.003, 2000.0, m);
    s.particles.motion[0] = Motion::fixed;
    s.settings.dt = 1e-6;
    s.settings.wall_merge_angle_deg = merge_deg;
    s.initialise();
    return s.particles.f[0];
  };
  const Vec3 one = radial_force(false, 30.0), seam = radial_force(true, 30.0), doubled = radial_force(true, 0.0);
  CHECK(seam.x() == Approx(one.x()).epsilon(1e-12));
  CHECK(seam.z() == Approx(one.z()).margin(1e-12));
  CHECK(doubled.norm() > 1.2 * one.norm());  // without the merge the rim edges add a second, tilted contact
}

TEST_CASE("a wall moving towards a resting sphere is seen in time (wall motion uses up the skin)", "[verification]") {
  System s;
  const int m = s.materials.add({"a", 1e7, 0.3, 2000.0});
  s.particles.add(Vec3(0, 0, 0.02), 0.005, 2000.0, m);
  s.walls.push_back(make_plane("piston", Vec3::Zero(), Vec3::UnitZ(), m));
  s.walls[0].velocity = Vec3(0, 0, 0.5);
  s.settings.dt = 1e-6;
  s.settings.skin = 1e-3;
  s.initialise();
  // The gap of 15 mm closes after 0.03 s; from then on the wall must push the sphere.
  double first_contact = -1.0;
  while (s.time < 0.035 && first_contact < 0.0) {
    s.step();
    if (s.wall_contact_count() > 0) first_contact = s.time;
  }
  CHECK(first_contact == Approx(0.03).margin(2e-6));
  CHECK(s.neighbour_builds() > 10);
}

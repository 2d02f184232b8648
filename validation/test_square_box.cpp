// Gated physics of square and rectangular boxes (docs/validation.md, square and rectangular boxes): the
// checks of the cylinder (the normal stress held, no escapes, the two halves' forces balanced) on a
// 60 x 60 mm box of the paper's soil and on a small rectangle, plus what only a box with corners can get
// wrong: a sphere in a corner pressed by two faces at once, and the faces that move with the upper half.
#include <catch2/catch.hpp>
#include <omp.h>

#include "core/parallel.hpp"
#include "experiments/shear_box.hpp"
#include "records.hpp"
#include "small_rig.hpp"

using namespace dem;

namespace {
// Largest sphere-wall overlap over the radius, over every wall of the rig: checked on the bed settled
// under gravity, where a sphere in a corner held by one face only would sink into the other. (Under
// 160 kPa this soil's soft Hertz contacts reach 25 % at the base and faces alike: the physics, not a leak.)
double max_wall_overlap_ratio(const System& s) {
  double worst = 0.0;
  WallTouch t;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    for (const Wall& w : s.walls)
      if (touch(w, s.particles.x[i], s.particles.radius[i], t)) worst = std::max(worst, t.overlap / s.particles.radius[i]);
  return worst;
}

void check_shear(const ShearResult& r, double load) {
  INFO("load " << load << " N");
  REQUIRE(r.records.size() > 20);
  CHECK(r.mean_normal_force_N == Approx(load).epsilon(1e-2));  // the normal stress held within 1 %
  CHECK(r.max_escaped == 0);
  double diff = 0.0, scale = 0.0;
  for (const auto& q : r.records) {
    diff += (q.shear_force_N - q.fixed_part_force_N) / r.records.size();
    scale += std::abs(q.shear_force_N) / r.records.size();
  }
  CHECK(std::abs(diff) < 1e-2 * scale);  // moving and fixed halves balance, up to the sample's inertia
  CHECK(r.records.back().shear_force_N > r.records.front().shear_force_N);
  // The upper half moves as one: every face of the ring and its rim at the shear speed, so the shear
  // displacement is the same from any of them.
  CHECK(r.records.back().shear_displacement_m > 0.0);
}
}  // namespace

TEST_CASE("square box 60 x 60 mm: the paper's soil settles to its porosity and shears with the cylinder's physics",
          "[validation]") {
  ShearBoxConfig c;  // the paper's parameters (Table 1) in a BS 1377-7 small box
  c.shape = "square";
  c.box_length = 0.060;
  c.shear_distance = 1e-3;
  c.shear_speed = 3.32e-3;
  c.record_interval = 2e-3;
  const Sample sample = prepare_sample(c);
  const SampleReport& rep = sample.report;
  INFO("particles " << rep.particles << " porosity in the rings " << rep.porosity_in_rings);
  REQUIRE(sample.system.walls.size() == rig::count + 2 * rig::extra_faces);
  CHECK(rep.settled);
  // Frictionless deposition fills the square rings to the target as it fills the cylinder's.
  CHECK(rep.porosity_in_rings == Approx(c.fill_porosity).margin(0.01));
  CHECK(rep.particles > 250);
  CHECK(max_wall_overlap_ratio(sample.system) < 0.05);
  const double area = section(c).area();
  CHECK(area == Approx(0.0036).epsilon(1e-12));
  for (double stress : {160e3, 60e3}) {  // normal stresses [Pa] as a lab gives them, applied as forces
    const double load = stress * area;
    ShearTestState st = start_shear_test(sample, c, load);
    continue_shear_test(st, c);
    check_shear(st.result, load);
    // Every face of the upper ring moved with it; the lower ring's faces did not move.
    const double moved = st.system.walls[rig::upper_ring].origin.x() - sample.system.walls[rig::upper_ring].origin.x();
    CHECK(moved == Approx(c.shear_distance).epsilon(1e-3));
    each_wall_of(st.system, rig::upper_ring, [&](std::size_t w) {
      CHECK(st.system.walls[w].origin.x() - sample.system.walls[w].origin.x() == Approx(moved).epsilon(1e-9));
    });
    each_wall_of(st.system, rig::lower_ring, [&](std::size_t w) {
      CHECK(st.system.walls[w].origin.x() == sample.system.walls[w].origin.x());
    });
  }
}

TEST_CASE("rectangular box: the two sides are used, the shear is balanced, and 1 and 2 threads agree bit for bit",
          "[validation]") {
  ShearBoxConfig c = validation::small_rig();  // the cylinder's thread-test rig, every OpenMP loop split
  c.shape = "rectangle";
  c.box_length = 0.036;
  c.box_width = 0.026;
  c.shear_distance = 5e-4;
  const BoxSection b = section(c);
  CHECK(b.half_x == 0.018);
  CHECK(b.half_y == 0.013);
  // Every sphere lies within the rectangle (a box taken as the square of box_length would not hold this).
  const std::size_t saved = parallel_threshold();
  parallel_threshold() = 1;
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    const Sample s = prepare_sample(c);
    return std::pair{s, run_shear_test(s, c, 80.0)};
  };
  const auto [s1, r1] = run(1);
  const auto [s2, r2] = run(2);
  parallel_threshold() = saved;
  omp_set_num_threads(2);
  for (std::size_t i = 0; i < s1.system.particles.size(); ++i) {
    const Vec3& x = s1.system.particles.x[i];
    REQUIRE(std::abs(x.y()) < b.half_y);
    REQUIRE(std::abs(x.x()) < b.half_x);
  }
  CHECK(s1.report.particles > 60);
  CHECK(max_wall_overlap_ratio(s1.system) < 0.05);
  check_shear(r1, 80.0);
  REQUIRE(r1.records.size() == r2.records.size());
  CHECK(validation::records_differing(r1, r2) == 0);
  CHECK(s1.report.bed_height_m == s2.report.bed_height_m);
}

TEST_CASE("box shape: refused values name the key, the value and what is allowed", "[validation]") {
  ShearBoxConfig c;
  c.shape = "hexagon";
  CHECK_THROWS_WITH(validate(c), Catch::Contains("geometry.shape = \"hexagon\"") && Catch::Contains("cylinder, square, rectangle"));
  c.shape = "rectangle";
  c.box_width = 0.0;
  CHECK_THROWS_WITH(validate(c), Catch::Contains("geometry.box_width = 0"));
  c.box_width = 0.006;  // narrower than two of the largest spheres
  CHECK_THROWS_WITH(validate(c), Catch::Contains("particles.radius_max") && Catch::Contains("half the shorter side"));
}

// The loading disk faced with spheres (geometry.disk_face = "spheres", the paper's "disk made of spherical
// elements"): its force balance on the small rig. Each check names the mistake it catches.
#include <catch2/catch.hpp>

#include <cmath>

#include "experiments/shear_box.hpp"
#include "io/shear_config.hpp"
#include "io/toml_config.hpp"

namespace {
dem::ShearBoxConfig small_rig() {
  const std::string dir = std::string(SHEARBOX_DATA_DIR) + "/golden/";
  auto cfg = dem::io::read_series(dem::io::parse_toml(dir + "small.toml")).box;
  cfg.disk_face = "spheres";
  cfg.disk_sphere_radius = 0.0015;
  cfg.shear_distance = 1e-3;
  return cfg;
}
}  // namespace

TEST_CASE("a disk faced with spheres carries the load through them and moves them rigidly", "[validation][disk]") {
  dem::ShearBoxConfig c = small_rig();
  c.bond_stage = "after_consolidation";  // bonds formed with the face spheres present
  const dem::Sample sample = dem::prepare_sample(c);
  const double load = 100.0;
  dem::ShearTestState st = dem::start_shear_test(sample, c, load);
  const std::size_t soil = sample.system.particles.size(), n = st.system.particles.size();
  REQUIRE(n > soil + 20);  // a layer of face spheres under the plate
  const dem::Wall& disk = st.system.walls[dem::rig::disk];
  std::vector<dem::Vec3> offset;  // face sphere position relative to the disk
  for (std::size_t i = soil; i < n; ++i) {
    offset.push_back(st.system.particles.x[i] - disk.origin);
    // Within the disk, below the plate, not touching it (nor each other: checked by their spacing).
    CHECK(std::hypot(offset.back().x(), offset.back().y()) <= c.box_radius - c.disk_clearance - c.disk_sphere_radius);
    CHECK(-offset.back().z() > c.disk_sphere_radius);
  }
  dem::continue_shear_test(st, c);
  const dem::ShearResult& r = st.result;
  REQUIRE(r.records.size() > 50);
  // The load is held: the face spheres' contact forces are the disk's (ignoring them lets the disk sink
  // through the soil with nothing holding it).
  CHECK(r.mean_normal_force_N == Approx(load).epsilon(1e-2));
  // The soil touches the face spheres, not the plate behind them (holes too large would let it through).
  CHECK(std::abs(st.system.walls[dem::rig::disk].force.z()) < 1e-3 * load);
  // The face spheres moved with the disk, down with it under the load and along x with the ring.
  for (std::size_t i = soil; i < n; ++i) {
    const dem::Vec3 now = st.system.particles.x[i] - st.system.walls[dem::rig::disk].origin;
    CHECK((now - offset[i - soil]).norm() < 1e-9);
  }
  // The moving part balances the fixed part on time average (the disk's x force left out of the moving
  // part would leave the imbalance of the disk's share).
  double diff = 0.0, scale = 0.0, disk_share = 0.0;
  for (const auto& q : r.records) {
    diff += (q.shear_force_N - q.fixed_part_force_N) / r.records.size();
    scale += std::abs(q.shear_force_N) / r.records.size();
    disk_share += q.force_disk_N / r.records.size();
  }
  CHECK(std::abs(diff) < 1e-2 * scale);
  CHECK(std::abs(disk_share) > 5e-2 * scale);  // the rough face drags the top layer
  // No bond joins the soil to the disk.
  for (const auto& pr : st.system.bonds.pair) CHECK(pr.j < soil);
  CHECK(r.bonds_formed_at_load > 0);
  CHECK(r.max_escaped == 0);
}

TEST_CASE("a disk faced with spheres is refused where it cannot work, naming the key", "[validation][disk]") {
  dem::ShearBoxConfig c = small_rig();
  c.disk_moves_with_ring = false;
  CHECK_THROWS_WITH(dem::validate(c), Catch::Contains("disk_moves_with_ring") && Catch::Contains("spheres"));
  c = small_rig();
  c.disk_sphere_radius = 7.0 * c.radius_min;
  CHECK_THROWS_WITH(dem::validate(c), Catch::Contains("disk_sphere_radius"));
  c = small_rig();
  c.disk_face = "rough";
  CHECK_THROWS_WITH(dem::validate(c), Catch::Contains("disk_face") && Catch::Contains("plate, spheres"));
}

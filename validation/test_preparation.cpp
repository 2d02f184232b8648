// Sample preparation to the paper's porosity (docs/validation.md, the choices the paper leaves open): the
// paper fills both rings and gives a porosity of 0.415 before the load (Table 1). Frictionless deposition
// must reach it within 0.01 in the rings on the small rig, settle to the paper's speed criterion with the
// friction restored, and give a bed whose bonds only break; the default gravity fill on the same seed
// must not reach it (the two preparations are told apart).
#include <catch2/catch.hpp>

#include <cmath>

#include "experiments/shear_box.hpp"
#include "io/shear_config.hpp"
#include "io/toml_config.hpp"

namespace {
dem::ShearBoxConfig small_rig(const std::string& preparation) {
  const std::string dir = std::string(SHEARBOX_DATA_DIR) + "/golden/";
  auto cfg = dem::io::read_series(dem::io::parse_toml(dir + "small.toml")).box;
  cfg.preparation = preparation;
  // The settling caps of the paper's protocol (the golden run shortens them; a frictionless bed needs them).
  cfg.settle_time_max = dem::ShearBoxConfig{}.settle_time_max;
  cfg.settle_damping_time_max = dem::ShearBoxConfig{}.settle_damping_time_max;
  return cfg;
}
}  // namespace

TEST_CASE("frictionless deposition fills the rings to the paper's porosity and restores friction", "[validation][preparation]") {
  const dem::ShearBoxConfig c = small_rig("frictionless_deposition");
  const dem::Sample s = dem::prepare_sample(c);
  const dem::SampleReport& r = s.report;
  INFO("porosity in the rings " << r.porosity_in_rings << ", lower ring " << r.porosity_lower_ring << ", bed top "
                                << r.bed_height_m << " m, settled after " << r.settle_time_s << " s + "
                                << r.damped_time_s << " s damped");
  CHECK(std::abs(r.porosity_in_rings - c.fill_porosity) <= 0.01);
  // Settled to the paper's criterion after friction was restored, and the friction is the test's again.
  CHECK(r.settled);
  CHECK(r.final_max_speed < c.settle_speed);
  CHECK(r.friction_restored_settle_s >= 0.05);
  CHECK(s.system.materials.pair_material(0, 0).friction == c.friction_particle);
  CHECK(s.system.materials.pair_material(0, 1).friction == c.friction_wall);
  CHECK(s.system.materials.pair(0, 0).mu == c.friction_particle);
  // Bonds formed on the dense bed, and under load and shear they only break.
  REQUIRE(r.bonds_formed > 0);
  const dem::ShearResult res = dem::run_shear_test(s, c, 100.0);
  REQUIRE(!res.records.empty());
  std::size_t before = r.bonds_formed;
  for (const auto& q : res.records) {
    CHECK(q.intact_bonds <= before);
    before = q.intact_bonds;
  }
  CHECK(res.max_escaped == 0);

  // The default preparation of the same seed leaves the rings looser than the paper's porosity.
  const dem::Sample g = dem::prepare_sample(small_rig("gravity_fill"));
  INFO("gravity fill: porosity in the rings " << g.report.porosity_in_rings);
  CHECK(g.report.porosity_in_rings > c.fill_porosity + 0.01);
}

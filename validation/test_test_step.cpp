// protocol.test_dt: the loading and the shear on their own time step, the preparation on protocol.dt
// (docs/theory.md, the protocol). On the golden small rig.
#include <catch2/catch.hpp>

#include "experiments/shear_box.hpp"
#include "io/shear_config.hpp"
#include "io/toml_config.hpp"

using namespace dem;

namespace {
ShearBoxConfig small() {
  return io::read_series(io::parse_toml(std::string(SHEARBOX_DATA_DIR) + "/golden/small.toml")).box;
}
}  // namespace

TEST_CASE("protocol.test_dt: the test's own step, the sample's untouched", "[validation]") {
  ShearBoxConfig base = small();
  const Sample sample = prepare_sample(base);
  const double load = 100.0;
  const ShearResult ref = run_shear_test(sample, base, load);

  SECTION("test_dt equal to dt is the same run, bit for bit") {
    // Kills: a test_dt path that differs from the default one (another step count or rounding).
    ShearBoxConfig same = base;
    same.test_dt = base.dt;
    const ShearResult r = run_shear_test(sample, same, load);
    REQUIRE(r.records.size() == ref.records.size());
    for (std::size_t k = 0; k < r.records.size(); ++k) {
      CHECK(r.records[k].shear_force_N == ref.records[k].shear_force_N);
      CHECK(r.records[k].disk_height_m == ref.records[k].disk_height_m);
    }
  }

  SECTION("twice the step: half the steps, the same records in time and displacement") {
    // Kills: test_dt ignored by the loading or the shear (step counts), or records and the ring's
    // travel counted in steps of dt instead of test_dt.
    ShearBoxConfig twice = base;
    twice.test_dt = 2.0 * base.dt;
    ShearTestState a = start_shear_test(sample, base, load), b = start_shear_test(sample, twice, load);
    const auto steps0 = sample.system.steps;
    continue_shear_test(a, base);
    continue_shear_test(b, twice);
    const double na = double(a.system.steps - steps0), nb = double(b.system.steps - steps0);
    CHECK(nb == Approx(na / 2.0).margin(2.0));
    CHECK(b.system.settings.dt == twice.test_dt);
    const auto& rb = b.result.records;
    REQUIRE(rb.size() == ref.records.size());
    for (std::size_t k = 0; k < rb.size(); ++k) {
      CHECK(rb[k].time_s == Approx(ref.records[k].time_s).margin(1e-12));
      CHECK(rb[k].shear_displacement_m == Approx(ref.records[k].shear_displacement_m).margin(1e-12));
    }
    CHECK(b.result.mean_normal_force_N == Approx(load).epsilon(2e-2));  // the load is still held
  }

  SECTION("a step that does not divide the record interval: the records still fall at its displacements") {
    // Kills: records every llround(record_interval / test_dt) steps, which drift from the interval's
    // times by that rounding (here 77 steps of 1.3e-5 s for 1e-3 s: +0.1 %, 0.15 ms by the last
    // record) and so shift the peak's window and the last record's displacement with the step.
    ShearBoxConfig odd = base;
    odd.test_dt = 1.3 * base.dt;
    const ShearResult r = run_shear_test(sample, odd, load);
    REQUIRE(r.records.size() == ref.records.size());
    for (std::size_t k = 0; k < r.records.size(); ++k) {
      CHECK(std::abs(r.records[k].time_s - ref.records[k].time_s) <= 0.5 * odd.test_dt * (1 + 1e-9));
      CHECK(std::abs(r.records[k].shear_displacement_m - ref.records[k].shear_displacement_m) <=
            0.5 * odd.test_dt * base.shear_speed * (1 + 1e-9));
    }
  }

  SECTION("a test_dt beyond 0.2 x the Rayleigh time is refused, naming the key") {
    ShearBoxConfig big = base;
    big.test_dt = 1e-3;
    CHECK_THROWS_WITH(validate(big), Catch::Contains("protocol.test_dt") && Catch::Contains("Rayleigh"));
  }
}

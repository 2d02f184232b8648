// Gated physics of the shear test on a reduced but honest configuration: the paper's sample and
// parameters, sheared 1 mm at 4 x the paper's speed (the full 8 mm run is in docs/validation.md).
#include <catch2/catch.hpp>
#include <omp.h>

#include "core/parallel.hpp"
#include "experiments/shear_box.hpp"
#include "records.hpp"
#include "small_rig.hpp"

using namespace dem;

namespace {
ShearBoxConfig reduced() {
  ShearBoxConfig c;  // the paper's parameters (Table 1)
  c.shear_distance = 1e-3;
  c.shear_speed = 3.32e-3;
  c.record_interval = 2e-3;
  return c;
}
}  // namespace

// One test case, so that the (expensive) sample is prepared once per process.
TEST_CASE("shear box: the paper's sample settles, bonds, and shears with the right physics", "[validation]") {
  const Sample sample = prepare_sample(reduced());
  const SampleReport& r = sample.report;
  INFO("particles " << r.particles << " porosity " << r.porosity << " bed " << r.bed_height_m);
  CHECK(r.settled);
  CHECK(r.final_max_speed < 1e-5);
  CHECK(r.particles > 250);
  CHECK(r.bed_height_m > 2 * 0.0127);  // the settled sample fills both rings
  CHECK(r.bonds_formed > r.particles);

  const ShearBoxConfig c = reduced();
  for (double load : {200.0, 400.0, 600.0}) {
    const ShearResult r = run_shear_test(sample, c, load);
    INFO("load " << load);
    REQUIRE(r.records.size() > 100);
    // The disk holds the target load on time average.
    CHECK(r.mean_normal_force_N == Approx(load).epsilon(1e-2));
    // No particle leaves the rig.
    CHECK(r.max_escaped == 0);
    // Intact bonds never increase.
    for (std::size_t k = 1; k < r.records.size(); ++k) REQUIRE(r.records[k].intact_bonds <= r.records[k - 1].intact_bonds);
    // Force on the moving part balances the force on the fixed part, up to the sample's inertia:
    // on time average the difference is the sample's momentum change over the run, which is small.
    double diff = 0.0, scale = 0.0;
    for (const auto& q : r.records) {
      diff += (q.shear_force_N - q.fixed_part_force_N) / r.records.size();
      scale += std::abs(q.shear_force_N) / r.records.size();
    }
    CHECK(std::abs(diff) < 1e-2 * scale);
    // The shear force grows from its start (the sample resists the moving ring).
    CHECK(r.records.back().shear_force_N > r.records.front().shear_force_N);
  }
}

TEST_CASE("shear box: the same seed gives bit-identical results with 1 and 2 threads", "[validation]") {
  // A small rig with every OpenMP loop split (threshold 1), so that the check bites at this size.
  const ShearBoxConfig c = validation::small_rig();
  const std::size_t saved = parallel_threshold();
  parallel_threshold() = 1;
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    const Sample s = prepare_sample(c);
    return std::pair{s.report, run_shear_test(s, c, 100.0)};
  };
  const auto [s1, r1] = run(1);
  const auto [s2, r2] = run(2);
  parallel_threshold() = saved;
  omp_set_num_threads(2);
  CHECK(s1.bed_height_m == s2.bed_height_m);
  CHECK(s1.bonds_formed == s2.bonds_formed);
  REQUIRE(r1.records.size() == r2.records.size());
  CHECK(validation::records_differing(r1, r2) == 0);
  CHECK(s1.particles > 100);
}

// Determinism across thread counts on a dense packing (docs/benchmarks.md): the benchmark's workload C with
// 27000 spheres (above the parallel threshold, so every OpenMP loop really splits) run 200 steps on
// one and on two threads gives the same positions, velocities and spins bit for bit.
#include <catch2/catch.hpp>
#include <omp.h>

#include <cstring>

#include "experiments/workloads.hpp"

namespace {
bool same_bits(const std::vector<dem::Vec3>& a, const std::vector<dem::Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(dem::Vec3)) == 0;
}
}  // namespace

TEST_CASE("dense packing: one and two threads give the same bits", "[verification]") {
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  dem::System one = dem::workloads::dense_packing(27000);
  one.run(200);
  omp_set_num_threads(2);
  dem::System two = dem::workloads::dense_packing(27000);
  two.run(200);
  omp_set_num_threads(before);
  REQUIRE(one.contact_count() > 2 * 27000);  // dense: about three contacts per sphere
  CHECK(same_bits(one.particles.x, two.particles.x));
  CHECK(same_bits(one.particles.v, two.particles.v));
  CHECK(same_bits(one.particles.w, two.particles.w));
  CHECK(one.contact_count() == two.contact_count());
}

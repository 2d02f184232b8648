// Determinism across thread counts (docs/benchmarks.md): the benchmark's workload C with 27000 spheres
// (above the parallel threshold, so every OpenMP loop really splits) run 200 steps on one and on two
// threads gives the same positions, velocities and spins bit for bit; so does a tumbling box whose run
// switches between one and two threads.
#include <catch2/catch.hpp>
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <random>

#include "core/parallel.hpp"
#include "experiments/workloads.hpp"
#include "walls/walls.hpp"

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

namespace {
// A loose lattice of spheres thrown at random into a closed box under gravity: contacts form and end
// all the time (unlike the dense packing, whose lattice neighbours never part).
dem::System tumbling_box() {
  dem::System s;
  const int m = s.materials.add({"soil", 7.5e6, 0.3, 1800.0});
  s.materials.set_pair_material(m, m, {0.5, 0.5});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double a = 0.0021, r = 0.001;
  for (int k = 0; k < 400; ++k) {
    const dem::Vec3 x(a * (k % 8), a * ((k / 8) % 8), a * (k / 64));
    s.particles.add(x, r * (1.0 + 0.02 * u(rng)), 1800.0, m, 0.05 * dem::Vec3(u(rng), u(rng), u(rng)));
  }
  for (int d = 0; d < 3; ++d) {
    dem::Vec3 n = dem::Vec3::Zero(), lo = dem::Vec3::Constant(-r), hi = dem::Vec3(7 * a + r, 7 * a + r, 6 * a + r);
    n[d] = 1.0;
    s.walls.push_back(dem::make_plane("lo", lo, n, m));
    s.walls.push_back(dem::make_plane("hi", hi, -n, m));
  }
  s.settings.gravity = dem::Vec3(0.0, 0.0, -9.81);
  s.settings.dt = 1e-5;
  s.initialise();
  return s;
}
}  // namespace

// The force pass on one thread adds each block of pairs as it goes and keeps no per-pair loads; over
// threads a gather reads them from per-pair slots. A run whose thread count changes every few steps
// must give the bits of a run on one thread: a slot left from a contact that ended while the pass ran
// on one thread must never reach a particle.
TEST_CASE("a run that switches between one and two threads gives the bits of one thread", "[verification]") {
  const int before = omp_get_max_threads();
  const std::size_t threshold_before = dem::parallel_threshold();
  dem::parallel_threshold() = 1;  // split every loop on two threads, however small
  omp_set_num_threads(1);
  dem::System one = tumbling_box();
  dem::System mixed = tumbling_box();
  std::size_t most_contacts = 0, fewest_contacts = SIZE_MAX;
  for (int phase = 0; phase < 400; ++phase) {
    omp_set_num_threads(1);
    one.run(7);
    omp_set_num_threads(phase % 2 ? 1 : 2);
    mixed.run(7);
    most_contacts = std::max(most_contacts, one.contact_count());
    fewest_contacts = std::min(fewest_contacts, one.contact_count());
  }
  omp_set_num_threads(before);
  dem::parallel_threshold() = threshold_before;
  REQUIRE(most_contacts > fewest_contacts);  // contacts formed and ended
  REQUIRE(one.neighbour_builds() > 3);
  CHECK(same_bits(one.particles.x, mixed.particles.x));
  CHECK(same_bits(one.particles.v, mixed.particles.v));
  CHECK(same_bits(one.particles.w, mixed.particles.w));
}

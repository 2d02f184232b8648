// Kernel benchmarks: contact evaluation per law (ns per contact), the sphere-sphere contact pass (ns per
// pair), bond update (ns per bond), neighbour rebuild (ns per particle).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <string>

#include "bonds/bonds.hpp"
#include "contact/registry.hpp"
#include "integrate/contact_pass.hpp"
#include "neighbours/neighbour_list.hpp"
#include "experiments/workloads.hpp"

namespace {

template <class Law>
void BM_ContactLaw(benchmark::State& state) {
  // 4096 random contact states of the paper's material, evaluated in a loop.
  dem::MaterialTable t;
  const int m = t.add({"soil", 2.0 * 2.88e6 * 1.3, 0.3, 1800.0});
  t.set_pair_material(m, m, {0.5, 0.6});
  t.finalise();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<dem::ContactState> states(4096);
  std::vector<dem::ContactHistory> hist(states.size());
  for (auto& s : states) {
    s.overlap = 1e-5 * (1.0 + u(rng));
    s.n = dem::Vec3(u(rng), u(rng), u(rng)).normalized();
    s.vrel = s.vrel_damping = 1e-3 * dem::Vec3(u(rng), u(rng), u(rng));
    s.Rstar = 0.0015;
    s.mstar = 1e-4;
    s.dt = 1e-5;
  }
  const Law law{};
  const dem::PairParams& p = t.pair(m, m);
  for (auto _ : state) {
    for (std::size_t k = 0; k < states.size(); ++k) benchmark::DoNotOptimize(law.evaluate(p, states[k], hist[k]));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(states.size()));
  state.counters["ns_per_contact"] =
      benchmark::Counter(static_cast<double>(states.size()), benchmark::Counter::kIsIterationInvariantRate |
                                                                  benchmark::Counter::kInvert);
}
BENCHMARK_TEMPLATE(BM_ContactLaw, dem::HertzMindlinEDEM);
BENCHMARK_TEMPLATE(BM_ContactLaw, dem::HertzMindlinIncremental);

// The sphere-sphere contact pass of the Hertz-Mindlin law over the neighbour pairs of the settled
// shear-box sample (workload A's), pair by pair (BM_ContactPass/scalar) and with each SIMD contact kernel
// this processor runs (/sse2, /avx2, /avx512), side by side. The pairs include those within the skin
// that do not touch, as in a step.
struct PassCase {
  dem::Sample sample = dem::workloads::shear_box_sample(false);
  std::vector<dem::Pair> pairs;
  std::vector<dem::Vec3> history, f, ti, tj;
  std::vector<std::uint8_t> touching;
  PassCase() {
    const dem::Particles& p = sample.system.particles;
    const double skin = sample.system.settings.skin > 0.0 ? sample.system.settings.skin
                                                          : 0.2 * *std::min_element(p.radius.begin(), p.radius.end());
    pairs = dem::find_pairs(p.x, p.radius, skin);
    history.assign(pairs.size(), dem::Vec3::Zero());
    f = ti = tj = history;
    touching.assign(pairs.size(), 0);
  }
  dem::PairArrays arrays() {
    const dem::Particles& p = sample.system.particles;
    auto flat = [](auto& v) { return reinterpret_cast<decltype(v.data()->data())>(v.data()); };
    return {reinterpret_cast<const std::uint32_t*>(pairs.data()), flat(p.x), flat(p.v), flat(p.w), flat(p.v), flat(p.w),
            p.radius.data(), p.inv_mass.data(), p.material.data(), sample.system.materials.pair_table(),
            static_cast<std::size_t>(sample.system.materials.size()), flat(history), touching.data(), flat(f), flat(ti),
            flat(tj), 1e-5, dem::TensileDamping::keep};
  }
};
void BM_ContactPass(benchmark::State& state, const dem::ContactKernel* kernel) {
  PassCase c;
  const dem::PairArrays a = c.arrays();
  const dem::HertzMindlinEDEM law{};
  for (auto _ : state) {
    if (kernel)
      kernel->run(a, 0, c.pairs.size());
    else
      dem::scalar_contact_pass(law, a, 0, c.pairs.size());
    benchmark::ClobberMemory();
  }
  std::size_t touching = 0;
  for (auto t : c.touching) touching += t;
  state.counters["pairs"] = static_cast<double>(c.pairs.size());
  state.counters["touching"] = static_cast<double>(touching);
  state.counters["ns_per_pair"] = benchmark::Counter(static_cast<double>(c.pairs.size()),
                                                     benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}
const bool contact_passes_registered = [] {
  benchmark::RegisterBenchmark("BM_ContactPass/scalar", BM_ContactPass, nullptr);
  for (const dem::ContactKernel& k : dem::contact_kernels(dem::TangentialSpring::total_displacement))
    benchmark::RegisterBenchmark((std::string("BM_ContactPass/") + k.name).c_str(), BM_ContactPass, &k);
  return true;
}();

void BM_BondUpdate(benchmark::State& state) {
  dem::Sample s = dem::workloads::shear_box_sample(true);
  dem::BondOutput out;
  for (auto _ : state) dem::update_bonds(s.system.bonds, s.system.particles, 1e-5, 0.0, out);
  state.counters["bonds"] = static_cast<double>(s.system.bonds.size());
  state.counters["ns_per_bond"] = benchmark::Counter(static_cast<double>(s.system.bonds.size()),
                                                     benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}
BENCHMARK(BM_BondUpdate);

// The same with each SIMD bond kernel this processor runs (BM_BondKernel/sse2, /avx2, /avx512), side by side.
void BM_BondKernel(benchmark::State& state, const dem::BondKernel* kernel) {
  dem::Sample s = dem::workloads::shear_box_sample(true);
  dem::BondOutput out;
  for (auto _ : state) dem::update_bonds(s.system.bonds, s.system.particles, 1e-5, 0.0, out, *kernel);
  state.counters["lanes"] = static_cast<double>(kernel->lanes);
  state.counters["ns_per_bond"] = benchmark::Counter(static_cast<double>(s.system.bonds.size()),
                                                     benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}
const bool bond_kernels_registered = [] {
  for (const dem::BondKernel& k : dem::bond_kernels())
    benchmark::RegisterBenchmark((std::string("BM_BondKernel/") + k.name).c_str(), BM_BondKernel, &k);
  return true;
}();

void BM_NeighbourRebuild(benchmark::State& state) {
  const dem::System s = dem::workloads::dense_packing(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(dem::find_pairs(s.particles.x, s.particles.radius, s.settings.skin));
  state.SetComplexityN(state.range(0));
  state.counters["ns_per_particle"] = benchmark::Counter(static_cast<double>(state.range(0)),
                                                         benchmark::Counter::kIsIterationInvariantRate |
                                                             benchmark::Counter::kInvert);
}
BENCHMARK(BM_NeighbourRebuild)->Arg(1000)->Arg(10000)->Arg(100000)->Complexity()->Unit(benchmark::kMillisecond);

}  // namespace

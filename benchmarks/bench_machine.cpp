// This core's limits, to bound the kernels against (docs/benchmarks.md, how far from the machine):
// the arithmetic peak of double multiply-adds as the project is compiled (baseline x86-64: scalar and
// SSE2, no fused multiply-add) and with the instructions this core offers (AVX2 + FMA, AVX-512), and
// the memory bandwidth of a STREAM-type triad (McCalpin 1995) on arrays far larger than the caches.
#include <benchmark/benchmark.h>

#include <cstddef>
#include <vector>

namespace {

// Independent chains acc = acc * a + b, enough of them to cover the latency of the pipelines; W lanes
// per chain as a GCC vector of W doubles (W = 1: scalar). Two floating-point operations per lane.
constexpr int chains = 12;

template <int W>
struct Lanes {
  typedef double type __attribute__((vector_size(8 * W)));
};
template <>
struct Lanes<1> {
  using type = double;
};

template <int W>
__attribute__((always_inline)) inline double run_chains(long n, double a0, double b0) {
  using V = typename Lanes<W>::type;
  V acc[chains], a, b;
  if constexpr (W == 1) {
    a = a0;
    b = b0;
  } else {
    for (int l = 0; l < W; ++l) a[l] = a0, b[l] = b0;
  }
  for (int k = 0; k < chains; ++k) acc[k] = a * double(k + 1);
  for (long i = 0; i < n; ++i)
    for (int k = 0; k < chains; ++k) acc[k] = acc[k] * a + b;
  double sum = 0.0;
  for (int k = 0; k < chains; ++k) {
    if constexpr (W == 1)
      sum += acc[k];
    else
      for (int l = 0; l < W; ++l) sum += acc[k][l];
  }
  return sum;
}

// Scalar: the vectoriser kept off, so that the twelve chains stay twelve scalar instructions.
__attribute__((optimize("no-tree-vectorize", "no-tree-slp-vectorize"))) double run_scalar(long n, double a, double b) {
  return run_chains<1>(n, a, b);
}
double run_sse2(long n, double a, double b) { return run_chains<2>(n, a, b); }
// The same loops compiled for the wider instruction sets (used only where the core has them).
__attribute__((target("avx2,fma"))) double run_avx2_fma(long n, double a, double b) { return run_chains<4>(n, a, b); }
__attribute__((target("avx512f"))) double run_avx512(long n, double a, double b) { return run_chains<8>(n, a, b); }

template <int W, double (*kernel)(long, double, double)>
void peak(benchmark::State& state, bool supported) {
  if (!supported) {
    state.SkipWithError("this core lacks the instruction set");
    return;
  }
  const long n = 1 << 16;
  for (auto _ : state) {
    double a = 0.9999999, b = 1e-9;  // opaque to the compiler, so that no call is hoisted or folded
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
    benchmark::DoNotOptimize(kernel(n, a, b));
  }
  // Floating-point operations per second (the counter's rate; 1e9 of them is a GFLOP/s).
  state.counters["FLOPs"] = benchmark::Counter(2.0 * W * chains * double(n), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_PeakScalar(benchmark::State& s) { peak<1, run_scalar>(s, true); }
void BM_PeakSSE2(benchmark::State& s) { peak<2, run_sse2>(s, true); }
void BM_PeakAVX2FMA(benchmark::State& s) {
  peak<4, run_avx2_fma>(s, __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"));
}
void BM_PeakAVX512(benchmark::State& s) { peak<8, run_avx512>(s, __builtin_cpu_supports("avx512f")); }
BENCHMARK(BM_PeakScalar);
BENCHMARK(BM_PeakSSE2);
BENCHMARK(BM_PeakAVX2FMA);
BENCHMARK(BM_PeakAVX512);

// a[i] = b[i] + s c[i] over 3 x 64 MiB: 24 bytes moved per element (two reads, one write; the write's
// read for ownership not counted, as STREAM does).
void BM_StreamTriad(benchmark::State& state) {
  const std::size_t n = std::size_t(1) << 23;
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  const double s = 3.0;
  for (auto _ : state) {
    double* __restrict pa = a.data();
    const double* __restrict pb = b.data();
    const double* __restrict pc = c.data();
    for (std::size_t i = 0; i < n; ++i) pa[i] = pb[i] + s * pc[i];
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(24 * n));
}
BENCHMARK(BM_StreamTriad)->Unit(benchmark::kMillisecond);

}  // namespace

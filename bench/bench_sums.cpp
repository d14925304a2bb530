// What the exact sums of the ledger cost (core/exact_sum.hpp, docs/parallel.md "Global sums"):
// the kinetic-energy sum of n points, sum m (u'^2 + v'^2), as a plain loop of doubles (what
// deterministic_sum did before it was exact) and through deterministic_sum (every term added
// exactly), on one thread. Counter ns_per_term.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <random>
#include <vector>

#include "lsma/core/deterministic_sum.hpp"

namespace {

struct Points {
  std::vector<double> m, vu, vv;
  explicit Points(int n) : m(n), vu(n), vv(n) {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> d(-1.0, 1.0);
    for (int a = 0; a < n; ++a) m[a] = 1.0 + 0.1 * d(rng), vu[a] = d(rng), vv[a] = d(rng);
  }
  double term(int a) const { return m[a] * (vu[a] * vu[a] + vv[a] * vv[a]); }
};

void BM_PlainSum(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Points p(n);
  for (auto _ : state) {
    double s = 0;
    for (int a = 0; a < n; ++a) s += p.term(a);
    benchmark::DoNotOptimize(s);
  }
  state.counters["ns_per_term"] =
      benchmark::Counter(static_cast<double>(n) * state.iterations() * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_ExactSum(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Points p(n);
  omp_set_num_threads(1);
  for (auto _ : state)
    benchmark::DoNotOptimize(lsma::deterministic_sum(n, [&](int a) { return p.term(a); }));
  state.counters["ns_per_term"] =
      benchmark::Counter(static_cast<double>(n) * state.iterations() * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK(BM_PlainSum)->Arg(10000)->Arg(1000000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ExactSum)->Arg(10000)->Arg(1000000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

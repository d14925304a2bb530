// Cost of fracture's per-step work per spring, on the benchmark lattice of bench_step.cpp:
//
//   BM_BreakPass/<measure>   BreakPass::run with nothing to break (every spring evaluated,
//                            eps_t above any strain): the price of breaking in a quiet step
//   BM_NodeFrameKernel       NodeFrameForceKernel::compute (phi frames), the spring forces
//                            of fracture runs
//
// Arguments: nodes (about 1e4, 1e5, 1e6) and OpenMP threads (1, 2); --nodes=N replaces the
// sizes. Counter ns_per_spring_step as in bench_step.cpp.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_util.hpp"
#include "lsma/forces/node_frame_forces.hpp"
#include "lsma/fracture/break_pass.hpp"
#include "lsma/mesh/structured_mesh.hpp"

namespace {

using lsma_bench::lattice;
using lsma_bench::set_counters;
using lsma_bench::timed;

void BM_BreakPass(benchmark::State& state, lsma::StrainMeasure measure) {
  omp_set_num_threads(static_cast<int>(state.range(1)));
  lsma::Lattice lat = lattice(lsma::ElementModel::lsma, state.range(0));
  const lsma::TriMesh mesh;  // only the cst principal measure reads triangles
  lsma::BreakPass pass(
      lat, mesh, std::vector<double>(static_cast<std::size_t>(lat.n_springs()), 1.0), measure);
  std::vector<lsma::BreakEvent> log;
  const auto& nd = lat.nodes;
  double seconds = 0;
  for (auto _ : state) {
    seconds +=
        timed(state, [&] { pass.run(lat, nd.u.data(), nd.v.data(), nd.phi.data(), 0.0, 0, log); });
    benchmark::ClobberMemory();
  }
  if (!log.empty()) state.SkipWithError("a spring broke: the benchmark measures quiet steps");
  set_counters(state, lat, seconds);
}

void BM_NodeFrameKernel(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(1)));
  const lsma::Lattice& lat = lattice(lsma::ElementModel::lsma, state.range(0));
  lsma::NodeFrameForceKernel kernel(lsma::NodeFrame::phi);
  lsma_bench::time_force_kernel(state, lat, kernel);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  const std::vector<long> sizes = lsma_bench::sizes_from_args(argc, argv, args);
  for (long nodes : sizes)
    for (int threads : {1, 2}) {
      for (auto* b : {benchmark::RegisterBenchmark("BM_BreakPass/normal", BM_BreakPass,
                                                   lsma::StrainMeasure::normal),
                      benchmark::RegisterBenchmark("BM_BreakPass/principal", BM_BreakPass,
                                                   lsma::StrainMeasure::principal),
                      benchmark::RegisterBenchmark("BM_NodeFrameKernel", BM_NodeFrameKernel)})
        b->Args({nodes, threads})
            ->ArgNames({"nodes", "threads"})
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
    }
  return lsma_bench::run_benchmarks(args);
}

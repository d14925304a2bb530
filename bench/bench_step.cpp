// Cost of the step kernel and of a full explicit-dynamics step per spring.
//
//   BM_Kernel/<model>  SpringForceKernel::compute (internal forces only)
//   BM_Step/<model>    ExplicitDynamics::step (Beeman positions, kernel, accelerations and
//                      velocities, energy bookkeeping), free lattice, no damping, no loads
//   BM_StepFull/lsma   the same step in Beeman's full state (v, a, a_prev kept), undamped
//   BM_StepDamped/lsma the full state with mass damping (alpha = 100 1/s): the damping force
//                      and each DOF's dissipation; against BM_StepFull, what damping costs
//
// Arguments: nodes (about 1e4, 1e5, 1e6) and OpenMP threads (1, 2). The lattice is a
// structured square of side x side nodes whose cells are all cut the same way
// (DiagonalPattern::one_way): the topology of the triangular network, 6 neighbours per
// interior node, about 3 springs per node, the same count LAMMPS gets from
// bench/lammps_compare.sh. The counter ns_per_spring_step is wall time per iteration divided
// by the number of springs (wall time, manual timing). The lattice is built once per (model, size),
// outside the timed loops; --nodes=N (before the Google Benchmark flags) replaces the default sizes
// by one.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench_util.hpp"
#include "lsma/dynamics/explicit_dynamics.hpp"
#include "lsma/forces/linear_kernel.hpp"

namespace {

using lsma::ElementModel;
using lsma_bench::lattice;
using lsma_bench::set_counters;
using lsma_bench::timed;

void BM_Kernel(benchmark::State& state, ElementModel model) {
  omp_set_num_threads(static_cast<int>(state.range(1)));
  const lsma::Lattice& lat = lattice(model, state.range(0));
  lsma::SpringForceKernel kernel;
  lsma_bench::time_force_kernel(state, lat, kernel);
}

void BM_Step(benchmark::State& state, ElementModel model, lsma::DynamicsOptions options) {
  omp_set_num_threads(static_cast<int>(state.range(1)));
  lsma::Lattice lat = lattice(model, state.range(0));  // a copy: the step moves it
  lsma::ExplicitDynamics sim(lat, {}, {}, options);
  sim.step();  // warm-up
  double seconds = 0;
  for (auto _ : state) {
    seconds += timed(state, [&] { sim.step(); });
    benchmark::ClobberMemory();
  }
  set_counters(state, lat, seconds);
  // The energy balance after the run: a check that the benchmark integrated something sane.
  const lsma::EnergyLedger e = sim.energy();
  state.counters["energy_balance_rel"] = e.total() > 0 ? e.balance() / e.total() : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  const std::vector<long> sizes = lsma_bench::sizes_from_args(argc, argv, args);
  for (ElementModel model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt}) {
    const std::string name = lsma::to_string(model);
    for (long nodes : sizes)
      for (int threads : {1, 2}) {
        // Step first: it copies the lattice, the kernel then reuses the cached one.
        std::vector<benchmark::internal::Benchmark*> runs = {
            benchmark::RegisterBenchmark(("BM_Step/" + name).c_str(), BM_Step, model,
                                         lsma::DynamicsOptions{}),
            benchmark::RegisterBenchmark(("BM_Kernel/" + name).c_str(), BM_Kernel, model)};
        if (model == ElementModel::lsma) {
          lsma::DynamicsOptions full, damped;
          full.full_beeman_state = damped.full_beeman_state = true;
          damped.mass_damping = 100.0;
          runs.push_back(benchmark::RegisterBenchmark("BM_StepFull/lsma", BM_Step, model, full));
          runs.push_back(
              benchmark::RegisterBenchmark("BM_StepDamped/lsma", BM_Step, model, damped));
        }
        for (auto* b : runs)
          b->Args({nodes, threads})
              ->ArgNames({"nodes", "threads"})
              ->UseManualTime()
              ->Unit(benchmark::kMillisecond);
      }
  }
  return lsma_bench::run_benchmarks(args);
}

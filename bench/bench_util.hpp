// Shared pieces of the Google Benchmark programs: the structured benchmark lattice (the
// topology of LAMMPS's triangular network, bench/lammps_compare.py), built from a deck like
// every other scene (the deck text by tests/support/deck_text.hpp), wall-time measurement
// and the per-spring counters.
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "../tests/support/deck_text.hpp"  // header only: the plate writer of the tests
#include "lsma/io/deck.hpp"
#include "lsma/run/problem.hpp"

namespace lsma_bench {

using lsma::ElementModel;

inline int grid_side(long nodes) {
  return std::max(2, static_cast<int>(std::lround(std::sqrt(static_cast<double>(nodes)))));
}

/// The benchmark scene as a deck (the pipeline of `lsma run`), written by the tests' plate
/// writer: a steel plate of side x side lattice points, 1 cm cells, one-way diagonals, plane
/// stress, thickness 0.01 m.
inline std::string plate_deck(ElementModel model, int side) {
  const double l = 0.01 * (side - 1);
  return lsma::test::plate_deck({.model = model,
                                 .plane = lsma::PlaneState::stress,
                                 .thickness = 0.01,
                                 .material = {"steel", 210e9, 0.3, 7800.0, 0.0},
                                 .lx = l,
                                 .ly = l,
                                 .nx = side - 1,
                                 .ny = side - 1,
                                 .diagonal = lsma::DiagonalPattern::one_way},
                                "benchmark plate");
}

// One lattice kept at a time: the benchmarks of one (model, size) run one after another.
inline const lsma::Lattice& lattice(ElementModel model, long nodes) {
  static std::unique_ptr<lsma::Lattice> cached;
  static ElementModel cached_model{};
  static long cached_nodes = -1;
  if (!cached || cached_model != model || cached_nodes != nodes) {
    cached.reset();
    cached = std::make_unique<lsma::Lattice>(
        lsma::build_problem(lsma::parse_deck(plate_deck(model, grid_side(nodes)), "<bench>"))
            .lattice);
    // A small smooth displacement field so that the springs carry force and the lattice moves.
    auto& nd = cached->nodes;
    for (int a = 0; a < nd.size(); ++a) {
      nd.u[a] = 1e-6 * std::sin(37.0 * nd.x0[a] + 11.0 * nd.y0[a]);
      nd.v[a] = 1e-6 * std::cos(23.0 * nd.x0[a] - 17.0 * nd.y0[a]);
      if (has_rotation(model)) nd.phi[a] = 1e-6 * std::sin(13.0 * nd.y0[a]);
    }
    cached_model = model;
    cached_nodes = nodes;
  }
  return *cached;
}

// Wall time of one call, also handed to Google Benchmark (UseManualTime): OpenMP threads
// make the main thread's CPU time meaningless.
template <class F>
double timed(benchmark::State& state, F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  state.SetIterationTime(s);
  return s;
}

inline void set_counters(benchmark::State& state, const lsma::Lattice& lat, double seconds) {
  const double m = lat.n_springs();
  state.counters["nodes"] = lat.n_nodes();
  state.counters["springs"] = m;
  state.counters["threads"] = static_cast<double>(state.range(1));
  state.counters["ns_per_spring_step"] =
      seconds * 1e9 / (static_cast<double>(state.iterations()) * m);
}

/// Times kernel.compute(lat, u, v, phi, fu, fv, fphi) at the lattice's displacements: the
/// loop of every force-kernel benchmark (after one untimed warm-up call).
template <class Kernel>
void time_force_kernel(benchmark::State& state, const lsma::Lattice& lat, Kernel& kernel) {
  const auto n = static_cast<std::size_t>(lat.n_nodes());
  std::vector<double> fu(n), fv(n), fphi(n);
  const auto& nd = lat.nodes;
  kernel.compute(lat, nd.u.data(), nd.v.data(), nd.phi.data(), fu.data(), fv.data(), fphi.data());
  double seconds = 0;
  for (auto _ : state) {
    seconds += timed(state, [&] {
      kernel.compute(lat, nd.u.data(), nd.v.data(), nd.phi.data(), fu.data(), fv.data(),
                     fphi.data());
    });
    benchmark::DoNotOptimize(fu.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, lat, seconds);
}

/// The lattice sizes to run: 1e4, 1e5 and 1e6 nodes, or the one of --nodes=N. Puts the
/// other arguments (for Google Benchmark) into `rest`.
inline std::vector<long> sizes_from_args(int argc, char** argv, std::vector<char*>& rest) {
  std::vector<long> sizes = {10'000, 100'000, 1'000'000};
  for (int k = 0; k < argc; ++k) {
    if (std::strncmp(argv[k], "--nodes=", 8) == 0) {
      sizes = {std::atol(argv[k] + 8)};
      continue;
    }
    rest.push_back(argv[k]);
  }
  return sizes;
}

/// Google Benchmark's main after the registrations.
inline int run_benchmarks(std::vector<char*>& args) {
  int n_args = static_cast<int>(args.size());
  benchmark::Initialize(&n_args, args.data());
  if (benchmark::ReportUnrecognizedArguments(n_args, args.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace lsma_bench

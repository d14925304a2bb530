// One thread against two in the explicit-dynamics step loop, on an idle machine and beside a
// competing busy process, under the wait policy lsma starts with (run/run_control.hpp).
//
//   BM_ThreadsBesideSpinner/nodes:N/spinners:S
//     each iteration: `steps` ExplicitDynamics::step calls with 1 thread, then as many with 2,
//     on the same lattice (the results are bit-identical for any thread count, so the two
//     halves integrate one trajectory); S child processes spin (a busy loop) meanwhile, one
//     per core they occupy, started before and killed after the timed loop.
//     Then as many steps on 2 threads tuned as a run tunes them (run/thread_tuner.hpp: the
//     tuner, kept from iteration to iteration, chooses 1 or 2 threads as it measures).
//   counters: ms_per_step_1t, ms_per_step_2t, ms_per_step_tuned (wall time per step),
//     ratio_2t_over_1t and ratio_tuned_over_1t.
//
// The two thread counts alternate inside every iteration, so that a change of the machine's
// load (other processes come and go) falls on both alike. Like `lsma`, the program starts by
// executing itself once with OMP_WAIT_POLICY=passive unless the user set OMP_WAIT_POLICY or
// GOMP_SPINCOUNT; the context line `wait_policy` says which policy ran. To see libgomp's
// default spinning: GOMP_SPINCOUNT=300000 (its default count) or OMP_WAIT_POLICY=active.
// --nodes=N replaces the default sizes (1e4, 1e5) by one.
#include <benchmark/benchmark.h>
#include <omp.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <vector>

#include "bench_util.hpp"
#include "lsma/dynamics/explicit_dynamics.hpp"
#include "lsma/run/run_control.hpp"
#include "lsma/run/thread_tuner.hpp"

namespace {

constexpr int steps = 20;  // per thread count and iteration

// Child processes that spin until killed (and die with the benchmark if it dies first).
class Spinners {
 public:
  explicit Spinners(int n) {
    for (int k = 0; k < n; ++k) {
      const pid_t pid = ::fork();
      if (pid == 0) {
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);
        volatile unsigned long spin = 0;
        for (;;) spin = spin + 1;
      }
      if (pid > 0) pids_.push_back(pid);
    }
  }
  ~Spinners() {
    for (pid_t pid : pids_) ::kill(pid, SIGKILL);
    for (pid_t pid : pids_) ::waitpid(pid, nullptr, 0);
  }
  Spinners(const Spinners&) = delete;
  Spinners& operator=(const Spinners&) = delete;

 private:
  std::vector<pid_t> pids_;
};

double seconds_of(lsma::ExplicitDynamics& sim, int threads) {
  omp_set_num_threads(threads);
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) sim.step();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The steps of a run with 2 threads that tunes its count; the OpenMP count back to 2 after.
double seconds_tuned(lsma::ExplicitDynamics& sim, lsma::ThreadTuner& tuner) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) {
    tuner.before_step();
    sim.step();
    tuner.after_step();
  }
  tuner.pause();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void BM_ThreadsBesideSpinner(benchmark::State& state) {
  lsma::Lattice lat = lsma_bench::lattice(lsma::ElementModel::lsma, state.range(0));
  lsma::ExplicitDynamics sim(lat, {}, {}, lsma::DynamicsOptions{});
  seconds_of(sim, 2);  // warm-up: both teams exist
  seconds_of(sim, 1);
  const Spinners spinners(static_cast<int>(state.range(1)));
  omp_set_num_threads(2);
  lsma::ThreadTuner tuner(2);
  double one = 0, two = 0, tuned = 0;
  for (auto _ : state) {
    const double s1 = seconds_of(sim, 1), s2 = seconds_of(sim, 2), st = seconds_tuned(sim, tuner);
    one += s1;
    two += s2;
    tuned += st;
    state.SetIterationTime(s1 + s2 + st);
    benchmark::ClobberMemory();
  }
  const double n = static_cast<double>(state.iterations()) * steps;
  state.counters["nodes"] = lat.n_nodes();
  state.counters["ms_per_step_1t"] = 1e3 * one / n;
  state.counters["ms_per_step_2t"] = 1e3 * two / n;
  state.counters["ms_per_step_tuned"] = 1e3 * tuned / n;
  state.counters["ratio_2t_over_1t"] = two / one;
  state.counters["ratio_tuned_over_1t"] = tuned / one;
}

}  // namespace

int main(int argc, char** argv) {
  lsma::passive_wait_by_default(argv);  // first: libgomp reads its policy when it starts
  std::vector<char*> args;
  std::vector<long> sizes = {10'000, 100'000};
  for (int k = 0; k < argc; ++k) {
    const std::string a = argv[k];
    if (a.rfind("--nodes=", 0) == 0)
      sizes = {std::stol(a.substr(8))};
    else
      args.push_back(argv[k]);
  }
  benchmark::AddCustomContext("wait_policy", lsma::wait_policy());
  for (long nodes : sizes)
    for (int spinners : {0, 1})
      benchmark::RegisterBenchmark("BM_ThreadsBesideSpinner", BM_ThreadsBesideSpinner)
          ->Args({nodes, spinners})
          ->ArgNames({"nodes", "spinners"})
          ->UseManualTime()
          ->MinTime(6.0)  // the tuner's trials and holds: some thousand steps
          ->Unit(benchmark::kMillisecond);
  return lsma_bench::run_benchmarks(args);
}

// MPI latency and bandwidth on this machine, for the scaling model of issue 17 (docs/parallel.md,
// docs/performance.md "MPI latency and bandwidth"). This is an OSU-style ping-pong between ranks
// 0 and 1: for each message size, rank 0 sends and rank 1 sends back. One-way time = round trip /
// 2, bandwidth = size / one-way time. It also times MPI_Allreduce of one int over all ranks, which
// the distributed break pass costs per step. Run:
//   mpirun --oversubscribe -np 2 build/bench/lsma_bench_mpi_pingpong
// (as root also OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1). Not Google Benchmark:
// its timing loop runs on each rank by itself, while a ping-pong needs both ranks in step.
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <vector>

namespace {

// Median of `trials` timings of `reps` round trips of `bytes` bytes [s per one-way message].
double one_way_seconds(int rank, int bytes, int reps, int trials) {
  std::vector<char> buf(static_cast<std::size_t>(std::max(bytes, 1)));
  std::vector<double> times;
  for (int t = 0; t < trials + 1; ++t) {  // the first trial warms up
    MPI_Barrier(MPI_COMM_WORLD);
    const double t0 = MPI_Wtime();
    for (int r = 0; r < reps; ++r) {
      if (rank == 0) {
        MPI_Send(buf.data(), bytes, MPI_CHAR, 1, 0, MPI_COMM_WORLD);
        MPI_Recv(buf.data(), bytes, MPI_CHAR, 1, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      } else if (rank == 1) {
        MPI_Recv(buf.data(), bytes, MPI_CHAR, 0, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        MPI_Send(buf.data(), bytes, MPI_CHAR, 0, 0, MPI_COMM_WORLD);
      }
    }
    const double dt = MPI_Wtime() - t0;
    if (t > 0) times.push_back(dt / (2.0 * reps));
  }
  std::sort(times.begin(), times.end());
  double out = times[times.size() / 2];
  MPI_Bcast(&out, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return out;
}

double allreduce_seconds(int reps, int trials) {
  std::vector<double> times;
  for (int t = 0; t < trials + 1; ++t) {
    MPI_Barrier(MPI_COMM_WORLD);
    const double t0 = MPI_Wtime();
    int in = 1, out = 0;
    for (int r = 0; r < reps; ++r) MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    if (t > 0) times.push_back((MPI_Wtime() - t0) / reps);
  }
  std::sort(times.begin(), times.end());
  double out = times[times.size() / 2];
  MPI_Bcast(&out, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size < 2) {
    if (rank == 0)
      std::fprintf(stderr, "lsma_bench_mpi_pingpong: run with mpirun -np 2 (or more)\n");
    MPI_Finalize();
    return 2;
  }
  if (rank == 0) {
    std::printf("# ping-pong between ranks 0 and 1 of %d; median of 5 trials\n", size);
    std::printf("%10s %14s %14s\n", "bytes", "one-way [us]", "MB/s");
  }
  for (int bytes = 8; bytes <= (1 << 22); bytes *= 4) {
    // about 50 MB or 20000 round trips per trial, whichever is fewer
    const int reps = std::max(20, std::min(20000, (50 << 20) / bytes));
    const double t = one_way_seconds(rank, bytes, reps, 5);
    if (rank == 0) std::printf("%10d %14.3f %14.1f\n", bytes, 1e6 * t, bytes / t / 1e6);
  }
  const double ar = allreduce_seconds(20000, 5);
  if (rank == 0) std::printf("# MPI_Allreduce of one int over %d ranks: %.3f us\n", size, 1e6 * ar);
  MPI_Finalize();
  return 0;
}

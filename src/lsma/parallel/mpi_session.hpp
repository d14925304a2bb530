// MPI for the whole program (docs/parallel.md): initialised by the program's main when an MPI
// launcher (mpirun, mpiexec) started it, and finalised when main returns. A process started
// any other way does not touch MPI, and a launcher's single rank runs as one process: both are
// the ordinary run. MPI-free header, so that the program's own sources need no MPI flags.
//
// Errors in a distributed run. Whatever every rank computes alike (the deck, the mesh, the
// partition, the time step) fails alike on every rank, and each rank throws the same error
// without any communication. What only rank 0 does (the output folder, the files, the rows of
// timeseries.csv with their guard) runs through agree_on_root(): rank 0's error, if any, goes
// to every rank, rank 0 throws it as it is and the others throw RankZeroFailed, which the
// program ends on quietly with the same exit code (rank 0 printed the message).
#pragma once

#include <functional>
#include <stdexcept>

namespace lsma {

class MpiSession {
 public:
  /// MPI_Init when launched_by_mpi(), otherwise nothing.
  MpiSession(int* argc, char*** argv);
  ~MpiSession();  // MPI_Finalize if MPI_Init ran
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  /// True if the environment carries an MPI launcher's rank (Open MPI, PMIx, MPICH's PMI).
  static bool launched_by_mpi();
  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// More than one rank: the distributed run (parallel/distributed_run.hpp).
  bool distributed() const { return size_ > 1; }

  /// Ends every rank of the job with `code` (MPI_Abort): for an error on one rank that the
  /// others do not share, which would leave them waiting.
  [[noreturn]] static void abort_all(int code);

 private:
  bool active_ = false;
  int rank_ = 0, size_ = 1;
};

/// Thrown on ranks other than 0 when rank 0 failed in agree_on_root(): exit_code is the code
/// rank 0 exits with (core/error.hpp, report_error).
class RankZeroFailed : public std::runtime_error {
 public:
  explicit RankZeroFailed(int code)
      : std::runtime_error("rank 0 failed (its message is on stderr)"), exit_code(code) {}
  int exit_code;
};

/// Collective over MPI_COMM_WORLD (every rank must call it): runs `fn` on rank 0 and tells
/// every rank how it went. Returns fn's value on every rank; if fn threw, rank 0 rethrows its
/// exception and every other rank throws RankZeroFailed. Without MPI initialised: fn().
int agree_on_root(const std::function<int()>& fn);

}  // namespace lsma

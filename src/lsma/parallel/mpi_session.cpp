#include "lsma/parallel/mpi_session.hpp"

#include <mpi.h>

#include <cstdlib>
#include <exception>

#include "lsma/core/error.hpp"

namespace lsma {

bool MpiSession::launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

MpiSession::MpiSession(int* argc, char*** argv) {
  if (!launched_by_mpi()) return;
  LSMA_REQUIRE(MPI_Init(argc, argv) == MPI_SUCCESS, "MPI_Init failed");
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  int finalized = 0;
  if (active_ && MPI_Finalized(&finalized) == MPI_SUCCESS && !finalized) MPI_Finalize();
}

void MpiSession::abort_all(int code) {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

int agree_on_root(const std::function<int()>& fn) {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) return fn();
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  // {exit code of rank 0's error (0: none), fn's value}
  int verdict[2] = {0, 0};
  std::exception_ptr error;
  if (rank == 0) {
    try {
      verdict[1] = fn();
    } catch (...) {
      error = std::current_exception();
      verdict[0] = report_error(error).exit_code;
    }
  }
  MPI_Bcast(verdict, 2, MPI_INT, 0, MPI_COMM_WORLD);
  if (error) std::rethrow_exception(error);
  if (verdict[0] != 0) throw RankZeroFailed(verdict[0]);
  return verdict[1];
}

}  // namespace lsma

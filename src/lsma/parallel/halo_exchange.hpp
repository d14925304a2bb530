// The halo exchange (docs/parallel.md, "Ownership and ghosts"): each rank sends the values of
// its owned points to the ranks that hold them as ghosts, and receives its ghosts' values
// from their owners, for a set of node arrays (structure of arrays, doubles: u, v, phi, and
// the velocities where they are read).
//
// One message per neighbour rank and exchange: the values of every array, packed array after
// array in the pattern's order (MPI_Isend / MPI_Irecv, one tag). start() packs the owned
// values and posts the messages. finish() waits for them and writes the ghosts. Between the
// two calls the caller may compute with everything except the ghosts, for example the interior
// points' forces: the owned values were copied at start(), so they may change before
// finish(), and the ghosts are written only by finish(). The buffers are kept from one call to
// the next, so there is no allocation per step after the first. This is the only
// point-to-point messaging in lsma; everything else is gathers (docs/parallel.md).
#pragma once

#include <mpi.h>

#include <span>
#include <vector>

#include "lsma/parallel/partition.hpp"

namespace lsma {

class HaloExchange {
 public:
  /// pattern: this rank's links (parallel/partition.hpp, halo_pattern). Every rank of comm
  /// must build its exchange from the same partition, so that each send list matches the
  /// receive list at the other end. The communicator is duplicated, so the exchange's messages
  /// never meet anybody else's.
  HaloExchange(MPI_Comm comm, HaloPattern pattern);
  ~HaloExchange();
  HaloExchange(const HaloExchange&) = delete;
  HaloExchange& operator=(const HaloExchange&) = delete;

  /// Packs the sent entries of `arrays` (each indexed as the pattern's indices) and posts the
  /// messages. The arrays must stay alive, and their ghost entries untouched, until finish().
  /// Throws InternalError if an exchange is already under way.
  void start(std::span<double* const> arrays);
  /// Waits for the messages and writes the received values into the ghost entries.
  void finish();
  /// start() then finish().
  void exchange(std::span<double* const> arrays) {
    start(arrays);
    finish();
  }
  bool in_flight() const { return in_flight_; }
  const HaloPattern& pattern() const { return pattern_; }

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  HaloPattern pattern_;
  std::vector<double*> arrays_;                                   // those of the exchange under way
  std::vector<std::vector<double>> send_buffers_, recv_buffers_;  // per link
  std::vector<MPI_Request> requests_;                             // receives, then sends
  bool in_flight_ = false;
};

}  // namespace lsma

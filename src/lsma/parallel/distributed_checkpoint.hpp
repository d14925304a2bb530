// Checkpoints of a distributed run (docs/parallel.md, "Checkpoints across rank counts"): the
// file that one process writes after the same step (run/checkpoint.hpp, docs/checkpoint.md),
// in global numbering, so that `lsma run --resume DIR` continues it on any number of ranks,
// one process included, with the bits of the uninterrupted run.
//
// Writing (collective; rank 0 assembles the archive), the records in one process's order:
//   run.deck, lattice.*     rank 0's whole lattice, whose blocks and states are the shadow
//                           Fracture's, with u, v, phi gathered from their owners;
//   dynamics.*              each rank's integrator's records (ExplicitDynamics::save_state):
//                           the per-node arrays (names ending in .u, .v, .phi) gathered from
//                           the owners into global order, the per-driven-DOF reactions and the
//                           per-loaded-DOF load values put at their places in the one-process
//                           order (the work terms' places), the scalars as every rank has them,
//                           and the ledger's sums that rank 0 keeps (the external work, the
//                           fracture and softening dissipation, the initial total): a rank's
//                           own sums are over its piece, not the run's;
//   fracture.*, contact.*,  the shadow's, its contact forces formed at the current positions
//   softening.*             first (one process's contact last formed them there, in the step),
//                           and the softening triangles' histories gathered from the ranks that
//                           decide them (the shadow raises a history only in the steps where
//                           some damage grew; below the onset one process raises it in others);
//   walls.*                 the rigid walls', which every rank holds whole (bc/rigid_wall.hpp);
//   ledger_check.*, run.*   rank 0's.
// Resuming (every rank): the whole lattice restored from the file (restore_lattice), the local
// lattice's arrays cut from it, and the local integrator and fracture restored from records
// cut to the rank's points, springs and triangles; rank 0 restores the shadow from the file
// as it is. The local fracture starts with an empty log (its log is only counted from where
// the run resumes: the breaks it decides), its released triangles and weights are the whole
// lattice's at its triangles, its springs' live triangles are counted over its own triangles
// (a spring between two ghosts may have one of its two there), and its contact list is the
// whole lattice's at its springs, in the whole list's order (the order in which one process,
// and the uninterrupted rank, add the forces of an owned point's contacts).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "lsma/core/state_archive.hpp"
#include "lsma/dynamics/explicit_dynamics.hpp"
#include "lsma/dynamics/ledger_check.hpp"
#include "lsma/fracture/fracture.hpp"
#include "lsma/lattice/lattice.hpp"
#include "lsma/parallel/partition.hpp"
#include "lsma/run/checkpoint.hpp"

namespace lsma {

/// What a rank holds of a distributed run (parallel/distributed_run.cpp).
struct DistributedPiece {
  const RankPart& mine;
  const std::vector<int>& part;     // per point of the whole lattice: its rank
  const std::vector<int>& springs;  // per local spring: its global id (increasing)
  // Per local work term (the local driven DOFs, then the local loaded DOFs, in the
  // integrator's order): its place in the one-process order (driven, then loaded).
  const std::vector<int>& places;
  int n_driven = 0, n_loaded = 0;  // of the whole problem
  Lattice& lat;                    // the local lattice
  ExplicitDynamics& sim;           // on lat
  Fracture* fracture = nullptr;    // on lat; null without fracture
  Fracture* shadow = nullptr;      // rank 0's, on the whole lattice; null elsewhere
  RigidWalls* walls = nullptr;     // every rank's, whole; null without walls
};

/// The ledger's sums that rank 0 keeps for the whole run (the ranks' integrators keep their
/// pieces' own).
struct RunSums {
  double external_work = 0, fracture_dissipation = 0, softening_dissipation = 0, initial_total = 0;
};

/// Collective over MPI_COMM_WORLD. Returns on rank 0 the checkpoint's bytes, those one process
/// writes after this step (empty on the other ranks). Rank 0's arguments: `whole` (its u, v,
/// phi are set to the gathered positions), the run's sums, the ledger's checks and the run
/// loop's records (the streamed files flushed).
std::string distributed_checkpoint(const DistributedPiece& piece, const Deck& deck, Lattice& whole,
                                   const RunSums& sums, const LedgerCheck* check,
                                   const RunRecords* run);

/// Every rank, with the same checkpoint `in`, right after the piece was built from the intact
/// lattice at rest: restores `whole` (restore_lattice: InputError for a checkpoint of another
/// deck or mesh), the local lattice, integrator and fracture, and on rank 0 the shadow.
/// Returns the run's sums.
RunSums restore_distributed(const StateReader& in, const Deck& deck, Lattice& whole,
                            const DistributedPiece& piece);

}  // namespace lsma

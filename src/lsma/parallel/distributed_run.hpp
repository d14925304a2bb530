// The dynamic analysis on several MPI ranks (docs/parallel.md): `mpirun -np N lsma run DECK`
// writes the files one process writes, bit for bit where they hold the run's numbers
// (timeseries.csv, the frames), and summary.json with "ranks": N.
//
// Every rank builds the whole problem (replicated setup: the deck, the mesh, the lattice, the
// stable time step of the whole lattice), cuts the same METIS partition from it, and steps
// the unchanged ExplicitDynamics on its local lattice (parallel/local_lattice.hpp): its owned
// points and their ghosts, the springs with an owned end, the loads and motions of its owned
// points. After the positions of every step the halo exchange writes the ghosts' (u, v, phi)
// (parallel/halo_exchange.hpp); each owned point's force is then the one-process force. No
// force is ever sent.
// The ledger's global sums are exact sums (core/exact_sum.hpp; docs/parallel.md, "Global
// sums"): at each row of timeseries.csv every rank adds the terms of its owned points and of
// the triangles and contacts it decides (dynamics/ledger_sums.hpp) and tests its points for
// the run guard, and one MPI_Allreduce of integers combines them into one process's bits.
// Rank 0 receives the values at the probes' points alone (every point's when the guard failed
// somewhere, for its message).
// The external work's terms of every step (ExplicitDynamics, work_terms) are gathered at the
// rows too, and rank 0 adds them step by step in the one-process order of the driven and
// loaded DOFs. Rank 0 alone writes the files; its verdict at each row (go on, a stop rule
// holds, a failure) goes to every rank, so that all stop at the same step.
//
// Fracture (docs/parallel.md, "Fracture as it runs"): each rank runs the unchanged Fracture on
// its local lattice, which holds also the springs between two of its ghosts along its
// triangles, with the whole lattice's critical strains: every spring it holds breaks when the
// whole lattice's does, and its owned points' forces keep their bits. In a step where some
// rank broke a spring it decides (node i owned; one MPI_Allreduce of the count per step), the
// positions are gathered and rank 0 steps the whole lattice's Fracture on them: breaks.csv,
// the triangles' weights, the contact and the fracture dissipation of one process.
//
// Checkpoints (output.checkpoint_interval) are the file one process writes, in global
// numbering, and --resume continues one on any number of ranks, one process included
// (parallel/distributed_checkpoint.hpp).
//
// Not distributed yet (issue 17, work in progress), refused with an InputError at the deck's
// table: softening materials, cst's principal measure, [[wall]]s, mass damping.
// SIGINT/SIGTERM end the job through mpirun, without a checkpoint. The halo exchange runs
// under the forces: every node's force is computed while the messages travel, and the
// boundary points' again once they have arrived (DynamicsOptions::finish_positions).
#pragma once

#include "lsma/run/dynamic_run.hpp"

namespace lsma {

/// Collective over MPI_COMM_WORLD: every rank calls it with the same problem and output. The
/// result is complete on rank 0; the other ranks' result has the status, the counts and the
/// time step only. Throws InputError (on every rank alike) for what a distributed run refuses.
DynamicRunResult run_dynamic_distributed(Problem& problem, const RunOutput& out,
                                         const ProgressFn& progress);

}  // namespace lsma

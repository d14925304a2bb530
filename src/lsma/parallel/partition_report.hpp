// `lsma partition DECK --ranks N`: what a distributed run of the deck on N ranks would ask of
// each rank, without running it (and without MPI): the METIS partition of its lattice, as
// `mpirun -np N lsma run` cuts it (parallel/partition.hpp), counted for every rank. It is the
// communication volume per step of the halo exchange, known for thousands of ranks on one
// machine, which the scaling model of docs/performance.md reads.
#pragma once

#include <nlohmann/json.hpp>

#include "lsma/parallel/partition.hpp"
#include "lsma/run/problem.hpp"

namespace lsma {

/// The partition of p's lattice into `ranks` parts and its per-rank counts: {"ranks", "points",
/// "springs", "owned", "ghosts", "boundary", "neighbour_ranks", "sent_values" (each
/// {"min", "mean", "max"} over the ranks), "halo_bytes_per_step" (all ranks' messages of one
/// exchange: halo_values_per_point doubles per value), "max_rank_bytes_per_step"}. Throws
/// InputError when ranks is below 1 or above the lattice's points.
nlohmann::json partition_report(const Problem& p, int ranks);

/// The doubles per point that the halo exchange of a distributed run of p sends each step:
/// u, v, phi, and with a softening material with a rate law the velocities u', v' too (the
/// strain rate of a triangle reads its corners', docs/parallel.md).
int halo_values_per_point(const Problem& p);

/// The points each point's rank needs as ghosts in a distributed run of p (rank_part's
/// `needs`): those joined to it by a spring or a triangle, and for the principal measure of
/// element cst those within two such edges (a spring between two ghosts then has both its
/// triangles, whose rotations its strain reads; docs/parallel.md).
PointGraph halo_graph(const Problem& p);

/// The principal measure of element cst: the one fracture measure that reads a spring's two
/// triangles.
bool principal_measure_of_cst(const Problem& p);

}  // namespace lsma

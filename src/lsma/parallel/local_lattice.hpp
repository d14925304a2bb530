// A rank's piece of the problem (docs/parallel.md, "How each node's force keeps its
// one-process order"): the lattice of its owned points and ghosts, numbered in increasing
// global id (RankPart::local), with the springs it evaluates (those with an owned end) in
// increasing global id, and the loads and motions of its owned points. The numbering is
// monotone, so an owned node's springs, in local spring order, are its global springs in global
// order, and the unchanged force kernels give each owned node the one-process bits. The ghosts'
// forces lack their other springs and are never used: the ghosts' positions are overwritten by
// the halo exchange of every step.
#pragma once

#include <vector>

#include "lsma/bc/histories.hpp"
#include "lsma/lattice/lattice.hpp"
#include "lsma/mesh/tri_mesh.hpp"
#include "lsma/parallel/partition.hpp"

namespace lsma {

/// The springs a local lattice holds, in increasing global id: part.springs, and for a run
/// with fracture (`ghost_edges`) part.ghost_edge_springs too. With them every triangle with an
/// owned corner has its three springs in the local lattice, so the unchanged Fracture on it
/// releases what the whole lattice's releases there (docs/parallel.md, "Fracture").
std::vector<int> local_springs(const RankPart& part, bool ghost_edges);

/// The local lattice: every node array of `global` at part.local, every spring array at
/// `springs` (local_springs; ends renumbered), the model's flags, and the adjacency built.
/// The triangles' blocks (lattice.elements), where `global` has them, are cut to
/// part.triangles in their order, corners and springs renumbered: InternalError if a spring
/// of such a triangle is not among `springs`.
Lattice local_lattice(const Lattice& global, const RankPart& part, const std::vector<int>& springs);
/// The lattice of part.springs (an elastic run).
inline Lattice local_lattice(const Lattice& global, const RankPart& part) {
  return local_lattice(global, part, part.springs);
}

/// The mesh of the local lattice: its points (part.local) and the triangles with an owned
/// corner (part.triangles, in increasing global id), corners renumbered, with their regions.
/// Every corner of such a triangle neighbours the owned corner, so it is local. Both triangles
/// of a spring with an owned end are among them: the break pass over the local lattice
/// (fracture/break_pass.hpp) sees what the whole pass sees at each of its springs. No node
/// groups (the sets are resolved on the whole problem). all_local_corners: every triangle of
/// the whole mesh whose corners are all local instead, in increasing global id (with two
/// rings of ghosts, both triangles of every local spring, cst's principal measure).
TriMesh local_mesh(const TriMesh& global, const RankPart& part, bool all_local_corners = false);

/// A per-spring array of the whole lattice (critical strains, ...) at the local springs.
std::vector<double> local_spring_values(const std::vector<double>& global,
                                        const std::vector<int>& springs);
inline std::vector<double> local_spring_values(const std::vector<double>& global,
                                               const RankPart& part) {
  return local_spring_values(global, part.springs);
}

/// The loads of the owned points, in local numbering: each load keeps its time function and
/// its entries at owned points, in their order (a load with none stays, empty).
std::vector<TimedLoad> local_loads(const std::vector<TimedLoad>& global, const RankPart& part);

/// The motions of the owned points, in local numbering, in the same way: each motion keeps its
/// history and its owned nodes in their order. A ghost's driven DOF follows its history on its
/// owner, which sends it with the other positions.
std::vector<PrescribedMotion> local_motions(const std::vector<PrescribedMotion>& global,
                                            const RankPart& part);

}  // namespace lsma

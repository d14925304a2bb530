// The partition of the lattice over MPI ranks (docs/parallel.md, "Ownership and ghosts"). Pure
// and MPI-free: every rank computes the same partition from the same lattice, with no
// communication.
//
// The point graph has the lattice points as vertices and the springs as edges. METIS
// (METIS_PartGraphKway, fixed seed) cuts it into parts, with vertex weights equal to the number
// of springs at a point. For each rank the partition then gives:
//  - owned:     the points the rank owns: it integrates them and computes their terms;
//  - ghosts:    the points of other ranks that are joined to an owned point by a spring or
//               share a triangle with one: the data every force law, the break pass and
//               softening read at an owned point or at a spring or triangle the rank decides;
//  - springs:   the springs the rank evaluates, those with at least one owned end (a spring
//               across the cut is evaluated on both sides, each for its own end);
//  - decided springs and triangles: each spring is decided by the owner of its node i, and each
//               triangle by the owner of its lowest corner; exactly one rank decides each;
//  - neighbours: per other rank, the owned points to send to it and the ghosts to receive from
//               it. Both lists are sorted by global id, so sender and receiver agree.
// Every list holds global ids in increasing order. The local numbering (owned and ghosts
// together, in increasing global id: `local`) is monotone, so that a node's springs keep
// their one-process order in a lattice cut to them.
#pragma once

#include <array>
#include <span>
#include <vector>

namespace lsma {

/// The point graph, compressed-row: point a's neighbours are
/// neighbour[offset[a] .. offset[a+1]), sorted, without a and without repeats.
struct PointGraph {
  std::vector<int> offset;     // length n + 1
  std::vector<int> neighbour;  // length offset[n]
  int n_points() const { return static_cast<int>(offset.size()) - 1; }
  int degree(int a) const { return offset[a + 1] - offset[a]; }
};

/// The graph of n points joined by springs (spring_i[s], spring_j[s]) and, when given, by the
/// edges of the triangles. Throws InternalError on an end outside [0, n) or a spring
/// joining a point to itself.
PointGraph point_graph(int n, std::span<const int> spring_i, std::span<const int> spring_j,
                       std::span<const std::array<int, 3>> triangles = {});

/// The graph joining each point to the points within two edges of it in g (its neighbours and
/// theirs), in increasing id.
PointGraph two_rings(const PointGraph& g);

/// The part of each point, in [0, parts): the springs' graph cut by METIS_PartGraphKway,
/// the vertex weights being the degree + 1, with a fixed seed, so the same graph always gives
/// the same parts. parts = 1: all zero, without METIS. Throws InternalError if parts < 1 or
/// parts > n, or if METIS fails.
std::vector<int> partition_points(const PointGraph& springs, int parts);

/// What one rank exchanges with another.
struct NeighbourRank {
  int rank = 0;
  std::vector<int> send;  // owned points the other rank holds as ghosts
  std::vector<int> recv;  // ghosts the other rank owns
};

/// One rank's share (global ids, increasing).
struct RankPart {
  int rank = 0, ranks = 1;
  std::vector<int> owned, ghosts;
  std::vector<int> local;  // owned and ghosts merged: the local numbering
  // Owned points with no ghost among their neighbours (interior), and those with one
  // (boundary): the interior forces can be computed while the halo exchange is under way.
  std::vector<int> interior, boundary;
  std::vector<int> springs;  // springs with an owned end, evaluated by this rank
  // Of those, the springs with both ends owned and those across the cut.
  std::vector<int> interior_springs, cut_springs;
  std::vector<int> decided_springs;    // springs whose node i this rank owns
  std::vector<int> triangles;          // triangles with an owned corner
  std::vector<int> decided_triangles;  // triangles whose lowest corner this rank owns
  // Springs joining two ghosts along an edge of a triangle with an owned corner. They act on
  // ghosts only, but a fracture run holds them too: their break releases such a triangle,
  // whose blocks are in springs with an owned end (docs/parallel.md, "Fracture").
  std::vector<int> ghost_edge_springs;
  std::vector<NeighbourRank>
      neighbours;  // increasing rank, only those with something to send or receive

  /// The local index of global point `point` (its position in `local`); -1 if the rank does not
  /// hold it.
  int local_index(int point) const;
};

/// Rank `rank`'s share of the partition `part` (from partition_points, or any assignment of
/// points to ranks in [0, ranks)) of the lattice of n points, springs (spring_i, spring_j) and
/// triangles (may be empty). `needs` is point_graph(n, spring_i, spring_j, triangles).
RankPart rank_part(const PointGraph& needs, std::span<const int> spring_i,
                   std::span<const int> spring_j, std::span<const std::array<int, 3>> triangles,
                   std::span<const int> part, int ranks, int rank);

/// What a partition asks of every rank, counted for all ranks in one pass (no RankPart per
/// rank: `lsma partition` reports it for thousands of parts). Per rank: the points it owns,
/// its ghosts (as RankPart::ghosts), its owned points with a ghost neighbour (RankPart::
/// boundary), the other ranks it exchanges with, and the point values its halo exchange sends
/// per array (each boundary point once to every rank that holds it as a ghost; the sum over
/// the ranks equals the sum of the ghosts).
struct PartitionStats {
  std::vector<long> owned, ghosts, boundary, neighbour_ranks, sent;
};
PartitionStats partition_stats(const PointGraph& needs, std::span<const int> part, int ranks);

/// The send and receive lists of a rank for the halo exchange, as indices into the arrays the
/// exchange works on. `local`: local indices (RankPart::local_index), for arrays over the local
/// points; otherwise the global ids, for arrays over all points.
struct HaloPattern {
  struct Link {
    int rank = 0;
    std::vector<int> send, recv;
  };
  std::vector<Link> links;
};
HaloPattern halo_pattern(const RankPart& part, bool local);

}  // namespace lsma

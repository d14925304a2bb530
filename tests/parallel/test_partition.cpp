// The partition's invariants (parallel/partition.hpp, docs/parallel.md), checked against brute
// force over the points, springs and triangles of two meshes, for several rank counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "lsma/core/error.hpp"
#include "lsma/parallel/partition.hpp"
#include "mesh_springs.hpp"

namespace lsma {
namespace {

using test::MeshSprings;

PointGraph springs_graph(const MeshSprings& m) { return point_graph(m.n, m.i, m.j); }
PointGraph needs_graph(const MeshSprings& m) { return point_graph(m.n, m.i, m.j, m.tri); }

std::vector<RankPart> all_parts(const MeshSprings& m, int ranks) {
  const std::vector<int> part = partition_points(springs_graph(m), ranks);
  const PointGraph needs = needs_graph(m);
  std::vector<RankPart> parts;
  for (int r = 0; r < ranks; ++r)
    parts.push_back(rank_part(needs, m.i, m.j, m.tri, part, ranks, r));
  return parts;
}

const int rank_counts[] = {1, 2, 3, 4, 7};

TEST(PointGraph, NeighboursAreTheSpringsOtherEndsSortedOnce) {
  // A square split by one diagonal, its diagonal given twice and one spring reversed.
  const std::vector<int> i = {0, 1, 0, 2, 0, 3}, j = {1, 2, 2, 3, 3, 2};
  const PointGraph g = point_graph(4, i, j);
  EXPECT_EQ(g.offset, (std::vector<int>{0, 3, 5, 8, 10}));
  EXPECT_EQ(g.neighbour, (std::vector<int>{1, 2, 3, 0, 2, 0, 1, 3, 0, 2}));
  // A triangle's edges join its corners even where no spring does.
  const std::vector<std::array<int, 3>> tri = {{0, 1, 3}};
  const PointGraph h = point_graph(4, std::vector<int>{0}, std::vector<int>{2}, tri);
  EXPECT_EQ(h.neighbour, (std::vector<int>{1, 2, 3, 0, 3, 0, 0, 1}));
}

TEST(PointGraph, BadSpringsAreInternalErrors) {
  EXPECT_THROW(point_graph(3, std::vector<int>{0}, std::vector<int>{3}), InternalError);
  EXPECT_THROW(point_graph(3, std::vector<int>{-1}, std::vector<int>{1}), InternalError);
  EXPECT_THROW(point_graph(3, std::vector<int>{1}, std::vector<int>{1}), InternalError);
  EXPECT_THROW(point_graph(3, std::vector<int>{0, 1}, std::vector<int>{1}), InternalError);
  const PointGraph g = point_graph(3, std::vector<int>{0, 1}, std::vector<int>{1, 2});
  EXPECT_THROW(partition_points(g, 0), InternalError);
  EXPECT_THROW(partition_points(g, 4), InternalError);
}

TEST(Partition, EveryPointIsOwnedOnceAndThePartsAreBalanced) {
  for (const MeshSprings& m : test::test_meshes())
    for (int ranks : rank_counts) {
      SCOPED_TRACE(m.name + ", " + std::to_string(ranks) + " ranks");
      const std::vector<RankPart> parts = all_parts(m, ranks);
      std::vector<int> owner(m.n, -1);
      const PointGraph g = springs_graph(m);
      long total_weight = 0;
      for (int a = 0; a < m.n; ++a) total_weight += g.degree(a) + 1;
      for (const RankPart& p : parts) {
        ASSERT_FALSE(p.owned.empty());
        ASSERT_TRUE(std::is_sorted(p.owned.begin(), p.owned.end()));
        long weight = 0;
        for (int a : p.owned) {
          ASSERT_EQ(owner[a], -1) << "point " << a << " owned twice";
          owner[a] = p.rank;
          weight += g.degree(a) + 1;
        }
        // METIS's default imbalance tolerance is 3 % of the mean part weight.
        EXPECT_LE(weight, 1.05 * static_cast<double>(total_weight) / ranks);
      }
      EXPECT_EQ(std::count(owner.begin(), owner.end(), -1), 0);
    }
}

TEST(Partition, EachRankEvaluatesEverySpringOfItsPointsAndDecidesEachSpringOnce) {
  for (const MeshSprings& m : test::test_meshes())
    for (int ranks : rank_counts) {
      SCOPED_TRACE(m.name + ", " + std::to_string(ranks) + " ranks");
      const std::vector<int> part = partition_points(springs_graph(m), ranks);
      const std::vector<RankPart> parts = all_parts(m, ranks);
      std::vector<int> decider(m.i.size(), -1), tri_decider(m.tri.size(), -1);
      for (const RankPart& p : parts) {
        std::vector<int> expected, interior, cut;
        for (int s = 0; s < static_cast<int>(m.i.size()); ++s) {
          const bool a = part[m.i[s]] == p.rank, b = part[m.j[s]] == p.rank;
          if (a || b) expected.push_back(s);
          if (a && b) interior.push_back(s);
          if (a != b) cut.push_back(s);
        }
        EXPECT_EQ(p.springs, expected);
        EXPECT_EQ(p.interior_springs, interior);
        EXPECT_EQ(p.cut_springs, cut);
        for (int s : p.decided_springs) {
          EXPECT_EQ(part[m.i[s]], p.rank);
          EXPECT_EQ(decider[s], -1);
          decider[s] = p.rank;
        }
        std::vector<int> tris;
        for (int e = 0; e < static_cast<int>(m.tri.size()); ++e) {
          const auto& t = m.tri[e];
          if (part[t[0]] == p.rank || part[t[1]] == p.rank || part[t[2]] == p.rank)
            tris.push_back(e);
        }
        EXPECT_EQ(p.triangles, tris);
        for (int e : p.decided_triangles) {
          EXPECT_EQ(tri_decider[e], -1);
          tri_decider[e] = p.rank;
          EXPECT_TRUE(std::binary_search(p.triangles.begin(), p.triangles.end(), e));
        }
      }
      EXPECT_EQ(std::count(decider.begin(), decider.end(), -1), 0);
      EXPECT_EQ(std::count(tri_decider.begin(), tri_decider.end(), -1), 0);
    }
}

TEST(Partition, GhostsAreExactlyThePointsTheRankReads) {
  for (const MeshSprings& m : test::test_meshes())
    for (int ranks : rank_counts) {
      SCOPED_TRACE(m.name + ", " + std::to_string(ranks) + " ranks");
      const std::vector<int> part = partition_points(springs_graph(m), ranks);
      for (const RankPart& p : all_parts(m, ranks)) {
        // Needed: the other ends of the owned points' springs, and the corners of the
        // triangles with an owned corner, that are not owned.
        std::set<int> needed;
        for (std::size_t s = 0; s < m.i.size(); ++s) {
          if (part[m.i[s]] == p.rank && part[m.j[s]] != p.rank) needed.insert(m.j[s]);
          if (part[m.j[s]] == p.rank && part[m.i[s]] != p.rank) needed.insert(m.i[s]);
        }
        for (const auto& t : m.tri)
          if (part[t[0]] == p.rank || part[t[1]] == p.rank || part[t[2]] == p.rank)
            for (int a : t)
              if (part[a] != p.rank) needed.insert(a);
        EXPECT_EQ(p.ghosts, std::vector<int>(needed.begin(), needed.end()));
        // Everything the rank evaluates or decides reads only points it holds: the springs'
        // ends, the triangles' corners, and the corners of the decided springs' triangles
        // (the principal strain measure of cst).
        for (int s : p.springs) {
          EXPECT_GE(p.local_index(m.i[s]), 0);
          EXPECT_GE(p.local_index(m.j[s]), 0);
        }
        for (int e : p.triangles)
          for (int a : m.tri[e]) EXPECT_GE(p.local_index(a), 0);
        for (const auto& t : m.tri)
          for (int k = 0; k < 3; ++k) {
            // the edge's spring (i, j), i < j, is decided by the owner of i
            if (part[std::min(t[k], t[(k + 1) % 3])] != p.rank) continue;
            for (int c : t) EXPECT_GE(p.local_index(c), 0);
          }
        // Interior points read no ghost.
        const PointGraph needs = needs_graph(m);
        for (int a : p.interior)
          for (int k = needs.offset[a]; k < needs.offset[a + 1]; ++k)
            EXPECT_EQ(part[needs.neighbour[k]], p.rank);
        std::vector<int> all;
        std::merge(p.interior.begin(), p.interior.end(), p.boundary.begin(), p.boundary.end(),
                   std::back_inserter(all));
        EXPECT_EQ(all, p.owned);
        if (ranks > 1) {
          EXPECT_FALSE(p.boundary.empty());
        }
      }
    }
}

// cst's principal measure under mpirun (parallel/partition_report.hpp, halo_graph): with the
// points within two edges as a rank's needs, both triangles of every spring it holds (those
// with an owned end and those between two ghosts along a local triangle) have all their
// corners local. two_rings against a breadth-first search to depth 2.
TEST(Partition, TwoRingsHoldBothTrianglesOfEveryLocalSpring) {
  for (const MeshSprings& m : test::test_meshes())
    for (int ranks : rank_counts) {
      SCOPED_TRACE(m.name + ", " + std::to_string(ranks) + " ranks");
      const PointGraph one = needs_graph(m), two = two_rings(one);
      for (int a = 0; a < m.n; ++a) {
        std::set<int> near;
        for (int k = one.offset[a]; k < one.offset[a + 1]; ++k) {
          near.insert(one.neighbour[k]);
          const int b = one.neighbour[k];
          for (int l = one.offset[b]; l < one.offset[b + 1]; ++l) near.insert(one.neighbour[l]);
        }
        near.erase(a);
        ASSERT_EQ(std::vector<int>(two.neighbour.begin() + two.offset[a],
                                   two.neighbour.begin() + two.offset[a + 1]),
                  std::vector<int>(near.begin(), near.end()));
      }
      const std::vector<int> part = partition_points(springs_graph(m), ranks);
      for (int r = 0; r < ranks; ++r) {
        const RankPart p = rank_part(two, m.i, m.j, m.tri, part, ranks, r);
        std::vector<int> held = p.springs;
        held.insert(held.end(), p.ghost_edge_springs.begin(), p.ghost_edge_springs.end());
        for (int s : held)
          for (const auto& t : m.tri) {
            const bool has_edge = std::count(t.begin(), t.end(), m.i[s]) == 1 &&
                                  std::count(t.begin(), t.end(), m.j[s]) == 1;
            if (!has_edge) continue;
            for (int c : t) EXPECT_GE(p.local_index(c), 0) << "spring " << s;
          }
        if (ranks > 1) {
          EXPECT_FALSE(p.ghost_edge_springs.empty());
        }
      }
    }
}

TEST(Partition, SendListsAreTheOtherRanksReceiveLists) {
  for (const MeshSprings& m : test::test_meshes())
    for (int ranks : rank_counts) {
      SCOPED_TRACE(m.name + ", " + std::to_string(ranks) + " ranks");
      const std::vector<int> part = partition_points(springs_graph(m), ranks);
      const std::vector<RankPart> parts = all_parts(m, ranks);
      for (const RankPart& p : parts) {
        std::vector<int> received;
        for (const NeighbourRank& nb : p.neighbours) {
          EXPECT_NE(nb.rank, p.rank);
          const auto& other = parts[nb.rank].neighbours;
          const auto back = std::find_if(other.begin(), other.end(),
                                         [&](const NeighbourRank& o) { return o.rank == p.rank; });
          ASSERT_NE(back, other.end());
          EXPECT_EQ(nb.send, back->recv);
          EXPECT_EQ(nb.recv, back->send);
          for (int a : nb.recv) EXPECT_EQ(part[a], nb.rank);
          received.insert(received.end(), nb.recv.begin(), nb.recv.end());
        }
        std::sort(received.begin(), received.end());
        EXPECT_EQ(received, p.ghosts);  // every ghost comes from its owner, once
      }
    }
}

// partition_stats counts, for all ranks in one pass, what each RankPart lists.
TEST(Partition, StatsCountWhatEachRanksPartLists) {
  for (const MeshSprings& m : test::test_meshes())
    for (int ranks : rank_counts) {
      SCOPED_TRACE(m.name + ", " + std::to_string(ranks) + " ranks");
      const std::vector<int> part = partition_points(springs_graph(m), ranks);
      const PartitionStats st = partition_stats(needs_graph(m), part, ranks);
      const std::vector<RankPart> parts = all_parts(m, ranks);
      for (const RankPart& p : parts) {
        EXPECT_EQ(st.owned[p.rank], static_cast<long>(p.owned.size()));
        EXPECT_EQ(st.ghosts[p.rank], static_cast<long>(p.ghosts.size()));
        EXPECT_EQ(st.boundary[p.rank], static_cast<long>(p.boundary.size()));
        EXPECT_EQ(st.neighbour_ranks[p.rank], static_cast<long>(p.neighbours.size()));
        long sent = 0;
        for (const NeighbourRank& nb : p.neighbours) sent += static_cast<long>(nb.send.size());
        EXPECT_EQ(st.sent[p.rank], sent);
      }
    }
}

TEST(Partition, OneRankOwnsEverythingAndExchangesNothing) {
  for (const MeshSprings& m : test::test_meshes()) {
    const std::vector<RankPart> parts = all_parts(m, 1);
    const RankPart& p = parts[0];
    std::vector<int> points(m.n), springs(m.i.size());
    for (int a = 0; a < m.n; ++a) points[a] = a;
    for (std::size_t s = 0; s < springs.size(); ++s) springs[s] = static_cast<int>(s);
    EXPECT_EQ(p.owned, points);
    EXPECT_EQ(p.local, points);
    EXPECT_EQ(p.interior, points);
    EXPECT_TRUE(p.ghosts.empty());
    EXPECT_TRUE(p.boundary.empty());
    EXPECT_TRUE(p.neighbours.empty());
    EXPECT_TRUE(p.cut_springs.empty());
    EXPECT_EQ(p.springs, springs);
    EXPECT_EQ(p.decided_springs, springs);
    EXPECT_EQ(p.decided_triangles.size(), m.tri.size());
  }
}

TEST(Partition, TheSameGraphGivesTheSameParts) {
  for (const MeshSprings& m : test::test_meshes())
    for (int ranks : {2, 3, 7}) {
      const std::vector<int> first = partition_points(springs_graph(m), ranks);
      EXPECT_EQ(partition_points(springs_graph(m), ranks), first) << m.name << ", " << ranks;
    }
}

TEST(Partition, LocalNumberingIsMonotoneAndTheHaloPatternMapsBack) {
  for (const MeshSprings& m : test::test_meshes())
    for (const RankPart& p : all_parts(m, 3)) {
      EXPECT_TRUE(std::is_sorted(p.local.begin(), p.local.end()));
      EXPECT_EQ(p.local.size(), p.owned.size() + p.ghosts.size());
      for (std::size_t k = 0; k < p.local.size(); ++k)
        EXPECT_EQ(p.local_index(p.local[k]), static_cast<int>(k));
      const HaloPattern global = halo_pattern(p, false), local = halo_pattern(p, true);
      ASSERT_EQ(global.links.size(), p.neighbours.size());
      ASSERT_EQ(local.links.size(), p.neighbours.size());
      for (std::size_t l = 0; l < p.neighbours.size(); ++l) {
        EXPECT_EQ(global.links[l].send, p.neighbours[l].send);
        EXPECT_EQ(global.links[l].recv, p.neighbours[l].recv);
        for (std::size_t k = 0; k < local.links[l].send.size(); ++k)
          EXPECT_EQ(p.local[local.links[l].send[k]], p.neighbours[l].send[k]);
        for (std::size_t k = 0; k < local.links[l].recv.size(); ++k)
          EXPECT_EQ(p.local[local.links[l].recv[k]], p.neighbours[l].recv[k]);
      }
      // A point another rank alone holds has no local index.
      for (int a = 0; a < m.n; ++a)
        if (!std::binary_search(p.local.begin(), p.local.end(), a)) {
          EXPECT_EQ(p.local_index(a), -1);
          break;
        }
    }
}

}  // namespace
}  // namespace lsma

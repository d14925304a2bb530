#include "lsma/parallel/partition.hpp"

#include <metis.h>

#include <algorithm>
#include <string>
#include <utility>

#include "lsma/core/error.hpp"

namespace lsma {

PointGraph point_graph(int n, std::span<const int> spring_i, std::span<const int> spring_j,
                       std::span<const std::array<int, 3>> triangles) {
  LSMA_REQUIRE(n >= 0 && spring_i.size() == spring_j.size(), "point_graph: springs need both ends");
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(n));
  auto join = [&](int a, int b) {
    LSMA_REQUIRE(a >= 0 && a < n && b >= 0 && b < n, "point_graph: point " +
                                                         std::to_string(a < 0 || a >= n ? a : b) +
                                                         " outside [0, " + std::to_string(n) + ")");
    LSMA_REQUIRE(a != b, "point_graph: a spring joins point " + std::to_string(a) + " to itself");
    adj[a].push_back(b);
    adj[b].push_back(a);
  };
  for (std::size_t s = 0; s < spring_i.size(); ++s) join(spring_i[s], spring_j[s]);
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) join(t[k], t[(k + 1) % 3]);
  PointGraph g;
  g.offset.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int a = 0; a < n; ++a) {
    auto& list = adj[a];
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    g.offset[a + 1] = g.offset[a] + static_cast<int>(list.size());
  }
  g.neighbour.reserve(static_cast<std::size_t>(g.offset[n]));
  for (const auto& list : adj) g.neighbour.insert(g.neighbour.end(), list.begin(), list.end());
  return g;
}

std::vector<int> partition_points(const PointGraph& springs, int parts) {
  const int n = springs.n_points();
  LSMA_REQUIRE(
      parts >= 1 && parts <= std::max(n, 1),
      "partition_points: " + std::to_string(parts) + " parts of " + std::to_string(n) + " points");
  std::vector<int> part(static_cast<std::size_t>(n), 0);
  if (parts == 1) return part;
  static_assert(sizeof(idx_t) == sizeof(int), "Debian's METIS uses 32-bit indices");
  std::vector<idx_t> xadj(springs.offset.begin(), springs.offset.end());
  std::vector<idx_t> adjncy(springs.neighbour.begin(), springs.neighbour.end());
  std::vector<idx_t> vwgt(static_cast<std::size_t>(n));
  for (int a = 0; a < n; ++a) vwgt[a] = springs.degree(a) + 1;  // the node loop's work
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_SEED] = 1;  // METIS's randomised matching, fixed: the same parts each time
  options[METIS_OPTION_NUMBERING] = 0;
  idx_t nvtxs = n, ncon = 1, nparts = parts, objval = 0;
  std::vector<idx_t> out(static_cast<std::size_t>(n));
  const int status =
      METIS_PartGraphKway(&nvtxs, &ncon, xadj.data(), adjncy.data(), vwgt.data(), nullptr, nullptr,
                          &nparts, nullptr, nullptr, options, &objval, out.data());
  LSMA_REQUIRE(status == METIS_OK, "partition_points: METIS_PartGraphKway failed (status " +
                                       std::to_string(status) + ")");
  for (int a = 0; a < n; ++a) part[a] = out[a];
  return part;
}

PointGraph two_rings(const PointGraph& g) {
  const int n = g.n_points();
  PointGraph out;
  out.offset.assign(static_cast<std::size_t>(n) + 1, 0);
  std::vector<int> mark(static_cast<std::size_t>(n), -1), near;
  for (int a = 0; a < n; ++a) {
    near.clear();
    mark[a] = a;
    for (int k = g.offset[a]; k < g.offset[a + 1]; ++k) {
      const int b = g.neighbour[k];
      if (mark[b] != a) mark[b] = a, near.push_back(b);
      for (int l = g.offset[b]; l < g.offset[b + 1]; ++l) {
        const int c = g.neighbour[l];
        if (mark[c] != a) mark[c] = a, near.push_back(c);
      }
    }
    std::sort(near.begin(), near.end());
    out.neighbour.insert(out.neighbour.end(), near.begin(), near.end());
    out.offset[a + 1] = static_cast<int>(out.neighbour.size());
  }
  return out;
}

int RankPart::local_index(int point) const {
  const auto it = std::lower_bound(local.begin(), local.end(), point);
  return it != local.end() && *it == point ? static_cast<int>(it - local.begin()) : -1;
}

RankPart rank_part(const PointGraph& needs, std::span<const int> spring_i,
                   std::span<const int> spring_j, std::span<const std::array<int, 3>> triangles,
                   std::span<const int> part, int ranks, int rank) {
  const int n = needs.n_points();
  LSMA_REQUIRE(static_cast<int>(part.size()) == n, "rank_part: one part per point");
  LSMA_REQUIRE(ranks >= 1 && rank >= 0 && rank < ranks, "rank_part: rank outside [0, ranks)");
  for (int p : part) LSMA_REQUIRE(p >= 0 && p < ranks, "rank_part: a part outside [0, ranks)");
  RankPart r;
  r.rank = rank;
  r.ranks = ranks;
  std::vector<char> ghost(static_cast<std::size_t>(n), 0);
  std::vector<std::vector<int>> send(static_cast<std::size_t>(ranks));
  std::vector<int> last_sent(static_cast<std::size_t>(ranks), -1);  // no point listed twice
  for (int a = 0; a < n; ++a) {
    if (part[a] != rank) continue;
    r.owned.push_back(a);
    bool on_boundary = false;
    for (int k = needs.offset[a]; k < needs.offset[a + 1]; ++k) {
      const int b = needs.neighbour[k], q = part[b];
      if (q == rank) continue;
      on_boundary = true;
      ghost[b] = 1;
      if (last_sent[q] != a) send[q].push_back(a), last_sent[q] = a;
    }
    (on_boundary ? r.boundary : r.interior).push_back(a);
  }
  std::vector<std::vector<int>> recv(static_cast<std::size_t>(ranks));
  for (int b = 0; b < n; ++b)
    if (ghost[b]) {
      r.ghosts.push_back(b);
      recv[part[b]].push_back(b);
    }
  std::merge(r.owned.begin(), r.owned.end(), r.ghosts.begin(), r.ghosts.end(),
             std::back_inserter(r.local));
  for (int q = 0; q < ranks; ++q)
    if (!send[q].empty() || !recv[q].empty())
      r.neighbours.push_back({q, std::move(send[q]), std::move(recv[q])});

  LSMA_REQUIRE(spring_i.size() == spring_j.size(), "rank_part: springs need both ends");
  for (std::size_t s = 0; s < spring_i.size(); ++s) {
    const bool own_i = part[spring_i[s]] == rank, own_j = part[spring_j[s]] == rank;
    if (!own_i && !own_j) continue;
    const int id = static_cast<int>(s);
    r.springs.push_back(id);
    (own_i && own_j ? r.interior_springs : r.cut_springs).push_back(id);
    if (own_i) r.decided_springs.push_back(id);
  }
  std::vector<std::pair<int, int>> ghost_edges;  // (lower, higher) end
  for (std::size_t e = 0; e < triangles.size(); ++e) {
    const auto& t = triangles[e];
    if (part[t[0]] != rank && part[t[1]] != rank && part[t[2]] != rank) continue;
    r.triangles.push_back(static_cast<int>(e));
    if (part[std::min({t[0], t[1], t[2]})] == rank)
      r.decided_triangles.push_back(static_cast<int>(e));
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (part[a] != rank && part[b] != rank)
        ghost_edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(ghost_edges.begin(), ghost_edges.end());
  for (std::size_t s = 0; s < spring_i.size() && !ghost_edges.empty(); ++s) {
    const int a = spring_i[s], b = spring_j[s];
    if (part[a] == rank || part[b] == rank) continue;
    if (std::binary_search(ghost_edges.begin(), ghost_edges.end(),
                           std::pair<int, int>(std::min(a, b), std::max(a, b))))
      r.ghost_edge_springs.push_back(static_cast<int>(s));
  }
  return r;
}

PartitionStats partition_stats(const PointGraph& needs, std::span<const int> part, int ranks) {
  const int n = needs.n_points();
  LSMA_REQUIRE(static_cast<int>(part.size()) == n && ranks >= 1,
               "partition_stats: one part per point");
  PartitionStats st;
  for (auto* v : {&st.owned, &st.ghosts, &st.boundary, &st.neighbour_ranks, &st.sent})
    v->assign(static_cast<std::size_t>(ranks), 0);
  std::vector<std::pair<int, int>> links;  // (rank, other rank) that exchange
  std::vector<int> others;                 // the other ranks among a point's neighbours
  for (int a = 0; a < n; ++a) {
    const int r = part[a];
    LSMA_REQUIRE(r >= 0 && r < ranks, "partition_stats: a part outside [0, ranks)");
    ++st.owned[r];
    others.clear();
    for (int k = needs.offset[a]; k < needs.offset[a + 1]; ++k)
      if (part[needs.neighbour[k]] != r) others.push_back(part[needs.neighbour[k]]);
    std::sort(others.begin(), others.end());
    others.erase(std::unique(others.begin(), others.end()), others.end());
    if (!others.empty()) ++st.boundary[r];
    st.sent[r] += static_cast<long>(others.size());
    for (int q : others) {
      ++st.ghosts[q];  // a is a ghost of q: it neighbours a point q owns
      links.emplace_back(r, q);
    }
  }
  std::sort(links.begin(), links.end());
  links.erase(std::unique(links.begin(), links.end()), links.end());
  for (const auto& [r, q] : links) ++st.neighbour_ranks[r];
  return st;
}

HaloPattern halo_pattern(const RankPart& part, bool local) {
  HaloPattern h;
  auto index = [&](const std::vector<int>& points) {
    if (!local) return points;
    std::vector<int> out;
    out.reserve(points.size());
    for (int a : points) out.push_back(part.local_index(a));
    return out;
  };
  for (const NeighbourRank& nb : part.neighbours)
    h.links.push_back({nb.rank, index(nb.send), index(nb.recv)});
  return h;
}

}  // namespace lsma

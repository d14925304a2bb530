#include "lsma/parallel/partition_report.hpp"

#include <algorithm>
#include <numeric>
#include <string>
#include <vector>

#include "lsma/core/error.hpp"
#include "lsma/parallel/partition.hpp"

namespace lsma {

namespace {

nlohmann::json spread(const std::vector<long>& per_rank) {
  const auto [lo, hi] = std::minmax_element(per_rank.begin(), per_rank.end());
  const double mean = static_cast<double>(std::accumulate(per_rank.begin(), per_rank.end(), 0L)) /
                      static_cast<double>(per_rank.size());
  return {{"min", *lo}, {"mean", mean}, {"max", *hi}};
}

}  // namespace

int halo_values_per_point(const Problem& p) {
  if (p.deck.fracture)
    for (const Material& m : p.fe.region_material) {
      const SofteningLaw law = softening_law(m, p.deck.plane);
      if (law.softens() && law.rate_law != RateLaw::none) return 5;
    }
  return 3;
}

bool principal_measure_of_cst(const Problem& p) {
  return p.deck.fracture && p.deck.fracture->measure == StrainMeasure::principal &&
         !p.lattice.has_rotation();
}

PointGraph halo_graph(const Problem& p) {
  const auto& sp = p.lattice.springs;
  PointGraph g = point_graph(p.lattice.n_nodes(), sp.i, sp.j, p.mesh.tri);
  return principal_measure_of_cst(p) ? two_rings(g) : g;
}

nlohmann::json partition_report(const Problem& p, int ranks) {
  const int n = p.lattice.n_nodes();
  if (ranks < 1 || ranks > n)
    throw InputError("lsma partition: --ranks " + std::to_string(ranks) + " outside [1, " +
                     std::to_string(n) + "] (the lattice's points of " + p.deck.path + ")");
  const auto& sp = p.lattice.springs;
  // As the distributed run cuts it (parallel/distributed_run.cpp).
  const std::vector<int> part = partition_points(point_graph(n, sp.i, sp.j), ranks);
  const PartitionStats st = partition_stats(halo_graph(p), part, ranks);
  const long bytes_per_value = halo_values_per_point(p) * static_cast<long>(sizeof(double));
  const long sent = std::accumulate(st.sent.begin(), st.sent.end(), 0L);
  return {{"deck", p.deck.path},
          {"ranks", ranks},
          {"points", n},
          {"springs", p.lattice.n_springs()},
          {"owned", spread(st.owned)},
          {"ghosts", spread(st.ghosts)},
          {"boundary", spread(st.boundary)},
          {"neighbour_ranks", spread(st.neighbour_ranks)},
          {"sent_values", spread(st.sent)},
          {"halo_bytes_per_step", sent * bytes_per_value},
          {"max_rank_bytes_per_step",
           *std::max_element(st.sent.begin(), st.sent.end()) * bytes_per_value}};
}

}  // namespace lsma

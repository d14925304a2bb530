#include "lsma/mesh/boundary_edges.hpp"

#include <algorithm>
#include <tuple>

namespace lsma {

std::vector<std::array<int, 2>> boundary_edges(const TriMesh& mesh) {
  // (min, max, a, b) for every triangle edge a->b; an edge seen once is on the boundary.
  std::vector<std::tuple<int, int, int, int>> e;
  e.reserve(3 * mesh.tri.size());
  for (const auto& t : mesh.tri)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      e.emplace_back(std::min(a, b), std::max(a, b), a, b);
    }
  std::sort(e.begin(), e.end());
  std::vector<std::array<int, 2>> out;
  for (std::size_t k = 0; k < e.size();) {
    std::size_t l = k + 1;
    while (l < e.size() && std::get<0>(e[l]) == std::get<0>(e[k]) &&
           std::get<1>(e[l]) == std::get<1>(e[k]))
      ++l;
    if (l - k == 1) out.push_back({std::get<2>(e[k]), std::get<3>(e[k])});
    k = l;
  }
  return out;
}

}  // namespace lsma

#include "lsma/lattice/lattice.hpp"

#include <algorithm>
#include <cmath>

namespace lsma {

void NodeArrays::resize(int n) {
  for (auto* a : {&x0, &y0, &u, &v, &phi, &mass, &inertia}) a->assign(n, 0.0);
  fixed.assign(n, 0);
}

void SpringArrays::resize(int m) {
  i.assign(m, 0);
  j.assign(m, 0);
  block.assign(9 * static_cast<std::size_t>(m), 0.0);
  length0.assign(m, 0.0);
  region.assign(m, 0);
  on_interface.assign(m, 0);
  state.assign(m, SpringState::intact);
}

void Lattice::build_adjacency() {
  const int n = n_nodes(), m = n_springs();
  adjacency.offset.assign(n + 1, 0);
  for (int s = 0; s < m; ++s) {
    ++adjacency.offset[springs.i[s] + 1];
    ++adjacency.offset[springs.j[s] + 1];
  }
  for (int a = 0; a < n; ++a) adjacency.offset[a + 1] += adjacency.offset[a];
  adjacency.slot.assign(2 * static_cast<std::size_t>(m), 0);
  std::vector<int> fill(adjacency.offset.begin(), adjacency.offset.end() - 1);
  for (int s = 0; s < m; ++s) {  // increasing s, so each node's list is sorted
    adjacency.slot[fill[springs.i[s]]++] = 2 * s;
    adjacency.slot[fill[springs.j[s]]++] = 2 * s + 1;
  }
  adjacency.max_span = 0;
  for (int s = 0; s < m; ++s)
    adjacency.max_span = std::max(adjacency.max_span, springs.j[s] - springs.i[s]);
  adjacency.first_as_i.clear();
  bool i_before_j = true;
  for (int s = 0; s < m; ++s) i_before_j = i_before_j && springs.i[s] < springs.j[s];
  if (i_before_j && std::is_sorted(springs.i.begin(), springs.i.end())) {
    adjacency.first_as_i.assign(n + 1, 0);
    for (int s = 0; s < m; ++s) ++adjacency.first_as_i[springs.i[s] + 1];
    for (int a = 0; a < n; ++a) adjacency.first_as_i[a + 1] += adjacency.first_as_i[a];
  }
}

SpringFrameStiffness spring_frame_stiffness(const Lattice& lat, int s) {
  const auto& nd = lat.nodes;
  const int i = lat.springs.i[s], j = lat.springs.j[s];
  const double dx = nd.x0[j] - nd.x0[i], dy = nd.y0[j] - nd.y0[i];
  const double len = std::hypot(dx, dy);
  const double nx = dx / len, ny = dy / len;
  const double* S = &lat.springs.block[9 * static_cast<std::size_t>(s)];
  // n^T S n, s^T S s with s = (-ny, nx); z^T S z = S(2,2).
  const double k_n = nx * (S[0] * nx + S[1] * ny) + ny * (S[3] * nx + S[4] * ny);
  const double k_s = -ny * (-S[0] * ny + S[1] * nx) + nx * (-S[3] * ny + S[4] * nx);
  return {k_n, k_s, S[8]};
}

double spring_force_scale(const Lattice& lat) {
  double scale = 0;
  for (int k = 0; k < lat.n_springs(); ++k) {
    double norm = 0;
    for (int c = 0; c < 9; ++c) norm += lat.springs.block[9 * k + c] * lat.springs.block[9 * k + c];
    scale = std::max(scale, std::sqrt(norm) * lat.springs.length0[k]);
  }
  return scale;
}

}  // namespace lsma

#include "lsma/mapping/born_model.hpp"

#include <cmath>

namespace lsma {

Lattice born_lattice(const Lattice& cst) {
  Lattice born = cst;
  born.springs_from_triangles = false;  // k_n n n^T + k_s s s^T is no sum of triangle blocks
  born.elements = {};
  const auto& nd = cst.nodes;
  for (int s = 0; s < cst.n_springs(); ++s) {
    const auto k = spring_frame_stiffness(cst, s);
    const int i = cst.springs.i[s], j = cst.springs.j[s];
    const double len = cst.springs.length0[s];
    const double nx = (nd.x0[j] - nd.x0[i]) / len, ny = (nd.y0[j] - nd.y0[i]) / len;
    double* S = &born.springs.block[9 * static_cast<std::size_t>(s)];
    for (int c = 0; c < 9; ++c) S[c] = 0.0;
    // k_n n n^T + k_s s s^T, s = (-ny, nx)
    S[0] = k.k_n * nx * nx + k.k_s * ny * ny;
    S[1] = S[3] = (k.k_n - k.k_s) * nx * ny;
    S[4] = k.k_n * ny * ny + k.k_s * nx * nx;
  }
  return born;
}

}  // namespace lsma

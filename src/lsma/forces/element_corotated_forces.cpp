#include "lsma/forces/element_corotated_forces.hpp"

#include <algorithm>
#include <utility>

namespace lsma {

double max_corotated_edge_strain(const ElementBlocks& eb, const NodeArrays& nodes, const double* u,
                                 const double* v) {
  double worst = 0;
  for (std::size_t e = 0; e < eb.tri.size(); ++e) {
    const auto& t = eb.tri[e];
    const double A11 = nodes.x0[t[1]] - nodes.x0[t[0]], A12 = nodes.x0[t[2]] - nodes.x0[t[0]];
    const double A21 = nodes.y0[t[1]] - nodes.y0[t[0]], A22 = nodes.y0[t[2]] - nodes.y0[t[0]];
    const double det = A11 * A22 - A12 * A21;
    const double b11 = A11 + u[t[1]] - u[t[0]], b12 = A12 + u[t[2]] - u[t[0]];
    const double b21 = A21 + v[t[1]] - v[t[0]], b22 = A22 + v[t[2]] - v[t[0]];
    const double F11 = (b11 * A22 - b12 * A21) / det, F12 = (-b11 * A12 + b12 * A11) / det;
    const double F21 = (b21 * A22 - b22 * A21) / det, F22 = (-b21 * A12 + b22 * A11) / det;
    const double w = std::atan2(F21 - F12, F11 + F22), c = std::cos(w), s = std::sin(w);
    for (int k = 0; k < 3; ++k) {
      if (eb.broken[3 * e + k]) continue;
      const int a = t[k], b = t[(k + 1) % 3];
      const double X = nodes.x0[b] - nodes.x0[a], Y = nodes.y0[b] - nodes.y0[a];
      const double ex = X + u[b] - u[a], ey = Y + v[b] - v[a];
      worst =
          std::max(worst, std::hypot(c * ex + s * ey - X, -s * ex + c * ey - Y) / std::hypot(X, Y));
    }
  }
  return worst;
}

void sync_broken_edges(ElementBlocks& eb, const Lattice& lat) {
  eb.broken.assign(3 * eb.tri.size(), 0);
  for (std::size_t e = 0; e < eb.tri.size(); ++e)
    for (int k = 0; k < 3; ++k)
      eb.broken[3 * e + k] = lat.springs.state[eb.spring[e][k]] != SpringState::intact ? 1 : 0;
}

}  // namespace lsma

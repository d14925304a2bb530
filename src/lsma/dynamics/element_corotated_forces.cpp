#include "lsma/dynamics/element_corotated_forces.hpp"

#include <algorithm>
#include <utility>

namespace lsma {

ElementBlocks element_blocks(const TriMesh& mesh, const FeModel& fe, const Lattice& lat) {
  ElementBlocks eb;
  eb.tri = mesh.tri;
  eb.phi_offsets = uniform_phi_carries_energy(fe.model);
  eb.spring.resize(mesh.tri.size());
  const auto& sp = lat.springs;
  auto find = [&](int a, int b) {  // springs are sorted by (i, j), i < j
    if (a > b) std::swap(a, b);
    int lo = 0, hi = sp.size();
    while (lo < hi) {
      const int mid = (lo + hi) / 2;
      if (sp.i[mid] < a || (sp.i[mid] == a && sp.j[mid] < b))
        lo = mid + 1;
      else
        hi = mid;
    }
    return lo;
  };
  for (int e = 0; e < mesh.n_tris(); ++e)
    for (int k = 0; k < 3; ++k) eb.spring[e][k] = find(mesh.tri[e][k], mesh.tri[e][(k + 1) % 3]);
  sync_broken_edges(eb, lat);
  eb.block.assign(54 * mesh.tri.size(), 0.0);
  static constexpr int pairs[6][2] = {{0, 1}, {0, 2}, {1, 0}, {1, 2}, {2, 0}, {2, 1}};
  for (int e = 0; e < mesh.n_tris(); ++e) {
    const auto& t = mesh.tri[e];
    const Material& mat = fe.region_material.at(mesh.tri_region[e]);
    Corners c;
    for (int k = 0; k < 3; ++k) c[k] = {mesh.x[t[k]], mesh.y[t[k]]};
    const Matrix9d ke = element_stiffness_3dof(
        fe.model, c, elasticity_matrix(mat.E, mat.nu, fe.plane), fe.thickness);
    for (int k = 0; k < 6; ++k)
      for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q)
          eb.block[54 * e + 9 * k + 3 * p + q] = -ke(3 * pairs[k][0] + p, 3 * pairs[k][1] + q);
  }
  return eb;
}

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

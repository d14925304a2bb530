#include "lsma/mapping/spring_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "lsma/forces/reference_forces.hpp"
#include "lsma/mapping/born_model.hpp"

namespace lsma {

namespace {

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

}  // namespace

MappingResult map_fe_to_springs(const TriMesh& mesh, const FeModel& fe) {
  const int n = mesh.n_nodes();
  // Unique edges, sorted: the springs.
  std::vector<std::uint64_t> keys;
  keys.reserve(3 * static_cast<std::size_t>(mesh.n_tris()));
  for (const auto& t : mesh.tri)
    for (int k = 0; k < 3; ++k) keys.push_back(edge_key(t[k], t[(k + 1) % 3]));
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  const int m = static_cast<int>(keys.size());

  MappingResult out;
  Lattice& lat = out.lattice;
  // What the solvers need of the element, as plain data (lattice.hpp); nothing after this
  // function sees fe.model.
  lat.dofs_per_node = dofs_per_node(fe.model);
  lat.node_frame_forces = uniform_phi_carries_energy(fe.model);
  lat.edge_moment_factor = consistent_edge_moment_factor(fe.model);
  lat.nodes.resize(n);
  lat.springs.resize(m);
  for (int a = 0; a < n; ++a) {
    lat.nodes.x0[a] = mesh.x[a];
    lat.nodes.y0[a] = mesh.y[a];
  }
  auto& sp = lat.springs;
  std::vector<int> region_max(m, -1);
  for (int s = 0; s < m; ++s) {
    sp.i[s] = static_cast<int>(keys[s] >> 32);
    sp.j[s] = static_cast<int>(keys[s] & 0xffffffffu);
    sp.length0[s] =
        std::hypot(mesh.x[sp.j[s]] - mesh.x[sp.i[s]], mesh.y[sp.j[s]] - mesh.y[sp.i[s]]);
    sp.region[s] = -1;
  }

  // Diagonal blocks K_aa, kept only for the row-sum check of Eq. 19.
  std::vector<Eigen::Matrix3d> diag(n, Eigen::Matrix3d::Zero());
  for (int e = 0; e < mesh.n_tris(); ++e) {
    const auto& t = mesh.tri[e];
    const int r = mesh.tri_region[e];
    const Material& mat = fe.region_material.at(r);
    const Corners c = triangle_corners(mesh, e);
    const Matrix9d ke = triangle_stiffness_3dof(mesh, fe, e);
    const double area = triangle_area(c);
    const double lumped = mat.density * fe.thickness * area / 3.0;
    // Rotational inertia (docs/dynamics.md): each corner gets one third of the triangle's
    // polar moment of inertia about its centroid, rho t A (a^2 + b^2 + c^2) / 36.
    const double sides2 =
        (c[1] - c[0]).squaredNorm() + (c[2] - c[1]).squaredNorm() + (c[0] - c[2]).squaredNorm();
    const double polar = mat.density * fe.thickness * area * sides2 / 36.0;
    for (int a = 0; a < 3; ++a) {
      diag[t[a]] += ke.block<3, 3>(3 * a, 3 * a);
      lat.nodes.mass[t[a]] += lumped;
      if (has_rotation(fe.model)) lat.nodes.inertia[t[a]] += polar / 3.0;
      for (int b = 0; b < 3; ++b) {
        if (a == b) continue;
        const int na = t[a], nb = t[b];
        if (na > nb) continue;  // each pair once, in the spring's own (i < j) orientation
        const int s = static_cast<int>(
            std::lower_bound(keys.begin(), keys.end(), edge_key(na, nb)) - keys.begin());
        double* S = &sp.block[9 * static_cast<std::size_t>(s)];
        for (int p = 0; p < 3; ++p)
          for (int q = 0; q < 3; ++q) S[3 * p + q] -= ke(3 * a + p, 3 * b + q);  // S_ij = -K_ij
        sp.region[s] = sp.region[s] < 0 ? r : std::min(sp.region[s], r);
        region_max[s] = std::max(region_max[s], r);
      }
    }
  }
  for (int s = 0; s < m; ++s) sp.on_interface[s] = region_max[s] != sp.region[s] ? 1 : 0;

  // Eq. 19: K_aa = sum_{b != a} S_ab (S_ab of node a's row: S for a = i, S^T for a = j).
  // The general identity adds the node-frame form's phi columns.
  std::vector<Eigen::Matrix3d> sum_s(n, Eigen::Matrix3d::Zero()),
      phi_cols(n, Eigen::Matrix3d::Zero());
  for (int s = 0; s < m; ++s) {
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> S(
        &sp.block[9 * static_cast<std::size_t>(s)]);
    sum_s[sp.i[s]] += S;
    sum_s[sp.j[s]] += S.transpose();
    const NodeFramePhiColumns c = node_frame_phi_columns(lat, s);
    phi_cols[sp.i[s]].col(2) += Eigen::Vector3d(c.at_i[0], c.at_i[1], c.at_i[2]);
    phi_cols[sp.j[s]].col(2) += Eigen::Vector3d(c.at_j[0], c.at_j[1], c.at_j[2]);
  }
  for (int a = 0; a < n; ++a) {
    const double scale = diag[a].norm();
    if (!(scale > 0.0)) continue;
    out.max_block_row_sum = std::max(out.max_block_row_sum, (diag[a] - sum_s[a]).norm() / scale);
    out.max_diagonal_identity =
        std::max(out.max_diagonal_identity, (diag[a] - sum_s[a] - phi_cols[a]).norm() / scale);
  }
  lat.build_adjacency();
  if (fe.model == ElementModel::born) lat = born_lattice(lat);  // normal and shear only
  return out;
}

}  // namespace lsma

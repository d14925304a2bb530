#include "lsma/mapping/audit.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "lsma/forces/reference_forces.hpp"
#include "lsma/forces/stiffness_entries.hpp"

namespace lsma {

double lattice_force_residual(const TriMesh& mesh, const FeModel& fe, const Lattice& lat,
                              unsigned seed) {
  const int n = mesh.n_nodes();
  const int nd = dofs_per_node(fe.model);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<double> u(n), v(n), phi(n, 0.0);
  for (int a = 0; a < n; ++a) {
    u[a] = uni(rng);
    v[a] = uni(rng);
    if (nd == 3) phi[a] = uni(rng);
  }
  Eigen::VectorXd d(nd * n);
  for (int a = 0; a < n; ++a) {
    d[nd * a] = u[a];
    d[nd * a + 1] = v[a];
    if (nd == 3) d[nd * a + 2] = phi[a];
  }
  const Eigen::VectorXd Kd = assemble_fe_stiffness(mesh, fe) * d;
  std::vector<double> fu(n), fv(n), fphi(n);
  linear_spring_forces(lat, u.data(), v.data(), phi.data(), fu.data(), fv.data(), fphi.data());
  Eigen::VectorXd f(nd * n);
  for (int a = 0; a < n; ++a) {
    f[nd * a] = fu[a];
    f[nd * a + 1] = fv[a];
    if (nd == 3) f[nd * a + 2] = fphi[a];
  }
  return (f + Kd).norm() / Kd.norm();
}

double lattice_stiffness_residual(const TriMesh& mesh, const FeModel& fe, const Lattice& lat) {
  const Eigen::SparseMatrix<double> K = assemble_fe_stiffness(mesh, fe);
  return (assemble_lattice_stiffness(lat) - K).norm() / K.norm();
}

MappingAudit audit_mapping(const TriMesh& mesh, const FeModel& fe, const Lattice& lat,
                           double max_block_row_sum, unsigned seed) {
  MappingAudit a;
  a.nodes = lat.n_nodes();
  a.springs = lat.n_springs();
  a.triangles = mesh.n_tris();
  a.max_block_row_sum = max_block_row_sum;
  a.max_diagonal_identity = map_fe_to_springs(mesh, fe).max_diagonal_identity;
  a.force_residual = lattice_force_residual(mesh, fe, lat, seed);
  a.stiffness_residual = lattice_stiffness_residual(mesh, fe, lat);
  constexpr double inf = std::numeric_limits<double>::infinity();
  a.k_n_min = a.k_s_min = a.k_r_min = inf;
  a.k_n_max = a.k_s_max = a.k_r_max = -inf;
  for (int s = 0; s < lat.n_springs(); ++s) {
    const auto k = spring_frame_stiffness(lat, s);
    a.k_n_min = std::min(a.k_n_min, k.k_n);
    a.k_n_max = std::max(a.k_n_max, k.k_n);
    a.k_s_min = std::min(a.k_s_min, k.k_s);
    a.k_s_max = std::max(a.k_s_max, k.k_s);
    a.k_r_min = std::min(a.k_r_min, k.k_r);
    a.k_r_max = std::max(a.k_r_max, k.k_r);
  }
  return a;
}

std::string to_text(const MappingAudit& a, ElementModel model) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "model               %s\n"
                "nodes               %d\n"
                "springs             %d\n"
                "triangles           %d\n"
                "force residual      %.3e   |f_lattice + K d| / |K d|, random d\n"
                "stiffness residual  %.3e   |K_lattice - K|_F / |K|_F, K_lattice from the springs\n"
                "block row sum       %.3e   max_a |sum_b K_ab| / |K_aa| (Eq. 19; not 0 for opt)\n"
                "diagonal identity   %.3e   max_a |K_aa - sum_b S_ab (I - r_ab e_phi^T)| / |K_aa|\n"
                "k_n [N/m]           min %.6e  max %.6e\n"
                "k_s [N/m]           min %.6e  max %.6e\n"
                "k_r [N m/rad]       min %.6e  max %.6e\n",
                to_string(model).c_str(), a.nodes, a.springs, a.triangles, a.force_residual,
                a.stiffness_residual, a.max_block_row_sum, a.max_diagonal_identity, a.k_n_min,
                a.k_n_max, a.k_s_min, a.k_s_max, a.k_r_min, a.k_r_max);
  return buf;
}

}  // namespace lsma

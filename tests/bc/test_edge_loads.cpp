// Fixed tractions and follower loads share one consistent edge load (bc/edge_load.hpp): at
// zero displacement a follower load q must equal the fixed normal traction q / t on every
// edge, moments included, for every model. The reference is the closed form of the
// consistent load of a uniform normal line load on a straight edge of length L: q L / 2 on
// each end along the outward normal, and corner moments M_b = -M_a = factor q L^2 / 12 with
// factor 1 for Allman's quadratic edge displacement, 3/2 (alpha_b) for OPT, 0 without phi.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../mapping/mapping_test_util.hpp"
#include "lsma/bc/boundary_conditions.hpp"
#include "lsma/bc/follower_load.hpp"
#include "lsma/mapping/spring_mapping.hpp"
#include "lsma/mesh/boundary_edges.hpp"
#include "lsma/mesh/gmsh_reader.hpp"

namespace lsma {
namespace {

struct ModelCase {
  ElementModel model;
  double moment_factor;  // the closed form's factor, written out here, not read from the code
};

// A plate with a hole (tests/data/plate_hole.geo): boundary edges in every direction.
TEST(EdgeLoads, FollowerLoadAtRestEqualsTheConsistentTraction) {
  const TriMesh mesh = read_gmsh(std::string(LSMA_TEST_DATA) + "/plate_hole_v41.msh");
  const double q = 2.5e5;  // [N/m] per unit length, thickness included
  for (const ModelCase c : {ModelCase{ElementModel::lsma, 1.0}, ModelCase{ElementModel::cst, 0.0},
                            ModelCase{ElementModel::opt, 1.5}}) {
    SCOPED_TRACE(to_string(c.model));
    const FeModel fe = test::fe_model(c.model);
    const Lattice lat = map_fe_to_springs(mesh, fe).lattice;
    const int n = mesh.n_nodes();
    std::vector<int> all(n);
    for (int a = 0; a < n; ++a) all[a] = a;

    // The follower load on every boundary edge, at zero displacement.
    const FollowerLoad load = follower_load_on(mesh, lat, all, q);
    const auto edges = boundary_edges(mesh);
    ASSERT_EQ(load.edges.size(), edges.size());
    std::vector<double> zero(n, 0.0), fx(n, 0.0), fy(n, 0.0), m(n, 0.0);
    add_follower_forces(load, lat.nodes, zero.data(), zero.data(), 1.0, fx.data(), fy.data(),
                        m.data());

    // The same load as fixed tractions q n / t, edge by edge (each edge its own normal), and
    // the closed form.
    BoundaryConditions bc(n);
    std::vector<double> cx(n, 0.0), cy(n, 0.0), cm(n, 0.0);
    for (const auto& [a, b] : edges) {
      const double ex = mesh.x[b] - mesh.x[a], ey = mesh.y[b] - mesh.y[a];
      const double L = std::hypot(ex, ey), nx = ey / L, ny = -ex / L;  // outward normal
      ASSERT_EQ(add_edge_traction(bc, mesh, lat, {a, b}, q * nx / fe.thickness,
                                  q * ny / fe.thickness, fe.thickness),
                1);
      for (int end : {a, b}) {
        cx[end] += 0.5 * q * L * nx;
        cy[end] += 0.5 * q * L * ny;
      }
      cm[b] += c.moment_factor * q * L * L / 12.0;
      cm[a] -= c.moment_factor * q * L * L / 12.0;
    }
    // Errors relative to one edge's largest end force and corner moment (the nodal sums of two
    // edges cancel at a smooth boundary, so they are no scale).
    double scale_f = 0, scale_m = 0, follower_vs_traction = 0, traction_vs_closed_form = 0;
    for (const auto& [a, b] : edges) {
      const double L = std::hypot(mesh.x[b] - mesh.x[a], mesh.y[b] - mesh.y[a]);
      scale_f = std::max(scale_f, 0.5 * q * L);
      scale_m = std::max(scale_m, q * L * L / 12.0);
    }
    for (int a = 0; a < n; ++a) {
      follower_vs_traction =
          std::max({follower_vs_traction, std::abs(fx[a] - bc.fx[a]) / scale_f,
                    std::abs(fy[a] - bc.fy[a]) / scale_f, std::abs(m[a] - bc.moment[a]) / scale_m});
      traction_vs_closed_form = std::max(
          {traction_vs_closed_form, std::abs(bc.fx[a] - cx[a]) / scale_f,
           std::abs(bc.fy[a] - cy[a]) / scale_f, std::abs(bc.moment[a] - cm[a]) / scale_m});
    }
    std::printf(
        "[ measured ] %s: %zu edges, follower vs traction %.2e, traction vs closed form %.2e\n",
        to_string(c.model).c_str(), edges.size(), follower_vs_traction, traction_vs_closed_form);
    EXPECT_LT(follower_vs_traction, 1e-12);
    EXPECT_LT(traction_vs_closed_form, 1e-12);
  }
}

}  // namespace
}  // namespace lsma

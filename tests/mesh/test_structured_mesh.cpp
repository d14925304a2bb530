#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "lsma/mesh/boundary_edges.hpp"
#include "lsma/mesh/node_sets.hpp"
#include "lsma/mesh/structured_mesh.hpp"

namespace lsma {
namespace {

double total_area(const TriMesh& m) {
  double a = 0;
  for (int e = 0; e < m.n_tris(); ++e) a += m.signed_area(e);
  return a;
}

TEST(RectangleMesh, CountsFollowTheDiagonalPattern) {
  for (auto d :
       {DiagonalPattern::one_way, DiagonalPattern::alternating, DiagonalPattern::crossed}) {
    RectangleSpec s;
    s.lx = 2.0;
    s.ly = 0.5;
    s.nx = 7;
    s.ny = 3;
    s.diagonal = d;
    const TriMesh m = rectangle_mesh(s);
    const int grid = 8 * 4, cells = 21;
    EXPECT_EQ(m.n_nodes(), d == DiagonalPattern::crossed ? grid + cells : grid);
    EXPECT_EQ(m.n_tris(), d == DiagonalPattern::crossed ? 4 * cells : 2 * cells);
    EXPECT_NEAR(total_area(m), 1.0, 1e-12);
    for (int e = 0; e < m.n_tris(); ++e) EXPECT_GT(m.signed_area(e), 0.0);
    // Boundary of a rectangle: 2 (nx + ny) edges.
    EXPECT_EQ(boundary_edges(m).size(), 2u * (7 + 3));
  }
}

TEST(RectangleMesh, SidesAreNamedGroups) {
  RectangleSpec s;
  s.x0 = -1.0;
  s.lx = 3.0;
  s.nx = 5;
  s.ny = 2;
  const TriMesh m = rectangle_mesh(s);
  ASSERT_EQ(m.node_groups.at("left").size(), 3u);
  ASSERT_EQ(m.node_groups.at("top").size(), 6u);
  for (int a : m.node_groups.at("right")) EXPECT_DOUBLE_EQ(m.x[a], 2.0);  // exact end coordinate
  for (int a : m.node_groups.at("bottom")) EXPECT_DOUBLE_EQ(m.y[a], 0.0);
}

TEST(NodeSets, BoxIsInclusiveAndNearestPicksTheClosestPoint) {
  RectangleSpec s;
  s.nx = 4;
  s.ny = 4;
  const TriMesh m = rectangle_mesh(s);
  EXPECT_EQ(nodes_in_box(m, 0.5, 0.0, 1.0, 1.0).size(), 15u);  // x in {0.5, 0.75, 1}
  const int a = nearest_node(m, 0.26, 0.74);
  EXPECT_DOUBLE_EQ(m.x[a], 0.25);
  EXPECT_DOUBLE_EQ(m.y[a], 0.75);
}

}  // namespace
}  // namespace lsma

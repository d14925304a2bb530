#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "lsma/core/error.hpp"
#include "lsma/mesh/mesh_check.hpp"

namespace lsma {
namespace {

TriMesh make_mesh(std::vector<std::array<double, 2>> xy, std::vector<std::array<int, 3>> tri) {
  TriMesh m;
  for (const auto& p : xy) {
    m.x.push_back(p[0]);
    m.y.push_back(p[1]);
  }
  m.tri = std::move(tri);
  m.source = "unit.msh";
  return m;
}

// Two counter-clockwise triangles forming the unit square.
TriMesh unit_square() {
  return make_mesh({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{0, 1, 2}, {0, 2, 3}});
}

// Passes when finalize_mesh throws InputError whose message starts with the source and
// contains `phrase`.
::testing::AssertionResult refused_with(TriMesh mesh, const std::string& phrase) {
  try {
    finalize_mesh(mesh);
  } catch (const InputError& e) {
    const std::string msg = e.what();
    if (msg.rfind(mesh.source + ": ", 0) != 0) {
      return ::testing::AssertionFailure() << "message does not start with the source: " << msg;
    }
    if (msg.find(phrase) == std::string::npos) {
      return ::testing::AssertionFailure() << "message lacks \"" << phrase << "\": " << msg;
    }
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "finalize_mesh accepted the mesh";
}

TEST(MeshCheck, ReorientsClockwiseTriangleToCounterClockwise) {
  TriMesh m = make_mesh({{0, 0}, {1, 0}, {0, 1}}, {{0, 2, 1}});
  ASSERT_LT(m.signed_area(0), 0.0);
  finalize_mesh(m);
  EXPECT_DOUBLE_EQ(m.signed_area(0), 0.5);
  auto corners = m.tri[0];
  std::sort(corners.begin(), corners.end());
  EXPECT_EQ(corners, (std::array<int, 3>{0, 1, 2}));
}

TEST(MeshCheck, LeavesCounterClockwiseTrianglesAsGiven) {
  TriMesh m = unit_square();
  finalize_mesh(m);
  EXPECT_EQ(m.tri, (std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}}));
}

TEST(MeshCheck, FillsOneUnnamedRegionWhenNoneGiven) {
  TriMesh m = unit_square();
  finalize_mesh(m);
  EXPECT_EQ(m.tri_region, (std::vector<int>{0, 0}));
  EXPECT_EQ(m.region_names, (std::vector<std::string>{""}));
}

TEST(MeshCheck, KeepsGivenRegions) {
  TriMesh m = unit_square();
  m.tri_region = {1, 0};
  m.region_names = {"a", "b"};
  finalize_mesh(m);
  EXPECT_EQ(m.tri_region, (std::vector<int>{1, 0}));
  EXPECT_EQ(m.region_names, (std::vector<std::string>{"a", "b"}));
}

TEST(MeshCheck, RefusesMeshWithoutTriangles) {
  EXPECT_TRUE(refused_with(make_mesh({{0, 0}, {1, 0}, {0, 1}}, {}), "no triangles"));
}

TEST(MeshCheck, RefusesCornerIdOutOfRange) {
  EXPECT_TRUE(refused_with(make_mesh({{0, 0}, {1, 0}, {0, 1}}, {{0, 1, 3}}),
                           "triangle 1 (1-based) has corner node id 3"));
}

TEST(MeshCheck, RefusesTriangleUsingANodeTwice) {
  EXPECT_TRUE(refused_with(make_mesh({{0, 0}, {1, 0}, {0, 1}}, {{0, 1, 2}, {0, 1, 1}}),
                           "triangle 2 (1-based) uses a node twice"));
}

TEST(MeshCheck, RefusesNonFiniteCoordinate) {
  EXPECT_TRUE(refused_with(make_mesh({{0, 0}, {1, 0}, {0, std::nan("")}}, {{0, 1, 2}}),
                           "node 3 at (0, nan) has a coordinate that is not a finite number"));
}

TEST(MeshCheck, RefusesZeroAreaTriangle) {
  // Node 3 lies on the segment 1-2: triangle 2 is a sliver of zero area.
  EXPECT_TRUE(
      refused_with(make_mesh({{0, 0}, {2, 0}, {1, 1}, {1, 0}}, {{0, 3, 2}, {3, 1, 2}, {0, 3, 1}}),
                   "triangle 3 has zero area"));
}

TEST(MeshCheck, RefusesDuplicateNodePositions) {
  // Two squares side by side whose shared corners are doubled (nodes 2/5 and 3/4 agree).
  TriMesh m = make_mesh({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {1, 0}, {2, 0}, {2, 1}, {1, 1}},
                        {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}});
  EXPECT_TRUE(refused_with(m, "nodes 2 and 5 (1-based) are both at (1, 0)"));
}

TEST(MeshCheck, RefusesNearlyCoincidentNodesWhereverTheyFallOnTheSearchGrid) {
  // The duplicate search bins nodes in cells of the tolerance; a pair closer than the
  // tolerance must be found however it straddles cell boundaries.
  const double tol = 1e-10 * std::hypot(2.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    const double s = 1.0 + k * 0.37 * tol;
    TriMesh m =
        make_mesh({{0, 0}, {s, 0.5}, {0, 1}, {s + 0.6 * tol, 0.5 - 0.6 * tol}, {2, 0}, {2, 1}},
                  {{0, 1, 2}, {3, 4, 5}});
    EXPECT_TRUE(refused_with(m, "nodes 2 and 4 (1-based) are both at")) << "k = " << k;
  }
}

TEST(MeshCheck, AcceptsLargeStructuredGrid) {
  // Columns share one x: the duplicate search must neither flag nor crawl through them.
  const int n = 300;
  TriMesh m;
  m.source = "grid";
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      m.x.push_back(i * 1.0 / n);
      m.y.push_back(j * 1.0 / n);
    }
  }
  const auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      m.tri.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.tri.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  EXPECT_NO_THROW(finalize_mesh(m));
}

TEST(MeshCheck, RefusesNodeNoTriangleUses) {
  EXPECT_TRUE(refused_with(make_mesh({{0, 0}, {1, 0}, {0, 1}, {5, 5}}, {{0, 1, 2}}),
                           "node 4 at (5, 5) belongs to no triangle"));
}

TEST(MeshCheck, RefusesEdgeSharedByThreeTriangles) {
  TriMesh m =
      make_mesh({{0, 0}, {1, 0}, {0.5, 1}, {0.5, -1}, {0.5, 2}}, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  EXPECT_TRUE(refused_with(m, "the edge between nodes 1 and 2 (1-based) is shared by 3"));
}

TEST(MeshCheck, RefusesFoldedMesh) {
  // Both triangles are counter-clockwise and lie above their shared edge 1-2.
  TriMesh m = make_mesh({{0, 0}, {1, 0}, {0, 1}, {0.3, 0.3}}, {{0, 1, 2}, {0, 1, 3}});
  EXPECT_TRUE(refused_with(m, "triangles 1 and 2 (1-based) overlap"));
}

TEST(MeshCheck, RefusesFoldMadeByReorientation) {
  // Given in opposite orders, yet after reorientation both lie on the same side.
  TriMesh m = make_mesh({{0, 0}, {1, 0}, {0, 1}, {0.3, 0.3}}, {{0, 1, 2}, {1, 0, 3}});
  EXPECT_TRUE(refused_with(m, "the mesh folds over"));
}

}  // namespace
}  // namespace lsma

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "lsma/core/error.hpp"
#include "lsma/mesh/gmsh_reader.hpp"

namespace lsma {
namespace {

const std::string data = LSMA_TEST_DATA;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes `text` to a file named after the running test and returns its path.
std::string write_temp(const std::string& text, const std::string& suffix = "") {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string path = ::testing::TempDir() + "lsma_" + info->name() + suffix + ".msh";
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// 1-based line of the first line of `text` that starts with `start`.
std::size_t line_of(const std::string& text, const std::string& start) {
  std::istringstream in(text);
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    if (line.rfind(start, 0) == 0) return n;
  }
  return 0;
}

// Passes when read_gmsh(path) throws InputError whose message starts with "path:line: "
// ("path: " for line 0) and contains `phrase`.
::testing::AssertionResult refused_with(const std::string& path, std::size_t line,
                                        const std::string& phrase) {
  try {
    read_gmsh(path);
  } catch (const InputError& e) {
    const std::string msg = e.what();
    const std::string head = path + (line > 0 ? ":" + std::to_string(line) : "") + ": ";
    if (msg.rfind(head, 0) != 0) {
      return ::testing::AssertionFailure()
             << "message does not start with \"" << head << "\": " << msg;
    }
    if (msg.find(phrase) == std::string::npos) {
      return ::testing::AssertionFailure() << "message lacks \"" << phrase << "\": " << msg;
    }
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "read_gmsh accepted " << path;
}

double total_area(const TriMesh& m) {
  double a = 0;
  for (int e = 0; e < m.n_tris(); ++e) a += m.signed_area(e);
  return a;
}

double region_area(const TriMesh& m, const std::string& name) {
  const auto r = std::find(m.region_names.begin(), m.region_names.end(), name);
  double a = 0;
  for (int e = 0; e < m.n_tris(); ++e) {
    if (m.tri_region[e] == r - m.region_names.begin()) a += m.signed_area(e);
  }
  return a;
}

bool has_node_at(const TriMesh& m, double x, double y) {
  for (int v = 0; v < m.n_nodes(); ++v) {
    if (std::abs(m.x[v] - x) < 1e-12 && std::abs(m.y[v] - y) < 1e-12) return true;
  }
  return false;
}

// A two-triangle unit square in MSH 2.2 with a physical surface 1 "sq" and curve 2 "bottom".
const std::string square22 =
    "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
    "$PhysicalNames\n2\n1 2 \"bottom\"\n2 1 \"sq\"\n$EndPhysicalNames\n"
    "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n$EndNodes\n"
    "$Elements\n3\n"
    "1 1 2 2 1 1 2\n"
    "2 2 2 1 1 1 2 3\n"
    "3 2 2 1 1 1 3 4\n"
    "$EndElements\n";

// ---- meshes Gmsh wrote ----------------------------------------------------------------

TEST(GmshReader, ReadsMsh41PhysicalSurfacesAsRegions) {
  const TriMesh m = read_gmsh(data + "/two_material_v41.msh");
  EXPECT_EQ(m.region_names, (std::vector<std::string>{"concrete", "steel"}));
  EXPECT_NEAR(region_area(m, "concrete"), 0.5, 1e-12);
  EXPECT_NEAR(region_area(m, "steel"), 0.5, 1e-12);
}

TEST(GmshReader, PutsEachMaterialsTrianglesOnItsSideOfTheInterface) {
  const TriMesh m = read_gmsh(data + "/two_material_v41.msh");
  for (int e = 0; e < m.n_tris(); ++e) {
    const auto& t = m.tri[e];
    const double cx = (m.x[t[0]] + m.x[t[1]] + m.x[t[2]]) / 3;
    EXPECT_EQ(m.region_names[m.tri_region[e]], cx < 0.5 ? "concrete" : "steel") << e;
  }
}

TEST(GmshReader, ReadsPhysicalSurfacesAsNodeGroupsSharingInterfaceNodes) {
  const TriMesh m = read_gmsh(data + "/two_material_v41.msh");
  const auto& concrete = m.node_groups.at("concrete");
  const auto& steel = m.node_groups.at("steel");
  std::vector<int> shared;
  std::set_intersection(concrete.begin(), concrete.end(), steel.begin(), steel.end(),
                        std::back_inserter(shared));
  EXPECT_FALSE(shared.empty());
  for (const int v : shared) EXPECT_NEAR(m.x[v], 0.5, 1e-12);
  EXPECT_EQ(concrete.size() + steel.size() - shared.size(), static_cast<std::size_t>(m.n_nodes()));
}

TEST(GmshReader, ReadsPhysicalCurveAsSortedNodeGroup) {
  const TriMesh m = read_gmsh(data + "/two_material_v41.msh");
  const auto& bottom = m.node_groups.at("bottom");
  EXPECT_TRUE(std::is_sorted(bottom.begin(), bottom.end()));
  EXPECT_EQ(std::adjacent_find(bottom.begin(), bottom.end()), bottom.end());
  int on_bottom = 0;
  for (int v = 0; v < m.n_nodes(); ++v) on_bottom += std::abs(m.y[v]) < 1e-12;
  EXPECT_EQ(static_cast<int>(bottom.size()), on_bottom);
  for (const int v : bottom) EXPECT_NEAR(m.y[v], 0.0, 1e-12);
}

TEST(GmshReader, ReadsMsh22PhysicalSurfaceAsRegion) {
  const TriMesh m = read_gmsh(data + "/plate_hole_v22.msh");
  EXPECT_EQ(m.region_names, (std::vector<std::string>{"plate"}));
  EXPECT_TRUE(std::all_of(m.tri_region.begin(), m.tri_region.end(), [](int r) { return r == 0; }));
}

TEST(GmshReader, ReadsMsh22PhysicalCurvesAsNodeGroups) {
  const TriMesh m = read_gmsh(data + "/plate_hole_v22.msh");
  ASSERT_FALSE(m.node_groups.at("left").empty());
  ASSERT_FALSE(m.node_groups.at("right").empty());
  for (const int v : m.node_groups.at("left")) EXPECT_NEAR(m.x[v], 0.0, 1e-12);
  for (const int v : m.node_groups.at("right")) EXPECT_NEAR(m.x[v], 2.0, 1e-12);
}

TEST(GmshReader, Msh41AndMsh22OfOneGeometryAgree) {
  const TriMesh a = read_gmsh(data + "/plate_hole_v41.msh");
  const TriMesh b = read_gmsh(data + "/plate_hole_v22.msh");
  EXPECT_EQ(a.n_nodes(), b.n_nodes());
  EXPECT_EQ(a.n_tris(), b.n_tris());
  EXPECT_NEAR(total_area(a), total_area(b), 1e-12);
  EXPECT_EQ(a.node_groups, b.node_groups);
}

TEST(GmshReader, PlateWithHoleHasGeometricAreaUpToPolygonalHole) {
  // The hole is the polygon through the m mesh nodes on the circle. Evenly spaced (constant
  // mesh size), it is the regular m-gon, short of the disc by pi r^2 (1 - sin(t)/t) with
  // t = 2 pi / m, which is at most pi r^2 t^2 / 6: the tolerance on 2 - pi r^2.
  const double r = 0.25, pi = std::numbers::pi;
  for (const char* file : {"/plate_hole_v41.msh", "/plate_hole_v22.msh"}) {
    const TriMesh m = read_gmsh(data + file);
    int on_circle = 0;
    for (int v = 0; v < m.n_nodes(); ++v) {
      on_circle += std::abs(std::hypot(m.x[v] - 1.0, m.y[v] - 0.5) - r) < 1e-9;
    }
    ASSERT_GE(on_circle, 8) << file;
    const double t = 2 * pi / on_circle;
    EXPECT_NEAR(total_area(m), 2.0 - pi * r * r, pi * r * r * t * t / 6) << file;
    EXPECT_NEAR(total_area(m), 2.0 - pi * r * r * std::sin(t) / t, 1e-9) << file;
  }
}

TEST(GmshReader, ReturnsCounterClockwiseTriangles) {
  const TriMesh m = read_gmsh(data + "/plate_hole_v41.msh");
  for (int e = 0; e < m.n_tris(); ++e) EXPECT_GT(m.signed_area(e), 0.0) << e;
}

TEST(GmshReader, RecordsPathAsSource) {
  const std::string path = data + "/plate_hole_v41.msh";
  EXPECT_EQ(read_gmsh(path).source, path);
}

TEST(GmshReader, DropsCircleCentreNodeOfMsh41SaveAllOutput) {
  // With Mesh.SaveAll Gmsh writes the circle centre as a node with a point element on it.
  const std::string path = data + "/plate_hole_saveall_v41.msh";
  ASSERT_NE(slurp(path).find("\n1 0.5 0\n"), std::string::npos);
  const TriMesh m = read_gmsh(path);
  EXPECT_EQ(m.n_nodes(), read_gmsh(data + "/plate_hole_v41.msh").n_nodes());
  EXPECT_FALSE(has_node_at(m, 1.0, 0.5));
}

TEST(GmshReader, DropsCircleCentreNodeOfMsh22SaveAllOutput) {
  const std::string path = data + "/plate_hole_saveall_v22.msh";
  ASSERT_NE(slurp(path).find(" 1 0.5 0\n"), std::string::npos);
  const TriMesh m = read_gmsh(path);
  EXPECT_EQ(m.n_nodes(), read_gmsh(data + "/plate_hole_v22.msh").n_nodes());
  EXPECT_FALSE(has_node_at(m, 1.0, 0.5));
}

TEST(GmshReader, LeavesOutGroupsWithoutElements) {
  // MSH 2.2 with Mesh.SaveAll lists the physical names but writes every element with
  // physical tag 0: nothing is in a group, so all is one unnamed region.
  const TriMesh m = read_gmsh(data + "/plate_hole_saveall_v22.msh");
  EXPECT_EQ(m.region_names, (std::vector<std::string>{""}));
  EXPECT_TRUE(m.node_groups.empty());
}

// ---- small hand-written meshes --------------------------------------------------------

TEST(GmshReader, RefusesNodeNoElementUses) {
  std::string text = square22;
  text.replace(text.find("$Nodes\n4\n"), 9, "$Nodes\n5\n9 0.5 0.5 0\n");
  const std::string path = write_temp(text);
  try {
    read_gmsh(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path + ":"), std::string::npos) << msg;
    EXPECT_NE(msg.find("node 9 is used by no element"), std::string::npos) << msg;
  }
}

TEST(GmshReader, NumbersNodesInFileOrder) {
  std::string text = square22;
  text.replace(text.find("1 0 0 0\n"), 8, "");
  text.replace(text.find("4 0 1 0\n"), 8, "4 0 1 0\n1 0 0 0\n");
  const TriMesh m = read_gmsh(write_temp(text));
  EXPECT_EQ(m.x, (std::vector<double>{1, 1, 0, 0}));
  EXPECT_EQ(m.y, (std::vector<double>{0, 1, 1, 0}));
}

TEST(GmshReader, ReadsNonContiguousNodeTags) {
  std::string text = square22;
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"\n1 0 0 0", "\n10 0 0 0"},
           {"\n2 1 0 0", "\n25 1 0 0"},
           {"\n3 1 1 0", "\n7 1 1 0"},
           {"\n4 0 1 0", "\n400 0 1 0"},
           {"1 1 2 2 1 1 2", "1 1 2 2 1 10 25"},
           {"2 2 2 1 1 1 2 3", "2 2 2 1 1 10 25 7"},
           {"3 2 2 1 1 1 3 4", "3 2 2 1 1 10 7 400"}}) {
    text.replace(text.find(from), from.size(), to);
  }
  const TriMesh m = read_gmsh(write_temp(text));
  EXPECT_EQ(m.n_nodes(), 4);
  EXPECT_NEAR(total_area(m), 1.0, 1e-15);
  EXPECT_EQ(m.node_groups.at("bottom"), (std::vector<int>{0, 1}));
}

TEST(GmshReader, NamesUnnamedPhysicalGroupsByTag) {
  std::string text = square22;
  const auto a = text.find("$PhysicalNames"), b = text.find("$Nodes");
  text.erase(a, b - a);
  const TriMesh m = read_gmsh(write_temp(text));
  EXPECT_EQ(m.region_names, (std::vector<std::string>{"1"}));
  EXPECT_EQ(m.node_groups.at("2"), (std::vector<int>{0, 1}));
  EXPECT_EQ(m.node_groups.at("1"), (std::vector<int>{0, 1, 2, 3}));
}

TEST(GmshReader, PutsTrianglesInNoPhysicalSurfaceIntoUnnamedRegionLast) {
  std::string text = square22;
  text.replace(text.find("3 2 2 1 1 1 3 4"), 15, "3 2 2 0 1 1 3 4");
  const TriMesh m = read_gmsh(write_temp(text));
  EXPECT_EQ(m.region_names, (std::vector<std::string>{"sq", ""}));
  EXPECT_EQ(m.tri_region, (std::vector<int>{0, 1}));
}

TEST(GmshReader, ReadsWindowsLineEndings) {
  std::string text;
  for (const char c : slurp(data + "/plate_hole_v41.msh")) {
    if (c == '\n') text += '\r';
    text += c;
  }
  const TriMesh m = read_gmsh(write_temp(text));
  EXPECT_EQ(m.n_tris(), read_gmsh(data + "/plate_hole_v41.msh").n_tris());
}

TEST(GmshReader, ReadsMsh41ParametricNodeBlocks) {
  // Parametric blocks (Mesh.SaveParametric) carry u (v) after x y z on coordinate lines.
  const std::string text =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
      "$Entities\n0 1 1 0\n"
      "1 0 0 0 1 0 0 0 0\n"
      "1 0 0 0 1 1 0 0 0\n$EndEntities\n"
      "$Nodes\n2 3 1 3\n"
      "1 1 1 2\n1\n2\n0 0 0 0\n1 0 0 1\n"
      "2 1 0 1\n3\n0 1 0\n$EndNodes\n"
      "$Elements\n1 1 1 1\n2 1 2 1\n1 1 2 3\n$EndElements\n";
  const TriMesh m = read_gmsh(write_temp(text));
  EXPECT_EQ(m.n_nodes(), 3);
  EXPECT_NEAR(total_area(m), 0.5, 1e-15);
}

TEST(GmshReader, SkipsSectionsItDoesNotUse) {
  std::string text = square22;
  text.insert(text.find("$Nodes"), "$Comments\n$Nodes inside a comment\n$EndComments\n");
  EXPECT_EQ(read_gmsh(write_temp(text)).n_tris(), 2);
}

// ---- refusals -------------------------------------------------------------------------

TEST(GmshReader, RefusesMissingFile) {
  const std::string path = data + "/no_such_mesh.msh";
  EXPECT_TRUE(refused_with(path, 0, "cannot open mesh file"));
}

TEST(GmshReader, RefusesFileThatIsNotAGmshMesh) {
  EXPECT_TRUE(refused_with(write_temp("hello\n"), 1, "not a Gmsh mesh file"));
}

TEST(GmshReader, RefusesBinaryFormat) {
  const std::string text =
      "$MeshFormat\n4.1 1 8\n" + std::string("\x01\0\0\0", 4) + "\n$EndMeshFormat\n";
  EXPECT_TRUE(refused_with(write_temp(text), 2, "binary MSH files are not supported"));
}

TEST(GmshReader, RefusesMshVersion3) {
  const std::string text = "$MeshFormat\n3.0 0 8\n$EndMeshFormat\n";
  EXPECT_TRUE(refused_with(write_temp(text), 2, "MSH format version 3.0 is not supported"));
}

TEST(GmshReader, RefusesQuadrangleElements) {
  const std::string path = data + "/bad/quads_v41.msh";
  const std::size_t line = line_of(slurp(path), "2 1 3 ");  // block: surface 1, type 3
  ASSERT_GT(line, 0u);
  EXPECT_TRUE(refused_with(path, line, "element type 3 (4-node quadrangle) is not supported"));
  EXPECT_TRUE(refused_with(path, line, "Mesh.ElementOrder=1 and no recombination"));
}

TEST(GmshReader, RefusesSixNodeTriangles) {
  const std::string path = data + "/bad/second_order_v22.msh";
  const std::size_t line = line_of(slurp(path), "$Elements") + 2;  // first: type 9
  EXPECT_TRUE(refused_with(path, line, "element type 9 (6-node second-order triangle)"));
}

TEST(GmshReader, RefusesUndefinedNodeTag) {
  std::string text = square22;
  text.replace(text.find("3 2 2 1 1 1 3 4"), 15, "3 2 2 1 1 1 3 9");
  EXPECT_TRUE(refused_with(write_temp(text), line_of(text, "3 2 2 1 1 1 3 9"),
                           "node tag 9, not in $Nodes"));
}

TEST(GmshReader, RefusesNodeTagDefinedTwice) {
  std::string text = square22;
  text.replace(text.find("$Nodes\n4\n"), 9, "$Nodes\n5\n9 5 5 0\n");
  text.replace(text.find("\n4 0 1 0"), 8, "\n9 0 1 0");
  EXPECT_TRUE(refused_with(write_temp(text), line_of(text, "9 0 1 0"),
                           "node tag 9 is defined twice (first at line " +
                               std::to_string(line_of(text, "9 5 5 0")) + ")"));
}

TEST(GmshReader, RefusesZeroAreaTriangle) {
  std::string text = square22;
  text.replace(text.find("\n4 0 1 0"), 8, "\n4 2 0 0");  // node 4 on the line through 1, 2
  text.replace(text.find("3 2 2 1 1 1 3 4"), 15, "3 2 2 1 1 1 2 4");
  EXPECT_TRUE(refused_with(write_temp(text), 0, "triangle 2 has zero area"));
}

TEST(GmshReader, RefusesDuplicateNodeCoordinates) {
  std::string text = square22;
  text.replace(text.find("$Nodes\n4\n"), 9, "$Nodes\n5\n");
  text.replace(text.find("$EndNodes"), 9, "5 1 1 0\n$EndNodes");
  text.replace(text.find("3 2 2 1 1 1 3 4"), 15, "3 2 2 1 1 1 5 4");
  EXPECT_TRUE(refused_with(write_temp(text), 0, "nodes 3 and 5 (1-based) are both at (1, 1)"));
}

TEST(GmshReader, RefusesPhysicalPointThatNoTriangleUses) {
  // centre_group.geo makes the circle centre a physical point: not a lattice point.
  const std::string path = data + "/bad/centre_group_v41.msh";
  const std::string text = slurp(path);
  const std::size_t line = line_of(text, "$Elements") + 3;  // first block: point 5
  EXPECT_TRUE(refused_with(path, line, "node 5 of physical group \"centre\" is on no triangle"));
}

TEST(GmshReader, RefusesTruncatedFile) {
  const std::string full = slurp(data + "/plate_hole_v41.msh");
  const std::string text = full.substr(0, full.rfind('\n', full.find("$EndNodes") / 2) + 1);
  const auto lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  EXPECT_TRUE(refused_with(write_temp(text), lines, "file ends inside $Nodes (truncated file?"));
}

TEST(GmshReader, RefusesFileWithoutElements) {
  const std::string text = square22.substr(0, square22.find("$Elements"));
  EXPECT_TRUE(refused_with(write_temp(text), line_of(text, "$EndNodes"), "no $Elements section"));
}

TEST(GmshReader, RefusesMissingEndNodes) {
  std::string text = square22;
  text.erase(text.find("$EndNodes\n"), 10);
  EXPECT_TRUE(refused_with(write_temp(text), line_of(text, "$Elements"),
                           "expected $EndNodes, found '$Elements'"));
}

TEST(GmshReader, RefusesTriangleInTwoPhysicalSurfacesMsh41) {
  const std::string path = data + "/bad/two_surfaces_v41.msh";
  const std::string text = slurp(path);
  EXPECT_TRUE(refused_with(path, line_of(text, "$Elements") + 3,
                           "triangle is in two physical surfaces (\"a\" and \"b\")"));
}

TEST(GmshReader, RefusesTriangleInTwoPhysicalSurfacesMsh22) {
  // MSH 2.2 writes such a triangle twice, once per physical surface.
  const std::string path = data + "/bad/two_surfaces_v22.msh";
  const std::string text = slurp(path);
  EXPECT_TRUE(refused_with(path, line_of(text, "$Elements") + 3,
                           "triangle is in two physical surfaces (\"a\" and \"b\") (first at "
                           "line " +
                               std::to_string(line_of(text, "$Elements") + 2) + ")"));
}

TEST(GmshReader, RefusesTriangleGivenTwice) {
  std::string text = square22;
  text.replace(text.find("$Elements\n3\n"), 12, "$Elements\n4\n4 2 2 1 1 3 1 2\n");
  EXPECT_TRUE(refused_with(write_temp(text), line_of(text, "2 2 2 1 1 1 2 3"),
                           "the same triangle is given twice (first at line " +
                               std::to_string(line_of(text, "4 2 2 1 1 3 1 2")) + ")"));
}

TEST(GmshReader, RefusesMeshOutsideAPlaneZConst) {
  std::string text = square22;
  text.replace(text.find("\n3 1 1 0"), 8, "\n3 1 1 0.5");
  EXPECT_TRUE(refused_with(write_temp(text), line_of(text, "3 1 1 0.5"), "not flat"));
}

TEST(GmshReader, RefusesTwoPhysicalGroupsWithOneName) {
  // Unnamed physical curve 1 and physical surface 1 would both be node group "1".
  std::string text = square22;
  const auto a = text.find("$PhysicalNames"), b = text.find("$Nodes");
  text.erase(a, b - a);
  text.replace(text.find("1 1 2 2 1 1 2"), 13, "1 1 2 1 1 1 2");
  EXPECT_TRUE(refused_with(write_temp(text), 0, "both give node group \"1\""));
}

TEST(GmshReader, RefusesMeshWithoutTrianglesAndHintsAtPhysicalSurface) {
  std::string text = square22;
  text.replace(text.find("$Elements\n3\n"), 12, "$Elements\n1\n");
  text.erase(text.find("2 2 2 1 1 1 2 3\n"), 32);
  const std::string path = write_temp(text);
  EXPECT_TRUE(refused_with(path, 0, "no 3-node triangles"));
  EXPECT_TRUE(refused_with(path, 0, "add a Physical Surface, or set Mesh.SaveAll=1"));
}

}  // namespace
}  // namespace lsma

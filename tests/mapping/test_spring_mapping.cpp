#include <gtest/gtest.h>

#include <cmath>

#include "../support/scenes.hpp"
#include "lsma/mapping/audit.hpp"
#include "lsma/mapping/spring_mapping.hpp"
#include "lsma/mesh/gmsh_reader.hpp"
#include "mapping_test_util.hpp"

namespace lsma {
namespace {

using test::fe_model;

const ElementModel models[] = {ElementModel::lsma, ElementModel::cst, ElementModel::opt};

TEST(SpringMapping, OneSpringPerMeshEdge) {
  const Problem p =
      test::plate({.thickness = 0.02, .material = test::concrete(), .nx = 6, .ny = 3});
  // Euler: horizontal nx(ny+1) + vertical ny(nx+1) + one diagonal per cell.
  EXPECT_EQ(p.lattice.n_springs(), 6 * 4 + 3 * 7 + 18);
  EXPECT_EQ(p.lattice.adjacency.offset.back(), 2 * p.lattice.n_springs());
}

// Eq. 19 holds for Allman and the CST, whose uniform-phi mode is free; OPT's is not.
TEST(SpringMapping, BlockRowsSumToZeroExceptForOpt) {
  const TriMesh m = test::distorted_two_material_mesh(3);
  for (auto model : {ElementModel::lsma, ElementModel::cst})
    EXPECT_LT(map_fe_to_springs(m, fe_model(model)).max_block_row_sum, 1e-12);
  EXPECT_GT(map_fe_to_springs(m, fe_model(ElementModel::opt)).max_block_row_sum, 1e-2);
}

// What K's rigid-motion null space gives every element: K_aa = sum_b S_ab (I - r_ab e_phi^T).
TEST(SpringMapping, DiagonalBlocksFollowTheRigidMotionIdentityForEveryModel) {
  const TriMesh m = test::distorted_two_material_mesh(3);
  for (auto model : models)
    EXPECT_LT(map_fe_to_springs(m, fe_model(model)).max_diagonal_identity, 1e-12);
}

TEST(SpringMapping, SpringForcesEqualFeStiffnessTimesDeltaOnStructuredMeshes) {
  for (auto d :
       {DiagonalPattern::one_way, DiagonalPattern::alternating, DiagonalPattern::crossed}) {
    for (auto model : models) {
      const Problem p = test::plate({.model = model,
                                     .plane = PlaneState::strain,
                                     .thickness = 0.02,
                                     .material = test::concrete(),
                                     .lx = 1.0,
                                     .ly = 0.1,
                                     .nx = 20,
                                     .ny = 3,
                                     .diagonal = d});
      EXPECT_LT(lattice_force_residual(p.mesh, p.fe, p.lattice, 7), 1e-12)
          << to_string(d) << " " << to_string(model);
    }
  }
}

TEST(SpringMapping, SpringForcesEqualFeStiffnessTimesDeltaOnTwoMaterialDistortedMesh) {
  const TriMesh m = test::distorted_two_material_mesh(11);
  for (auto model : models) {
    const FeModel fe = fe_model(model);
    const auto r = map_fe_to_springs(m, fe);
    int interface = 0;
    for (auto f : r.lattice.springs.on_interface) interface += f;
    EXPECT_GT(interface, 0);
    for (unsigned seed : {1u, 2u, 3u})
      EXPECT_LT(lattice_force_residual(m, fe, r.lattice, seed), 1e-12);
  }
}

TEST(SpringMapping, LumpedMassesSumToTheBodyMass) {
  const TriMesh m = test::distorted_two_material_mesh(5);
  const FeModel fe = fe_model(ElementModel::lsma);
  const auto r = map_fe_to_springs(m, fe);
  double expected = 0, total = 0;
  for (int e = 0; e < m.n_tris(); ++e)
    expected += fe.region_material[m.tri_region[e]].density * fe.thickness * m.signed_area(e);
  for (double x : r.lattice.nodes.mass) total += x;
  EXPECT_NEAR(total, expected, 1e-12 * expected);
}

// k_n, k_s, k_r are read in each spring's own frame: turning the whole mesh must not change
// them (while the global-frame blocks do change).
TEST(SpringMapping, FrameStiffnessesAreInvariantUnderRotatingTheMesh) {
  const TriMesh m = test::distorted_two_material_mesh(8);
  TriMesh turned = m;
  const double a = 0.6435;
  for (int n = 0; n < m.n_nodes(); ++n) {
    turned.x[n] = std::cos(a) * m.x[n] - std::sin(a) * m.y[n];
    turned.y[n] = std::sin(a) * m.x[n] + std::cos(a) * m.y[n];
  }
  for (auto model : models) {
    const auto r0 = map_fe_to_springs(m, fe_model(model));
    const auto r1 = map_fe_to_springs(turned, fe_model(model));
    for (int s = 0; s < r0.lattice.n_springs(); ++s) {
      const auto k0 = spring_frame_stiffness(r0.lattice, s),
                 k1 = spring_frame_stiffness(r1.lattice, s);
      const double scale = std::abs(k0.k_n) + std::abs(k0.k_s);
      EXPECT_NEAR(k0.k_n, k1.k_n, 1e-9 * scale);
      EXPECT_NEAR(k0.k_s, k1.k_s, 1e-9 * scale);
      EXPECT_NEAR(k0.k_r, k1.k_r, 1e-9 * (std::abs(k0.k_r) + 1e-30));
    }
  }
}

TEST(SpringMapping, CstSpringsCarryNoAngleStiffness) {
  const TriMesh m = test::distorted_two_material_mesh(2);
  const auto r = map_fe_to_springs(m, fe_model(ElementModel::cst));
  for (int s = 0; s < r.lattice.n_springs(); ++s)
    EXPECT_EQ(spring_frame_stiffness(r.lattice, s).k_r, 0.0);
}

}  // namespace
}  // namespace lsma

namespace lsma {
namespace {

TEST(SpringMapping, SpringForcesEqualFeStiffnessTimesDeltaOnUnstructuredGmshMeshes) {
  const TriMesh hole = read_gmsh(LSMA_TEST_DATA "/plate_hole_v41.msh");
  const TriMesh two = read_gmsh(LSMA_TEST_DATA "/two_material_v41.msh");
  ASSERT_EQ(two.region_names.size(), 2u);
  for (auto model : models)
    for (const TriMesh* m : {&hole, &two}) {
      FeModel fe = test::fe_model(model, PlaneState::strain);
      fe.region_material.resize(m->region_names.size());
      const auto r = map_fe_to_springs(*m, fe);
      EXPECT_LT(r.max_diagonal_identity, 1e-12);
      EXPECT_LT(lattice_force_residual(*m, fe, r.lattice, 5), 1e-12)
          << m->source << " " << to_string(model);
    }
}

}  // namespace
}  // namespace lsma

#include "lsma/core/error.hpp"
#include "lsma/io/deck.hpp"
#include "lsma/run/problem.hpp"
#include "lsma/run/static_run.hpp"

namespace lsma {
namespace {

// element = "born" in a deck: the cst springs' normal and shear stiffness on global
// differences. It is not the FE model (the audit residual is not round-off) and it keeps
// k_n and k_s of the cst springs -- some of which are negative, so its stiffness can be
// indefinite: the static solve says so rather than returning a meaningless answer.
TEST(BornModel, DeckOptionGivesNormalAndShearSpringsThatAreNotTheFeModel) {
  const std::string deck =
      "[model]\nelement = \"born\"\nplane = \"strain\"\n[[material]]\nE = 1e9\nnu = 0.25\n"
      "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [6, 3]\n"
      "[[support]]\nset = \"left\"\nfix = [\"u\", \"v\"]\n[[load]]\nset = \"right\"\nfx = 1e3\n"
      "[[probe]]\nname = \"ux\"\nset = \"right\"\nquantity = \"u\"\n";
  Problem born = build_problem(parse_deck(deck, "born.toml"));
  Deck as_cst = parse_deck(deck, "born.toml");
  as_cst.model = ElementModel::cst;
  const Problem cst = build_problem(as_cst);
  EXPECT_GT(lattice_force_residual(born.mesh, born.fe, born.lattice, 1), 1e-3);
  for (int s = 0; s < born.lattice.n_springs(); ++s) {
    const auto kb = spring_frame_stiffness(born.lattice, s),
               kc = spring_frame_stiffness(cst.lattice, s);
    EXPECT_NEAR(kb.k_n, kc.k_n, 1e-9 * std::abs(kc.k_n));
    EXPECT_NEAR(kb.k_s, kc.k_s, 1e-9 * (std::abs(kc.k_n) + std::abs(kc.k_s)));
  }
  bool negative_shear = false;
  for (int s = 0; s < cst.lattice.n_springs(); ++s)
    negative_shear |= spring_frame_stiffness(cst.lattice, s).k_s < 0;
  ASSERT_TRUE(negative_shear);
  try {
    run_static(born);
    FAIL() << "expected a SolveError";
  } catch (const SolveError& e) {
    EXPECT_NE(std::string(e.what()).find("not positive definite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lsma

namespace lsma {
namespace {

void expect_same_lattice(const Lattice& a, const Lattice& b) {
  EXPECT_EQ(a.nodes.x0, b.nodes.x0);
  EXPECT_EQ(a.nodes.y0, b.nodes.y0);
  EXPECT_EQ(a.nodes.u, b.nodes.u);
  EXPECT_EQ(a.nodes.v, b.nodes.v);
  EXPECT_EQ(a.nodes.phi, b.nodes.phi);
  EXPECT_EQ(a.nodes.mass, b.nodes.mass);
  EXPECT_EQ(a.nodes.inertia, b.nodes.inertia);
  EXPECT_EQ(a.nodes.fixed, b.nodes.fixed);
  EXPECT_EQ(a.springs.i, b.springs.i);
  EXPECT_EQ(a.springs.j, b.springs.j);
  EXPECT_EQ(a.springs.block, b.springs.block);
  EXPECT_EQ(a.springs.length0, b.springs.length0);
  EXPECT_EQ(a.springs.region, b.springs.region);
  EXPECT_EQ(a.springs.on_interface, b.springs.on_interface);
  EXPECT_EQ(a.springs.state, b.springs.state);
  EXPECT_EQ(a.adjacency.offset, b.adjacency.offset);
  EXPECT_EQ(a.adjacency.slot, b.adjacency.slot);
  EXPECT_EQ(a.adjacency.first_as_i, b.adjacency.first_as_i);
  EXPECT_EQ(a.adjacency.max_span, b.adjacency.max_span);
  EXPECT_EQ(a.dofs_per_node, b.dofs_per_node);
  EXPECT_EQ(a.node_frame_forces, b.node_frame_forces);
  EXPECT_EQ(a.edge_moment_factor, b.edge_moment_factor);
  EXPECT_EQ(a.springs_from_triangles, b.springs_from_triangles);
  EXPECT_TRUE(a.elements.empty() && b.elements.empty());
}

// The tests' plates are decks (tests/support/scenes.hpp): written with %.17g, read by
// parse_deck and built by build_problem, they are the plates of the same numbers built by
// hand (rectangle_mesh, map_fe_to_springs), bit for bit -- decimals that no double holds
// exactly (0.1, 0.06), numbers that six digits would round (0.1 / 3, 36e9 / 7) and origins
// off zero included.
TEST(Scenes, DeckPlatesAreTheHandBuiltPlatesBitForBit) {
  const test::PlateSpec plates[] = {{.model = ElementModel::lsma,
                                     .plane = PlaneState::strain,
                                     .thickness = 1.0,
                                     .material = {"rock", 50e9, 0.25, 2600, 0},
                                     .x0 = -0.5,
                                     .y0 = -0.25,
                                     .lx = 1.0,
                                     .ly = 0.5,
                                     .nx = 20,
                                     .ny = 10},
                                    {.model = ElementModel::cst,
                                     .thickness = 0.01,
                                     .material = test::steel(),
                                     .lx = 0.3,
                                     .ly = 0.06,
                                     .nx = 5,
                                     .ny = 2,
                                     .diagonal = DiagonalPattern::one_way},
                                    {.model = ElementModel::opt,
                                     .plane = PlaneState::strain,
                                     .thickness = 0.02,
                                     .material = {"c", 36e9 / 7, 0.18, 2400, 1.16e-4},
                                     .x0 = 0.1,
                                     .y0 = 0.7,
                                     .lx = 0.1,
                                     .ly = 0.02,
                                     .nx = 10,
                                     .ny = 2,
                                     .diagonal = DiagonalPattern::crossed},
                                    {.model = ElementModel::born,
                                     .thickness = 0.01,
                                     .material = test::steel(),
                                     .lx = 0.02,
                                     .ly = 0.01,
                                     .nx = 4,
                                     .ny = 2}};
  for (const auto& s : plates) {
    SCOPED_TRACE(test::plate_deck(s));
    const Problem p = test::plate(s);
    const TriMesh m = rectangle_mesh({s.x0, s.y0, s.lx, s.ly, s.nx, s.ny, s.diagonal});
    FeModel fe;
    fe.model = s.model;
    fe.plane = s.plane;
    fe.thickness = s.thickness;
    fe.region_material = {Material{s.material.name, s.material.E, s.material.nu, s.material.density,
                                   s.material.critical_strain}};
    EXPECT_EQ(p.mesh.x, m.x);
    EXPECT_EQ(p.mesh.y, m.y);
    EXPECT_EQ(p.mesh.tri, m.tri);
    EXPECT_EQ(p.mesh.node_groups, m.node_groups);
    EXPECT_EQ(p.fe.thickness, fe.thickness);
    ASSERT_EQ(p.fe.region_material.size(), 1u);
    EXPECT_EQ(p.fe.region_material[0].E, s.material.E);
    EXPECT_EQ(p.fe.region_material[0].nu, s.material.nu);
    EXPECT_EQ(p.fe.region_material[0].density, s.material.density);
    EXPECT_EQ(p.fe.region_material[0].critical_strain, s.material.critical_strain);
    expect_same_lattice(p.lattice, map_fe_to_springs(m, fe).lattice);
  }
}

}  // namespace
}  // namespace lsma

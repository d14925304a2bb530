#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "../mapping/mapping_test_util.hpp"
#include "../support/scenes.hpp"
#include "lsma/core/exact_sum.hpp"
#include "lsma/forces/linear_kernel.hpp"
#include "lsma/forces/node_frame_forces.hpp"
#include "lsma/mapping/born_model.hpp"
#include "lsma/mapping/element_blocks.hpp"
#include "lsma/mapping/spring_mapping.hpp"
#include "lsma/mesh/gmsh_reader.hpp"

namespace lsma {
namespace {

struct Forces {
  std::vector<double> u, v, phi;
  explicit Forces(int n) : u(n), v(n), phi(n) {}
};

template <class Kernel>
Forces forces(Kernel& k, const Lattice& lat, const std::vector<double>& u,
              const std::vector<double>& v, const std::vector<double>& phi) {
  Forces f(lat.n_nodes());
  k.compute(lat, u.data(), v.data(), phi.data(), f.u.data(), f.v.data(), f.phi.data());
  return f;
}

// Three meshes, each mapped below with the FE model of fe_for: a crossed rectangle (the mesh
// of a deck), an unstructured Gmsh mesh, and a distorted two-material one.
std::vector<TriMesh> meshes() {
  std::vector<TriMesh> m;
  m.push_back(test::plate({.material = test::concrete(),
                           .lx = 1.0,
                           .ly = 0.2,
                           .nx = 10,
                           .ny = 3,
                           .diagonal = DiagonalPattern::crossed})
                  .mesh);
  m.push_back(read_gmsh(LSMA_TEST_DATA "/plate_hole_v41.msh"));
  m.push_back(test::distorted_two_material_mesh(9));
  return m;
}

FeModel fe_for(const TriMesh& m, ElementModel model = ElementModel::lsma) {
  FeModel fe = test::fe_model(model, PlaneState::strain);
  fe.region_material.resize(std::max<std::size_t>(m.region_names.size(), 1), fe.region_material[0]);
  if (m.region_names.size() == 2) fe.region_material[1] = Material{"steel", 210e9, 0.3, 7800};
  return fe;
}

// (i) Small displacements: the node-frame forces are -K d of the FE model. The linear limit
// is taken by central differences, (f(e d) - f(-e d)) / 2e, which cancels the second-order
// terms (a one-sided f(e d)/e differs from -K d by O(e) relative). Both frames, for Allman and
// for OPT (whose uniform-phi mode carries energy: the chord frames need its offsets).
TEST(NodeFrameForces, SmallDisplacementLimitEqualsFeStiffnessTimesDelta) {
  for (const TriMesh& m : meshes())
    for (auto model : {ElementModel::lsma, ElementModel::opt})
      for (auto frame : {NodeFrame::phi, NodeFrame::chords}) {
        const FeModel fe = fe_for(m, model);
        const Lattice lat = map_fe_to_springs(m, fe).lattice;
        const int n = m.n_nodes();
        std::mt19937_64 rng(3);
        std::uniform_real_distribution<double> uni(-1, 1);
        const double eps = 1e-5;  // third-order terms: eps^2 = 1e-10 relative
        std::vector<double> u(n), v(n), phi(n);
        Eigen::VectorXd d(3 * n);
        for (int a = 0; a < n; ++a) d.segment<3>(3 * a) << uni(rng), uni(rng), uni(rng);
        const Eigen::VectorXd Kd = assemble_fe_stiffness(m, fe) * d;
        NodeFrameForceKernel k(frame);
        Eigen::VectorXd fv = Eigen::VectorXd::Zero(3 * n);
        for (double sign : {1.0, -1.0}) {
          for (int a = 0; a < n; ++a) {
            u[a] = sign * eps * d[3 * a];
            v[a] = sign * eps * d[3 * a + 1];
            phi[a] = sign * eps * d[3 * a + 2];
          }
          const Forces f = forces(k, lat, u, v, phi);
          for (int a = 0; a < n; ++a)
            fv.segment<3>(3 * a) += sign / (2 * eps) * Eigen::Vector3d(f.u[a], f.v[a], f.phi[a]);
        }
        // The chord angle's own third-order terms make its limit a little less sharp.
        EXPECT_LT((fv + Kd).norm() / Kd.norm(), frame == NodeFrame::phi ? 1e-9 : 1e-8)
            << m.source << " " << to_string(model);
      }
}

// (ii) Rigid rotations of any angle (phi = theta) and a translation, intact and with 10 %
// of the springs broken: no force and no strain anywhere.
// A softening lattice weighs each chord in the chord frame by the stiffness its spring has
// left (SpringArrays::frame_weight): a dead spring's chord, however it turns, no longer turns
// the frame, and a full weight is the unweighted frame.
TEST(NodeFrameForces, ChordFramesWeighTheSpringsByTheStiffnessTheyHaveLeft) {
  const Problem p = test::steel_plate(ElementModel::lsma, 0.02, 0.01, 2, 1);
  Lattice lat = p.lattice;
  const int n = lat.n_nodes();
  // A rigid turn of 0.1 rad of every point ...
  std::vector<double> u(n), v(n);
  const double t = 0.1;
  for (int a = 0; a < n; ++a) {
    u[a] = std::cos(t) * lat.nodes.x0[a] - std::sin(t) * lat.nodes.y0[a] - lat.nodes.x0[a];
    v[a] = std::sin(t) * lat.nodes.x0[a] + std::cos(t) * lat.nodes.y0[a] - lat.nodes.y0[a];
  }
  // ... but one neighbour of point 0 moved far off: its chord would turn point 0's frame.
  const int s0 = lat.adjacency.slot[lat.adjacency.offset[0]] / 2;
  const int b = lat.springs.i[s0] == 0 ? lat.springs.j[s0] : lat.springs.i[s0];
  u[b] += 0.3 * lat.springs.length0[s0];
  const double unweighted = chord_frame_angle(lat, 0, u.data(), v.data(), 0.0);
  EXPECT_GT(std::abs(unweighted - t), 1e-3);
  lat.springs.frame_weight.assign(lat.n_springs(), 1.0);
  EXPECT_EQ(chord_frame_angle(lat, 0, u.data(), v.data(), 0.0), unweighted);
  lat.springs.frame_weight[s0] = 0.0;  // that spring has nothing left
  EXPECT_NEAR(chord_frame_angle(lat, 0, u.data(), v.data(), 0.0), t, 1e-12);
}

TEST(NodeFrameForces, RigidRotationOfAnyAngleGivesNoForceIntactOrBroken) {
  for (const TriMesh& m : meshes())
    for (auto model : {ElementModel::lsma, ElementModel::opt})
      for (double broken_fraction : {0.0, 0.1}) {
        Lattice lat = map_fe_to_springs(m, fe_for(m, model)).lattice;
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> uni(0, 1);
        for (auto& st : lat.springs.state)
          if (uni(rng) < broken_fraction) st = SpringState::broken;
        const double scale = spring_force_scale(lat);
        for (double deg : {1.0, 30.0, 90.0, 180.0}) {
          const double t = deg * M_PI / 180.0;
          const int n = m.n_nodes();
          std::vector<double> u(n), v(n), phi(n, t);
          for (int a = 0; a < n; ++a) {
            u[a] = std::cos(t) * m.x[a] - std::sin(t) * m.y[a] - m.x[a] + 0.37;
            v[a] = std::sin(t) * m.x[a] + std::cos(t) * m.y[a] - m.y[a] - 1.25;
          }
          for (auto frame : {NodeFrame::phi, NodeFrame::chords}) {
            NodeFrameForceKernel k(frame);
            const Forces f = forces(k, lat, u, v, phi);
            double worst = 0;
            for (int a = 0; a < n; ++a)
              worst = std::max({worst, std::abs(f.u[a]), std::abs(f.v[a]), std::abs(f.phi[a])});
            EXPECT_LT(worst / scale, 1e-10) << m.source << " " << to_string(model) << " " << deg
                                            << " deg, broken " << broken_fraction;
          }
          double strain = 0;
          for (int s = 0; s < lat.n_springs(); ++s) {
            double D[3];
            node_frame_relative_displacement(lat, s, u.data(), v.data(), phi.data(), D);
            strain = std::max(strain, std::hypot(D[0], D[1]) / lat.springs.length0[s]);
          }
          EXPECT_LT(strain, 1e-10) << m.source << " " << deg << " deg";
        }
      }
}

// The linear springs acting on global differences are not objective at finite angles, and
// the Born model not even for small ones (the paper's Fig. 1): the contrast, measured.
// (iii) Finite rotation and strain together: the kernel equals the serial reference
// node_frame_forces_generic (spring by spring, plain cos and sin, no cos - 1 rewriting)
// to round-off, for both frames, lsma and opt, with broken springs, on one and two threads
// (the two bit-identical). A wrong sign in the back-rotation would show here at O(strain).
TEST(NodeFrameForces, KernelEqualsTheReferenceUnderFiniteRotationAndStrain) {
  const TriMesh m = test::distorted_two_material_mesh(12);
  const int threads_before = omp_get_max_threads();
  for (auto model : {ElementModel::lsma, ElementModel::opt})
    for (auto frame : {NodeFrame::phi, NodeFrame::chords}) {
      Lattice lat = map_fe_to_springs(m, fe_for(m, model)).lattice;
      const int n = lat.n_nodes();
      std::mt19937_64 rng(13);
      std::uniform_real_distribution<double> uni(-1, 1);
      for (auto& st : lat.springs.state)
        st = uni(rng) < -0.8 ? SpringState::broken : SpringState::intact;
      const double theta = 0.5;  // about 29 degrees, plus a random strain of 1e-2
      std::vector<double> u(n), v(n), phi(n);
      for (int a = 0; a < n; ++a) {
        const double x = lat.nodes.x0[a], y = lat.nodes.y0[a];
        const double sx = 1e-2 * uni(rng), sy = 1e-2 * uni(rng);
        u[a] = (std::cos(theta) - 1) * x - std::sin(theta) * y + sx * 0.1;
        v[a] = std::sin(theta) * x + (std::cos(theta) - 1) * y + sy * 0.1;
        phi[a] = theta + 1e-2 * uni(rng);
      }
      Forces ref(n);
      node_frame_forces_generic(lat, u.data(), v.data(), phi.data(), ref.u.data(), ref.v.data(),
                                ref.phi.data(), frame);
      NodeFrameForceKernel k(frame);
      omp_set_num_threads(1);
      const Forces one = forces(k, lat, u, v, phi);
      omp_set_num_threads(2);
      const Forces two = forces(k, lat, u, v, phi);
      omp_set_num_threads(threads_before);
      double diff = 0, scale = 0;
      for (int a = 0; a < n; ++a) {
        diff = std::max({diff, std::abs(one.u[a] - ref.u[a]), std::abs(one.v[a] - ref.v[a]),
                         std::abs(one.phi[a] - ref.phi[a])});
        scale = std::max({scale, std::abs(ref.u[a]), std::abs(ref.v[a]), std::abs(ref.phi[a])});
      }
      ASSERT_GT(scale, 0);
      EXPECT_LT(diff / scale, 1e-12)
          << to_string(model) << (frame == NodeFrame::phi ? " phi" : " chords");
      EXPECT_EQ(one.u, two.u);
      EXPECT_EQ(one.v, two.v);
      EXPECT_EQ(one.phi, two.phi);
    }
}

// The spring sweep (AVX2, springs sorted by i: the default) against the node loop (SSE2, each
// spring from both ends) and the sweep's own per-node form (compute_at): under a finite
// rotation with strain, broken springs and softening weights, for both frames and for lsma
// and opt (whose chord frames add offsets), on a structured, an unstructured Gmsh and a
// two-material mesh. The sweep equals the node loop to round-off, gives the same bits on 1, 2
// and 3 threads (the threads' ranges split the lattice where springs reach across), and its
// per-node form gives its bits at every node.
TEST(NodeFrameForces, SpringSweepEqualsTheNodeLoopAndItsPerNodeFormOnAnyThreadCount) {
  if (!SpringForceKernel::avx2_available()) GTEST_SKIP() << "no AVX2 + FMA: the sweep never runs";
  const int threads_before = omp_get_max_threads();
  for (const TriMesh& m : meshes())
    for (auto model : {ElementModel::lsma, ElementModel::opt})
      for (auto frame : {NodeFrame::phi, NodeFrame::chords}) {
        Lattice lat = map_fe_to_springs(m, fe_for(m, model)).lattice;
        ASSERT_TRUE(detail::node_frame_sweep_applies(lat)) << m.source;
        const int n = lat.n_nodes();
        std::mt19937_64 rng(29);
        std::uniform_real_distribution<double> uni(-1, 1);
        lat.springs.frame_weight.resize(lat.n_springs());
        for (int s = 0; s < lat.n_springs(); ++s) {
          lat.springs.state[s] = uni(rng) < -0.8 ? SpringState::broken : SpringState::intact;
          lat.springs.frame_weight[s] = 0.5 * (1 + uni(rng));
        }
        const double theta = 2.5;  // past 90 degrees: cos < 0 in the frames
        std::vector<double> u(n), v(n), phi(n);
        for (int a = 0; a < n; ++a) {
          const double x = lat.nodes.x0[a], y = lat.nodes.y0[a];
          u[a] = (std::cos(theta) - 1) * x - std::sin(theta) * y + 1e-3 * uni(rng);
          v[a] = std::sin(theta) * x + (std::cos(theta) - 1) * y + 1e-3 * uni(rng);
          phi[a] = theta + 1e-2 * uni(rng);
        }
        NodeFrameForceKernel sweep(frame), node_loop(frame, KernelInstructions::sse2),
            per_node(frame, KernelInstructions::avx2_node_loop);
        omp_set_num_threads(1);
        const Forces one = forces(sweep, lat, u, v, phi);
        const Forces loop = forces(node_loop, lat, u, v, phi);
        const Forces each = forces(per_node, lat, u, v, phi);
        omp_set_num_threads(2);
        const Forces two = forces(sweep, lat, u, v, phi);
        omp_set_num_threads(3);
        const Forces three = forces(sweep, lat, u, v, phi);
        omp_set_num_threads(threads_before);
        const std::string what =
            m.source + " " + to_string(model) + (frame == NodeFrame::phi ? " phi" : " chords");
        double diff = 0, scale = 0;
        for (int a = 0; a < n; ++a) {
          diff = std::max({diff, std::abs(one.u[a] - loop.u[a]), std::abs(one.v[a] - loop.v[a]),
                           std::abs(one.phi[a] - loop.phi[a])});
          scale =
              std::max({scale, std::abs(loop.u[a]), std::abs(loop.v[a]), std::abs(loop.phi[a])});
        }
        ASSERT_GT(scale, 0) << what;
        EXPECT_LT(diff / scale, 1e-12) << what;
        EXPECT_EQ(one.u, two.u) << what;
        EXPECT_EQ(one.v, two.v) << what;
        EXPECT_EQ(one.phi, two.phi) << what;
        EXPECT_EQ(one.u, three.u) << what;
        EXPECT_EQ(one.phi, three.phi) << what;
        EXPECT_EQ(one.u, each.u) << what;
        EXPECT_EQ(one.v, each.v) << what;
        EXPECT_EQ(one.phi, each.phi) << what;
      }
}

TEST(NodeFrameForces, GlobalDifferenceSpringsAndTheBornModelAreNotRotationInvariant) {
  const TriMesh m = meshes()[0];
  const Lattice lsma = map_fe_to_springs(m, fe_for(m)).lattice;
  FeModel fe_cst = fe_for(m);
  fe_cst.model = ElementModel::cst;
  const Lattice born = born_lattice(map_fe_to_springs(m, fe_cst).lattice);
  const int n = m.n_nodes();
  for (double t : {1e-3, 30 * M_PI / 180}) {
    std::vector<double> u(n), v(n), phi(n, t), zero(n, 0.0);
    for (int a = 0; a < n; ++a) {
      u[a] = std::cos(t) * m.x[a] - std::sin(t) * m.y[a] - m.x[a];
      v[a] = std::sin(t) * m.x[a] + std::cos(t) * m.y[a] - m.y[a];
    }
    SpringForceKernel linear;
    NodeFrameForceKernel frame;
    auto worst = [&](const Forces& f) {
      double w = 0;
      for (int a = 0; a < n; ++a)
        w = std::max({w, std::abs(f.u[a]), std::abs(f.v[a]), std::abs(f.phi[a])});
      return w;
    };
    const double f_born = worst(forces(linear, born, u, v, zero)) / spring_force_scale(born);
    const double f_linear = worst(forces(linear, lsma, u, v, phi)) / spring_force_scale(lsma);
    const double f_frame = worst(forces(frame, lsma, u, v, phi)) / spring_force_scale(lsma);
    EXPECT_GT(f_born, 0.05 * t) << "Born: spurious shear ~ k_s L theta";
    EXPECT_LT(f_frame, 1e-12);
    if (t > 0.1)
      EXPECT_GT(f_linear, 1e-3) << "global-difference LSMA at 30 degrees";
    else
      EXPECT_LT(f_linear, 1e-5) << "global-difference LSMA is objective to first order";
  }
}

}  // namespace
}  // namespace lsma

#include "lsma/statics/newton_solver.hpp"
#include "lsma/statics/static_solver.hpp"

namespace lsma {
namespace {

TEST(NewtonSolver, DistanceTwoColouringSeparatesNeighboursOfNeighbours) {
  const Lattice lat = map_fe_to_springs(meshes()[1], fe_for(meshes()[1])).lattice;
  int colours = 0;
  const std::vector<int> c = distance2_colouring(lat, &colours);
  auto other = [&](int a, int k) {
    const int s = lat.adjacency.slot[k] / 2;
    return lat.springs.i[s] == a ? lat.springs.j[s] : lat.springs.i[s];
  };
  for (int a = 0; a < lat.n_nodes(); ++a)
    for (int k = lat.adjacency.offset[a]; k < lat.adjacency.offset[a + 1]; ++k) {
      const int b = other(a, k);
      EXPECT_NE(c[a], c[b]);
      for (int l = lat.adjacency.offset[b]; l < lat.adjacency.offset[b + 1]; ++l)
        if (other(b, l) != a) {
          EXPECT_NE(c[a], c[other(b, l)]);
        }
    }
  EXPECT_LT(colours, 30);
}

// A small load on a stocky plate: Newton on the node-frame forces reaches the linear
// static solution (the geometric nonlinearity is of second order in the load).
TEST(NewtonSolver, SmallLoadReachesTheLinearStaticSolution) {
  Problem p = test::plate({.plane = PlaneState::strain,
                           .thickness = 0.02,
                           .material = test::concrete(),
                           .lx = 0.2,
                           .ly = 0.1,
                           .nx = 10,
                           .ny = 5});
  const TriMesh& m = p.mesh;
  Lattice& lat = p.lattice;
  BoundaryConditions bc(m.n_nodes());
  for (int d = 0; d < 3; ++d) add_support(bc, m.node_groups.at("left"), d, 0.0);
  add_total_load(bc, m.node_groups.at("right"), 1.0, -2.0, 0.0);
  const StaticSolution s = solve_static(lat, bc);
  ExternalForces ext = [&](const Lattice&, const Complex*, const Complex*, Complex* fx, Complex* fy,
                           Complex* mz) {
    for (int a = 0; a < m.n_nodes(); ++a) {
      fx[a] += bc.fx[a];
      fy[a] += bc.fy[a];
      mz[a] += bc.moment[a];
    }
  };
  const NewtonResult nr = solve_nonlinear_static(lat, bc.prescribed, ext, {});
  ASSERT_TRUE(nr.converged) << nr.relative_residual;
  EXPECT_LE(nr.iterations, 4);
  double err = 0, scale = 0;
  for (int a = 0; a < m.n_nodes(); ++a) {
    err = std::max(err, std::abs(lat.nodes.v[a] - s.v[a]));
    scale = std::max(scale, std::abs(s.v[a]));
  }
  EXPECT_LT(err / scale, 1e-6);
}

}  // namespace
}  // namespace lsma

namespace lsma {
namespace {

// The slender cantilever of §6.2 (l/h = 100) under a tip force P l^2/EI = 0.1 (tip rotation
// about 0.05 rad): with chord frames and the complex-step tangent, Newton converges in a few
// iterations to the lattice's linear answer (the geometric nonlinearity is ~theta^2). With
// frames turned by Allman's phi it does not converge at all at this load.
TEST(NewtonSolver, SlenderCantileverWithChordFramesFollowsTheLinearLatticeAtModerateLoad) {
  const int nx = 100;
  const Problem p = test::plate({.model = ElementModel::lsma,
                                 .plane = PlaneState::stress,
                                 .thickness = 1.0,
                                 .material = {"beam", 1.2e6, 0.0, 1.0, 0},
                                 .lx = 10.0,
                                 .ly = 0.1,
                                 .nx = nx,
                                 .ny = 2});
  const TriMesh& m = p.mesh;
  const Lattice& base = p.lattice;
  BoundaryConditions bc(m.n_nodes());
  for (int d = 0; d < 3; ++d) add_support(bc, m.node_groups.at("left"), d, 0.0);
  const double EI = 100.0, F = 0.1 * EI / 100.0;
  add_total_load(bc, m.node_groups.at("right"), 0.0, F, 0.0);
  const double v_linear = solve_static(base, bc).v[nx];
  for (NodeFrame frame : {NodeFrame::chords, NodeFrame::phi}) {
    Lattice lat = base;
    NewtonResult nr;
    for (double s : {0.5, 1.0}) {  // two load increments
      ExternalForces ext = [&](const Lattice&, const Complex*, const Complex*, Complex*,
                               Complex* fy, Complex*) {
        for (int a : m.node_groups.at("right")) fy[a] += s * F / m.node_groups.at("right").size();
      };
      NewtonOptions o;
      o.frame = frame;
      nr = solve_nonlinear_static(lat, bc.prescribed, ext, o);
    }
    if (frame == NodeFrame::chords) {
      ASSERT_TRUE(nr.converged) << nr.relative_residual;
      EXPECT_LE(nr.iterations, 8);
      EXPECT_NEAR(lat.nodes.v[nx], v_linear, 5e-3 * v_linear);
    } else {
      EXPECT_FALSE(nr.converged && std::abs(lat.nodes.v[nx] - v_linear) < 5e-3 * v_linear)
          << "phi frames now work here: update docs/large_deformation.md";
    }
  }
}

}  // namespace
}  // namespace lsma

namespace lsma {
namespace {

// Where a construction has a potential, its forces are minus the gradient of it (central
// differences): the linear LSMA springs (U = 1/2 d^T K d, K the FE stiffness) and the Born
// springs (U = 1/2 sum k_n (D.n0)^2 + k_s (D.s0)^2 on global differences D).
TEST(SpringForces, ForcesAreMinusTheGradientOfTheEnergyWhereThereIsOne) {
  const TriMesh m = test::distorted_two_material_mesh(6);
  const FeModel fe = test::fe_model(ElementModel::lsma);
  const Lattice lsma = map_fe_to_springs(m, fe).lattice;
  FeModel fe_cst = fe;
  fe_cst.model = ElementModel::cst;
  const Lattice born = born_lattice(map_fe_to_springs(m, fe_cst).lattice);
  const Eigen::SparseMatrix<double> K = assemble_fe_stiffness(m, fe);
  const int n = m.n_nodes();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uni(-1e-4, 1e-4);
  std::vector<double> d(3 * n);
  for (auto& x : d) x = uni(rng);
  auto energy_lsma = [&](const std::vector<double>& x) {
    const Eigen::Map<const Eigen::VectorXd> v(x.data(), 3 * n);
    return 0.5 * v.dot(K * v);
  };
  auto energy_born = [&](const std::vector<double>& x) {
    double e = 0;
    for (int s = 0; s < born.n_springs(); ++s) {
      const int i = born.springs.i[s], j = born.springs.j[s];
      const double* S = &born.springs.block[9 * s];
      const double dx = x[3 * j] - x[3 * i], dy = x[3 * j + 1] - x[3 * i + 1];
      e += 0.5 * (dx * (S[0] * dx + S[1] * dy) + dy * (S[3] * dx + S[4] * dy));
    }
    return e;
  };
  for (int which = 0; which < 2; ++which) {
    const Lattice& lat = which == 0 ? lsma : born;
    std::vector<double> u(n), v(n), phi(n, 0.0), fu(n), fv(n), fp(n);
    for (int a = 0; a < n; ++a) {
      u[a] = d[3 * a];
      v[a] = d[3 * a + 1];
      if (which == 0) phi[a] = d[3 * a + 2];
    }
    SpringForceKernel k;
    k.compute(lat, u.data(), v.data(), phi.data(), fu.data(), fv.data(), fp.data());
    double worst = 0, scale = 0;
    for (int g = 0; g < 3 * n; ++g) {
      if (which == 1 && g % 3 == 2) continue;
      std::vector<double> p = d, q = d;
      if (which == 1)
        for (int a = 0; a < n; ++a) p[3 * a + 2] = q[3 * a + 2] = 0.0;
      const double h = 1e-7;
      p[g] += h;
      q[g] -= h;
      const double grad = which == 0 ? (energy_lsma(p) - energy_lsma(q)) / (2 * h)
                                     : (energy_born(p) - energy_born(q)) / (2 * h);
      const double f = g % 3 == 0 ? fu[g / 3] : g % 3 == 1 ? fv[g / 3] : fp[g / 3];
      worst = std::max(worst, std::abs(f + grad));
      scale = std::max(scale, std::abs(grad));
    }
    EXPECT_LT(worst / scale, 1e-6) << (which == 0 ? "lsma" : "born");
  }
}

}  // namespace
}  // namespace lsma

#include "lsma/forces/element_corotated_forces.hpp"

namespace lsma {
namespace {

// Element co-rotation: linear limit K d (central differences), no force under a rigid
// rotation of any angle, and each triangle's forces balance (the total force of the whole
// lattice vanishes at any deformed state, with large rotation gradients).
// The co-rotated triangles' energy (the ledger's elastic energy for node-frame forces):
// 1/2 d^T K d of the independent FE assembly in the linear limit, the same after any rigid
// rotation of the strained body, and never negative, for every model.
TEST(ElementCorotatedEnergy, IsHalfDKdInTheLinearLimitObjectiveAndNeverNegative) {
  for (const TriMesh& m : meshes())
    for (auto model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt}) {
      SCOPED_TRACE(m.source + " " + to_string(model));
      const FeModel fe = fe_for(m, model);
      const Lattice lat = map_fe_to_springs(m, fe).lattice;
      const ElementBlocks eb = element_blocks(m, fe, lat);
      const int n = m.n_nodes(), nd = dofs_per_node(model);
      std::mt19937_64 rng(11);
      std::uniform_real_distribution<double> uni(-1, 1);
      Eigen::VectorXd d(nd * n);
      for (int r = 0; r < nd * n; ++r) d[r] = uni(rng);
      const double dKd = d.dot(assemble_fe_stiffness(m, fe) * d);
      const double eps = 1e-6;
      std::vector<double> u(n), v(n), phi(n, 0.0);
      auto strained = [&](double scale) {
        for (int a = 0; a < n; ++a) {
          u[a] = scale * d[nd * a];
          v[a] = scale * d[nd * a + 1];
          phi[a] = nd == 3 ? scale * d[nd * a + 2] : 0.0;
        }
      };
      // The mean of +eps d and -eps d cancels the cubic terms (relative size eps |d| / h).
      strained(-eps);
      const double U_minus =
          element_corotated_energy(eb, lat.nodes, u.data(), v.data(), phi.data());
      strained(eps);
      const double U = element_corotated_energy(eb, lat.nodes, u.data(), v.data(), phi.data());
      EXPECT_NEAR(0.5 * (U + U_minus), 0.5 * eps * eps * dKd, 1e-9 * 0.5 * eps * eps * dKd);
      // Turn the strained body rigidly by theta about the origin (phi turns by theta too).
      for (double deg : {30.0, 90.0, 180.0, 300.0}) {
        const double t = deg * M_PI / 180, c = std::cos(t), s = std::sin(t);
        std::vector<double> ur(n), vr(n), pr(n);
        for (int a = 0; a < n; ++a) {
          const double x = m.x[a] + u[a], y = m.y[a] + v[a];
          ur[a] = c * x - s * y - m.x[a];
          vr[a] = s * x + c * y - m.y[a];
          pr[a] = phi[a] + (nd == 3 ? t : 0.0);
        }
        EXPECT_NEAR(element_corotated_energy(eb, lat.nodes, ur.data(), vr.data(), pr.data()), U,
                    1e-7 * U)
            << deg << " deg";
      }
      // Large, arbitrary displacements: still a sum of 1/2 dhat^T K_e dhat >= 0 per triangle.
      strained(0.05);
      for (int e = 0; e < m.n_tris(); ++e)
        EXPECT_GE(triangle_corotated_energy(eb, lat.nodes, e, u.data(), v.data(), phi.data()),
                  -1e-12 * dKd * 0.05 * 0.05);
      // The energy of a set of triangles is the exact sum over them (core/exact_sum.hpp),
      // rounded once: skipping every other one.
      std::vector<double> weight(m.n_tris());
      ExactSum kept;
      for (int e = 0; e < m.n_tris(); ++e) {
        weight[e] = e % 2 ? 0.0 : 1.0;
        if (weight[e] == 1.0)
          kept.add(triangle_corotated_energy(eb, lat.nodes, e, u.data(), v.data(), phi.data()));
      }
      EXPECT_EQ(
          element_corotated_energy(eb, lat.nodes, u.data(), v.data(), phi.data(), weight.data()),
          kept.value());
    }
}

TEST(ElementCorotatedForces, LinearLimitRigidRotationsAndBalance) {
  for (const TriMesh& m : meshes())
    for (auto model : {ElementModel::lsma, ElementModel::opt}) {
      const FeModel fe = fe_for(m, model);
      const Lattice lat = map_fe_to_springs(m, fe).lattice;
      ElementBlocks eb = element_blocks(m, fe, lat);
      const int n = m.n_nodes();
      std::mt19937_64 rng(4);
      std::uniform_real_distribution<double> uni(-1, 1);
      Eigen::VectorXd d(3 * n);
      for (int a = 0; a < n; ++a) d.segment<3>(3 * a) << uni(rng), uni(rng), uni(rng);
      const Eigen::VectorXd Kd = assemble_fe_stiffness(m, fe) * d;
      const double eps = 1e-6;  // third-order terms ~ (eps d / L)^2: 1e-10 for L ~ 0.1
      std::vector<double> u(n), v(n), phi(n), fu(n), fv(n), fp(n);
      Eigen::VectorXd f = Eigen::VectorXd::Zero(3 * n);
      for (double sign : {1.0, -1.0}) {
        for (int a = 0; a < n; ++a) {
          u[a] = sign * eps * d[3 * a];
          v[a] = sign * eps * d[3 * a + 1];
          phi[a] = sign * eps * d[3 * a + 2];
        }
        element_corotated_forces(eb, lat.nodes, u.data(), v.data(), phi.data(), fu.data(),
                                 fv.data(), fp.data());
        for (int a = 0; a < n; ++a)
          f.segment<3>(3 * a) += sign / (2 * eps) * Eigen::Vector3d(fu[a], fv[a], fp[a]);
      }
      EXPECT_LT((f + Kd).norm() / Kd.norm(), 1e-9) << m.source;

      const double scale = spring_force_scale(lat);
      Lattice cracked = lat;  // 10 % of the springs broken
      std::mt19937 pick(5);
      for (auto& st : cracked.springs.state)
        if (std::uniform_real_distribution<double>(0, 1)(pick) < 0.1) st = SpringState::broken;
      for (const Lattice* L : {&lat, static_cast<const Lattice*>(&cracked)})
        for (double deg : {1.0, 30.0, 90.0, 180.0}) {
          sync_broken_edges(eb, *L);
          const double t = deg * M_PI / 180;
          for (int a = 0; a < n; ++a) {
            u[a] = std::cos(t) * m.x[a] - std::sin(t) * m.y[a] - m.x[a];
            v[a] = std::sin(t) * m.x[a] + std::cos(t) * m.y[a] - m.y[a];
            phi[a] = t;
          }
          element_corotated_forces(eb, lat.nodes, u.data(), v.data(), phi.data(), fu.data(),
                                   fv.data(), fp.data());
          double worst = 0;
          for (int a = 0; a < n; ++a)
            worst = std::max({worst, std::abs(fu[a]), std::abs(fv[a]), std::abs(fp[a])});
          EXPECT_LT(worst / scale, 1e-10)
              << m.source << " " << deg << (L == &cracked ? " broken" : " intact");
          EXPECT_LT(max_corotated_edge_strain(eb, lat.nodes, u.data(), v.data()), 1e-10)
              << m.source << " " << deg;
        }
      sync_broken_edges(eb, lat);
      // A bend of 90 degrees over the body's length plus noise: the net force stays zero.
      double xmin = 1e300, xmax = -1e300;
      for (double x : m.x) xmin = std::min(xmin, x), xmax = std::max(xmax, x);
      double total_x = 0, total_y = 0, scale_f = 0;
      for (int a = 0; a < n; ++a) {
        const double t = 0.5 * M_PI * (m.x[a] - xmin) / (xmax - xmin);
        u[a] = std::cos(t) * m.x[a] - std::sin(t) * m.y[a] - m.x[a] + 1e-3 * uni(rng);
        v[a] = std::sin(t) * m.x[a] + std::cos(t) * m.y[a] - m.y[a] + 1e-3 * uni(rng);
        phi[a] = t;
      }
      element_corotated_forces(eb, lat.nodes, u.data(), v.data(), phi.data(), fu.data(), fv.data(),
                               fp.data());
      for (int a = 0; a < n; ++a) {
        total_x += fu[a];
        total_y += fv[a];
        scale_f = std::max({scale_f, std::abs(fu[a]), std::abs(fv[a])});
      }
      EXPECT_LT(std::hypot(total_x, total_y) / scale_f, 1e-10) << m.source;
    }
}

}  // namespace
}  // namespace lsma

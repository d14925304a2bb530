// The co-rotated triangles' energy (forces/element_corotated_forces.hpp) against its plain
// definition, assembled here independently: the rotation omega_e = atan2(F21 - F12, F11 + F22)
// of each triangle's deformation gradient with its cosine and sine, the corners' displacements
// dhat_a = (R^T (x_a - x_0) - (X_a - X_0), phi_a - omega_e brought into [-pi, pi]) and
// 1/2 dhat^T K_e dhat with the element's own 9x9 stiffness (fem/), not the lattice's blocks.
// The code takes the rotation's cosine and sine from the angle's arguments, and for the models
// whose K_e annihilates a uniform phi reads three of the six blocks and no angle: the same
// energy to round-off, for rotations of any angle, across the branch cut of atan2 at +-pi too.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "../mapping/mapping_test_util.hpp"
#include "../support/scenes.hpp"
#include "lsma/fem/fe_assembly.hpp"
#include "lsma/forces/element_corotated_forces.hpp"
#include "lsma/mapping/element_blocks.hpp"
#include "lsma/mapping/spring_mapping.hpp"

namespace lsma {
namespace {

// 1/2 dhat^T K_e dhat of triangle e with atan2, cos and sin (see the top).
double atan2_form(const TriMesh& m, const FeModel& fe, int e, const std::vector<double>& u,
                  const std::vector<double>& v, const std::vector<double>& phi) {
  const auto& t = m.tri[e];
  Eigen::Matrix2d A, B;  // reference and deformed edges from corner 0
  for (int k = 0; k < 2; ++k) {
    const int a = t[k + 1], o = t[0];
    A.col(k) << m.x[a] - m.x[o], m.y[a] - m.y[o];
    B.col(k) << m.x[a] + u[a] - m.x[o] - u[o], m.y[a] + v[a] - m.y[o] - v[o];
  }
  const Eigen::Matrix2d F = B * A.inverse();
  const double omega = std::atan2(F(1, 0) - F(0, 1), F(0, 0) + F(1, 1));
  const double c = std::cos(omega), s = std::sin(omega);
  Eigen::Matrix<double, 9, 1> d = Eigen::Matrix<double, 9, 1>::Zero();
  for (int a = 0; a < 3; ++a) {
    const int n = t[a], o = t[0];
    const double ex = m.x[n] + u[n] - m.x[o] - u[o], ey = m.y[n] + v[n] - m.y[o] - v[o];
    d[3 * a] = c * ex + s * ey - (m.x[n] - m.x[o]);
    d[3 * a + 1] = -s * ex + c * ey - (m.y[n] - m.y[o]);
    d[3 * a + 2] = std::remainder(phi[n] - omega, 2 * M_PI);
  }
  return 0.5 * d.dot(triangle_stiffness_3dof(m, fe, e) * d);
}

TEST(ElementCorotatedEnergy, IsTheAtan2FormForRotationsOfAnyAngleAndZeroUnderRigidMotion) {
  const TriMesh m = test::distorted_two_material_mesh(9);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> uni(-1, 1);
  for (auto model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt}) {
    SCOPED_TRACE(to_string(model));
    FeModel fe = test::fe_model(model, PlaneState::strain);
    fe.region_material.resize(2, fe.region_material[0]);
    fe.region_material[1] = Material{"steel", 210e9, 0.3, 7800};
    const Lattice lat = map_fe_to_springs(m, fe).lattice;
    const ElementBlocks eb = element_blocks(m, fe, lat);
    const int n = m.n_nodes(), nt = m.n_tris();
    const bool drilling = dofs_per_node(model) == 3;
    // The energy scale: the strain field alone, without rotation.
    std::vector<double> u(n), v(n), phi(n), su(n), sv(n), sp(n);
    for (int a = 0; a < n; ++a) {
      su[a] = 2e-3 * uni(rng);
      sv[a] = 2e-3 * uni(rng);
      sp[a] = drilling ? 2e-3 * uni(rng) : 0.0;
    }
    double scale = 0;
    for (int e = 0; e < nt; ++e) scale += atan2_form(m, fe, e, su, sv, sp);
    ASSERT_GT(scale, 0);
    // Random angles and the neighbourhood of +-pi, where atan2 jumps by 2 pi: the strain turns
    // some triangles' omega across the cut and leaves others short of it.
    std::vector<double> angles = {0.0,   M_PI - 1e-12, -M_PI + 1e-12,  M_PI,
                                  -M_PI, M_PI - 2e-3,  M_PI / 2 + 1e-4};
    for (int k = 0; k < 12; ++k) angles.push_back(M_PI * uni(rng));
    for (double theta : angles) {
      SCOPED_TRACE(theta);
      const double c = std::cos(theta), s = std::sin(theta), tx = uni(rng), ty = uni(rng);
      for (bool strained : {true, false}) {
        // x = R(theta) (X + strain) + translation; phi = theta + the strain's own rotations
        for (int a = 0; a < n; ++a) {
          const double X = m.x[a] + (strained ? su[a] : 0.0);
          const double Y = m.y[a] + (strained ? sv[a] : 0.0);
          u[a] = c * X - s * Y + tx - m.x[a];
          v[a] = s * X + c * Y + ty - m.y[a];
          phi[a] = drilling ? theta + (strained ? sp[a] : 0.0) : 0.0;
        }
        double total = 0;
        for (int e = 0; e < nt; ++e) {
          const double reference = atan2_form(m, fe, e, u, v, phi);
          const double got =
              triangle_corotated_energy(eb, lat.nodes, e, u.data(), v.data(), phi.data());
          total += got;
          if (strained) {
            // the same energy to round-off (of the reference's R^T (X + d) - X, ~1e-16 |X|
            // against displacements of 1e-3 |X|)
            ASSERT_NEAR(got, reference, 1e-9 * reference) << "triangle " << e;
          } else {
            EXPECT_LT(std::abs(got), 1e-20 * scale) << "triangle " << e;
          }
        }
        const double sum = element_corotated_energy(eb, lat.nodes, u.data(), v.data(), phi.data());
        EXPECT_NEAR(sum, total, 1e-13 * scale);
        if (strained) {
          // objective: the strained body's energy whatever it is turned by
          EXPECT_NEAR(sum, scale, 1e-9 * scale);
        } else {
          EXPECT_LT(std::abs(sum), 1e-20 * scale);
        }
      }
    }
  }
}

// The linear form (no frame) is 1/2 d_e^T K_e d_e of the element's own stiffness, whatever
// the displacement.
TEST(ElementCorotatedEnergy, TheLinearFormIsHalfDKdOfTheElement) {
  const TriMesh m = test::distorted_two_material_mesh(3);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uni(-1, 1);
  for (auto model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt}) {
    SCOPED_TRACE(to_string(model));
    const FeModel fe = test::fe_model(model, PlaneState::stress);
    const Lattice lat = map_fe_to_springs(m, fe).lattice;
    const ElementBlocks eb = element_blocks(m, fe, lat);
    const int n = m.n_nodes();
    const bool drilling = dofs_per_node(model) == 3;
    std::vector<double> u(n), v(n), phi(n);
    for (int a = 0; a < n; ++a) {
      u[a] = 0.1 * uni(rng);
      v[a] = 0.1 * uni(rng);
      phi[a] = drilling ? 0.1 * uni(rng) : 0.0;
    }
    for (int e = 0; e < m.n_tris(); ++e) {
      Eigen::Matrix<double, 9, 1> d;
      for (int a = 0; a < 3; ++a)
        d.segment<3>(3 * a) << u[m.tri[e][a]], v[m.tri[e][a]], phi[m.tri[e][a]];
      const double reference = 0.5 * d.dot(triangle_stiffness_3dof(m, fe, e) * d);
      EXPECT_NEAR(triangle_linear_energy(eb, lat.nodes, e, u.data(), v.data(), phi.data()),
                  reference, 1e-10 * reference)
          << e;
    }
  }
}

// The sum is taken in batches of triangles within fixed chunks: a chunk and a batch cut short
// (61 x 35 cells: 4270 triangles, a chunk of 4096 and one of 174, 14 past a whole batch), with
// weights (every fifth triangle 0: released, and there turned inside out), gives the serial
// sum of the triangles' energies and the same bits on 1, 2 and 3 threads.
TEST(ElementCorotatedEnergy, TheBatchedSumIsTheSerialSumOnAnyThreadCount) {
  const Problem p = test::softening_plate({"concrete", 30e9, 0.2, 2400, 0}, 0.01, 61, 35);
  const Lattice& lat = p.lattice;
  const auto& nd = lat.nodes;
  const int n = lat.n_nodes(), nt = p.mesh.n_tris();
  ASSERT_EQ(nt, 4270);
  std::vector<double> u(n), v(n), phi(n), weight(nt);
  for (int a = 0; a < n; ++a) {
    const double x = nd.x0[a], y = nd.y0[a], t = 2.5 + 3 * x * y;  // across pi in places
    u[a] = std::cos(t) * x - std::sin(t) * y - x + 1e-4 * std::sin(40 * y);
    v[a] = std::sin(t) * x + std::cos(t) * y - y + 1e-4 * std::cos(30 * x);
    phi[a] = t + 1e-4 * std::sin(50 * x);
  }
  for (int e = 0; e < nt; ++e) weight[e] = e % 5 == 0 ? 0.0 : 0.5 + 0.5 * std::sin(1.3 * e);
  for (int e = 0; e < nt; e += 5) u[p.mesh.tri[e][1]] = -0.5;  // inverted, weight 0
  double serial = 0;
  for (int e = 0; e < nt; ++e)
    if (weight[e] != 0)
      serial += weight[e] *
                triangle_corotated_energy(lat.elements, nd, e, u.data(), v.data(), phi.data());
  ASSERT_GT(serial, 0);
  std::vector<double> sums;
  const int before = omp_get_max_threads();
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    sums.push_back(
        element_corotated_energy(lat.elements, nd, u.data(), v.data(), phi.data(), weight.data()));
  }
  omp_set_num_threads(before);
  for (double s : sums) {
    EXPECT_EQ(std::memcmp(&s, &sums[0], sizeof s), 0) << s << " vs " << sums[0];
    EXPECT_NEAR(s, serial, 1e-13 * serial);
  }
}

}  // namespace
}  // namespace lsma

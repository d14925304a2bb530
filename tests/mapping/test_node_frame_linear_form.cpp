// The node-frame form of the linear spring forces (forces/reference_forces.hpp), which maps an
// element whose uniform-phi mode carries energy (opt). Reference: K d of the textbook FE assembly.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lsma/forces/linear_kernel.hpp"
#include "lsma/forces/reference_forces.hpp"
#include "lsma/mapping/audit.hpp"
#include "lsma/mapping/spring_mapping.hpp"
#include "mapping_test_util.hpp"

namespace lsma {
namespace {

// The paper's difference form, f_a = sum_b S_ab (d_b - d_a), is K d only when the block rows
// sum to zero: for opt it misses K_aa's share of the uniform-phi energy.
TEST(NodeFrameLinearForm, PaperDifferenceFormDoesNotReproduceKdForOpt) {
  const TriMesh m = test::distorted_two_material_mesh(6);
  const FeModel fe = test::fe_model(ElementModel::opt);
  Lattice lat = map_fe_to_springs(m, fe).lattice;
  EXPECT_LT(lattice_force_residual(m, fe, lat, 2), 1e-12);
  lat.node_frame_forces = false;  // same springs, global-difference form
  EXPECT_GT(lattice_force_residual(m, fe, lat, 2), 1e-2);
}

// For Allman and the CST the form's extra terms sum to zero at every intact node, so those
// models keep the global-difference form without loss.
TEST(NodeFrameLinearForm, ExtraTermsCancelAtIntactNodesOfAllmanAndCst) {
  const TriMesh m = test::distorted_two_material_mesh(7);
  for (auto model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt}) {
    const Lattice lat = map_fe_to_springs(m, test::fe_model(model)).lattice;
    std::vector<Eigen::Vector3d> sum(lat.n_nodes(), Eigen::Vector3d::Zero());
    double scale = 0;
    for (int s = 0; s < lat.n_springs(); ++s) {
      const NodeFramePhiColumns c = node_frame_phi_columns(lat, s);
      sum[lat.springs.i[s]] += Eigen::Vector3d(c.at_i[0], c.at_i[1], c.at_i[2]);
      sum[lat.springs.j[s]] += Eigen::Vector3d(c.at_j[0], c.at_j[1], c.at_j[2]);
      scale = std::max(scale, std::abs(c.at_i[0]) + std::abs(c.at_i[1]) + std::abs(c.at_i[2]));
    }
    double worst = 0;
    for (const auto& v : sum) worst = std::max(worst, v.norm() / scale);
    if (model == ElementModel::opt)
      EXPECT_GT(worst, 1e-2);
    else
      EXPECT_LT(worst, 1e-12) << to_string(model);
  }
}

// The step kernel takes the same form: equal to the serial reference to round-off, intact
// and with broken springs.
TEST(NodeFrameLinearForm, StepKernelEqualsTheReferenceForOpt) {
  const TriMesh m = test::distorted_two_material_mesh(8);
  Lattice lat = map_fe_to_springs(m, test::fe_model(ElementModel::opt, PlaneState::strain)).lattice;
  const int n = lat.n_nodes();
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> uni(-1, 1);
  std::vector<double> u(n), v(n), phi(n);
  for (int a = 0; a < n; ++a) u[a] = uni(rng), v[a] = uni(rng), phi[a] = uni(rng);
  for (double broken : {0.0, 0.2}) {
    for (auto& st : lat.springs.state)
      st = uni(rng) < 2 * broken - 1 ? SpringState::broken : SpringState::intact;
    std::vector<double> fu(n), fv(n), fp(n), gu(n), gv(n), gp(n);
    linear_spring_forces(lat, u.data(), v.data(), phi.data(), fu.data(), fv.data(), fp.data());
    SpringForceKernel().compute(lat, u.data(), v.data(), phi.data(), gu.data(), gv.data(),
                                gp.data());
    double diff = 0, scale = 0;
    for (int a = 0; a < n; ++a) {
      diff = std::max(
          {diff, std::abs(fu[a] - gu[a]), std::abs(fv[a] - gv[a]), std::abs(fp[a] - gp[a])});
      scale = std::max({scale, std::abs(fu[a]), std::abs(fv[a]), std::abs(fp[a])});
    }
    EXPECT_LT(diff / scale, 1e-13) << "broken fraction " << broken;
  }
}

}  // namespace
}  // namespace lsma

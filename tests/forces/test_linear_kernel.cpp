// The step kernel's two instruction paths (SSE2, and AVX2 + FMA where the CPU has them):
// each equals the serial reference form of lattice.hpp (linear_spring_forces) to round-off,
// intact and with broken springs, and each gives the same bits on one and two threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "../mapping/mapping_test_util.hpp"
#include "lsma/forces/linear_kernel.hpp"
#include "lsma/forces/reference_forces.hpp"
#include "lsma/mapping/spring_mapping.hpp"

namespace lsma {
namespace {

struct Forces {
  std::vector<double> u, v, phi;
};

Forces kernel_forces(const Lattice& lat, KernelInstructions ins, const Forces& d, int threads) {
  const int n = lat.n_nodes();
  Forces f{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
  const int threads_before = omp_get_max_threads();
  omp_set_num_threads(threads);
  SpringForceKernel(ins).compute(lat, d.u.data(), d.v.data(), d.phi.data(), f.u.data(), f.v.data(),
                                 f.phi.data());
  omp_set_num_threads(threads_before);
  return f;
}

TEST(SpringForceKernel, BothInstructionPathsEqualTheReferenceFormAndIgnoreTheThreadCount) {
  // Without AVX2 (or with LSMA_KERNEL=sse2) `best` is the SSE2 path again: say so.
  if (!SpringForceKernel::avx2_available())
    std::printf("SpringForceKernel: no AVX2 + FMA path here; both runs below test SSE2\n");
  const TriMesh m = test::distorted_two_material_mesh(11);
  for (auto model : {ElementModel::lsma, ElementModel::cst}) {
    Lattice lat = map_fe_to_springs(m, test::fe_model(model, PlaneState::strain)).lattice;
    const int n = lat.n_nodes();
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> uni(-1, 1);
    Forces d{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
    for (int a = 0; a < n; ++a) d.u[a] = uni(rng), d.v[a] = uni(rng), d.phi[a] = uni(rng);
    for (double broken : {0.0, 0.2}) {
      for (auto& st : lat.springs.state)
        st = uni(rng) < 2 * broken - 1 ? SpringState::broken : SpringState::intact;
      Forces ref{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
      linear_spring_forces(lat, d.u.data(), d.v.data(), d.phi.data(), ref.u.data(), ref.v.data(),
                           ref.phi.data());
      double scale = 0;
      for (int a = 0; a < n; ++a)
        scale = std::max({scale, std::abs(ref.u[a]), std::abs(ref.v[a]), std::abs(ref.phi[a])});
      ASSERT_GT(scale, 0);
      for (auto ins : {KernelInstructions::sse2, KernelInstructions::best}) {
        const Forces one = kernel_forces(lat, ins, d, 1), two = kernel_forces(lat, ins, d, 2);
        double diff = 0;
        for (int a = 0; a < n; ++a)
          diff = std::max({diff, std::abs(one.u[a] - ref.u[a]), std::abs(one.v[a] - ref.v[a]),
                           std::abs(one.phi[a] - ref.phi[a])});
        const char* name = ins == KernelInstructions::sse2 ? "sse2" : "best";
        EXPECT_LT(diff / scale, 1e-13) << to_string(model) << ' ' << name << " broken " << broken;
        EXPECT_EQ(std::memcmp(one.u.data(), two.u.data(), n * sizeof(double)), 0) << name;
        EXPECT_EQ(std::memcmp(one.v.data(), two.v.data(), n * sizeof(double)), 0) << name;
        EXPECT_EQ(std::memcmp(one.phi.data(), two.phi.data(), n * sizeof(double)), 0) << name;
      }
    }
  }
}

// The spring sweep (each spring once, springs sorted by i) must give the node loop's bits:
// same terms, same order per node, whatever the thread count, also when a thread's share of
// nodes is shorter than the springs' span (7 threads on 54 nodes, span 10) and with broken
// springs.
TEST(SpringForceKernel, TheSpringSweepGivesTheBitsOfTheNodeLoop) {
  if (!SpringForceKernel::avx2_available())
    GTEST_SKIP() << "no AVX2 + FMA here: the sweep does not run";
  for (unsigned seed : {3u, 11u}) {
    const TriMesh m = test::distorted_two_material_mesh(seed);
    for (auto model : {ElementModel::lsma, ElementModel::cst}) {
      Lattice lat = map_fe_to_springs(m, test::fe_model(model, PlaneState::strain)).lattice;
      ASSERT_FALSE(lat.adjacency.first_as_i.empty());
      const int n = lat.n_nodes();
      std::mt19937_64 rng(7);
      std::uniform_real_distribution<double> uni(-1, 1);
      Forces d{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
      for (int a = 0; a < n; ++a) d.u[a] = uni(rng), d.v[a] = uni(rng), d.phi[a] = uni(rng);
      for (double broken : {0.0, 0.3}) {
        for (auto& st : lat.springs.state)
          st = uni(rng) < 2 * broken - 1 ? SpringState::broken : SpringState::intact;
        const Forces node_loop = kernel_forces(lat, KernelInstructions::avx2_node_loop, d, 1);
        ASSERT_GT(7 * lat.adjacency.max_span, n);
        for (int threads : {1, 2, 3, 7}) {
          const Forces sweep = kernel_forces(lat, KernelInstructions::best, d, threads);
          EXPECT_EQ(std::memcmp(sweep.u.data(), node_loop.u.data(), n * sizeof(double)), 0)
              << to_string(model) << " seed " << seed << " threads " << threads << " broken "
              << broken;
          EXPECT_EQ(std::memcmp(sweep.v.data(), node_loop.v.data(), n * sizeof(double)), 0);
          EXPECT_EQ(std::memcmp(sweep.phi.data(), node_loop.phi.data(), n * sizeof(double)), 0);
        }
      }
    }
  }
}

// One kernel object across calls: the rings must be clean after every call, also when the
// thread count changes between calls and springs break in between.
TEST(SpringForceKernel, RepeatedSweepsStayExact) {
  const TriMesh m = test::distorted_two_material_mesh(9);
  Lattice lat =
      map_fe_to_springs(m, test::fe_model(ElementModel::lsma, PlaneState::strain)).lattice;
  const int n = lat.n_nodes();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uni(-1, 1);
  std::vector<double> u(n), v(n), phi(n), fu(n), fv(n), fphi(n), ru(n), rv(n), rphi(n);
  for (int a = 0; a < n; ++a) u[a] = uni(rng), v[a] = uni(rng), phi[a] = uni(rng);
  SpringForceKernel kernel;
  const int threads_before = omp_get_max_threads();
  for (int call = 0; call < 6; ++call) {
    omp_set_num_threads(1 + call % 2);
    lat.springs.state[(37 * call) % lat.n_springs()] = SpringState::broken;
    kernel.compute(lat, u.data(), v.data(), phi.data(), fu.data(), fv.data(), fphi.data());
    linear_spring_forces(lat, u.data(), v.data(), phi.data(), ru.data(), rv.data(), rphi.data());
    double diff = 0, scale = 0;
    for (int a = 0; a < n; ++a) {
      diff = std::max(
          {diff, std::abs(fu[a] - ru[a]), std::abs(fv[a] - rv[a]), std::abs(fphi[a] - rphi[a])});
      scale = std::max({scale, std::abs(ru[a]), std::abs(rv[a]), std::abs(rphi[a])});
    }
    EXPECT_LT(diff / scale, 1e-13) << "call " << call;
  }
  omp_set_num_threads(threads_before);
}

}  // namespace
}  // namespace lsma

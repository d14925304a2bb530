// The halo exchange under MPI (parallel/halo_exchange.hpp), run by ctest as
// `mpirun --oversubscribe -np 2` and `-np 3`: each rank cuts the same meshes by the same
// partition, writes the value its owner gives each point, and after an exchange every ghost
// must hold its owner's value. The values of point a in array k are value(k, a, step), known to
// every rank without any communication, so the test needs no reference run.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "lsma/core/error.hpp"
#include "lsma/parallel/halo_exchange.hpp"
#include "mesh_springs.hpp"

namespace lsma {
namespace {

int comm_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int comm_size() {
  int s = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

// Distinct for every array, point and step, exactly representable.
double value(int k, int a, int step) { return 1e6 * (k + 1) + 1e3 * step + a + 0.25; }

RankPart my_part(const test::MeshSprings& m) {
  const std::vector<int> part = partition_points(point_graph(m.n, m.i, m.j), comm_size());
  return rank_part(point_graph(m.n, m.i, m.j, m.tri), m.i, m.j, m.tri, part, comm_size(),
                   comm_rank());
}

constexpr int n_arrays = 3;  // u, v, phi

// A failed check must not end a test on one rank while the others wait in its next exchange
// (they would hang until ctest's timeout): the tests count mismatches and check the count
// after their last exchange.
struct Mismatches {
  long count = 0;
  std::string first;
  void check(double got, double expected, const std::string& where) {
    if (got == expected) return;
    if (count++ == 0) {
      char buf[96];
      std::snprintf(buf, sizeof buf, ": %.17g != %.17g", got, expected);
      first = where + buf;
    }
  }
};

TEST(HaloExchange, GhostsReceiveTheirOwnersValuesInGlobalArrays) {
  ASSERT_GE(comm_size(), 2) << "run under mpirun -np 2 or more";
  for (const test::MeshSprings& m : test::test_meshes()) {
    SCOPED_TRACE(m.name);
    const RankPart p = my_part(m);
    EXPECT_FALSE(p.ghosts.empty());
    Mismatches bad;
    HaloExchange halo(MPI_COMM_WORLD, halo_pattern(p, false));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<std::vector<double>> arrays(n_arrays, std::vector<double>(m.n, -1.0));
    std::vector<double*> ptr;
    for (auto& a : arrays) ptr.push_back(a.data());
    for (int step = 0; step < 3; ++step) {
      for (int k = 0; k < n_arrays; ++k) {
        for (int a : p.owned) arrays[k][a] = value(k, a, step);
        for (int a : p.ghosts) arrays[k][a] = nan;
      }
      halo.exchange(ptr);
      for (int k = 0; k < n_arrays; ++k)
        for (int a = 0; a < m.n; ++a) {
          const bool held = std::binary_search(p.local.begin(), p.local.end(), a);
          // owned and ghost points hold the owner's value; the others are untouched
          bad.check(arrays[k][a], held ? value(k, a, step) : -1.0,
                    "array " + std::to_string(k) + ", point " + std::to_string(a) + ", step " +
                        std::to_string(step));
        }
    }
    EXPECT_EQ(bad.count, 0) << bad.first;
  }
}

TEST(HaloExchange, GhostsReceiveTheirOwnersValuesInLocalArrays) {
  for (const test::MeshSprings& m : test::test_meshes()) {
    SCOPED_TRACE(m.name);
    const RankPart p = my_part(m);
    HaloExchange halo(MPI_COMM_WORLD, halo_pattern(p, true));
    const int nl = static_cast<int>(p.local.size());
    std::vector<std::vector<double>> arrays(2, std::vector<double>(nl));
    for (int k = 0; k < 2; ++k)
      for (int l = 0; l < nl; ++l)
        arrays[k][l] = std::binary_search(p.owned.begin(), p.owned.end(), p.local[l])
                           ? value(k, p.local[l], 0)
                           : std::numeric_limits<double>::quiet_NaN();
    std::vector<double*> ptr = {arrays[0].data(), arrays[1].data()};
    halo.exchange(ptr);
    Mismatches bad;
    for (int k = 0; k < 2; ++k)
      for (int l = 0; l < nl; ++l)
        bad.check(arrays[k][l], value(k, p.local[l], 0), "local point " + std::to_string(l));
    EXPECT_EQ(bad.count, 0) << bad.first;
  }
}

// What overlapping the exchange with the interior forces relies on: the owned values are
// taken at start(), so owned entries may change before finish(), and the ghosts change only
// in finish().
TEST(HaloExchange, StartTakesTheOwnedValuesAndFinishWritesTheGhosts) {
  const test::MeshSprings m = test::test_meshes()[1];
  const RankPart p = my_part(m);
  HaloExchange halo(MPI_COMM_WORLD, halo_pattern(p, false));
  std::vector<double> u(m.n, -2.0);
  for (int a : p.owned) u[a] = value(0, a, 0);
  double* ptr[] = {u.data()};
  halo.start(ptr);
  EXPECT_TRUE(halo.in_flight());
  EXPECT_THROW(halo.start(ptr), InternalError);
  for (int a : p.owned) u[a] = value(0, a, 1);  // the "interior work" of the step
  for (int a : p.ghosts) EXPECT_EQ(u[a], -2.0);
  halo.finish();
  EXPECT_FALSE(halo.in_flight());
  Mismatches bad;
  for (int a : p.ghosts) bad.check(u[a], value(0, a, 0), "ghost " + std::to_string(a));
  for (int a : p.owned) bad.check(u[a], value(0, a, 1), "owned " + std::to_string(a));
  EXPECT_EQ(bad.count, 0) << bad.first;
  EXPECT_THROW(halo.finish(), InternalError);
}

// Two exchanges under way at once on different patterns (the same communicator passed to
// both) do not mix their messages: each duplicates the communicator.
TEST(HaloExchange, TwoExchangesDoNotMeet) {
  const auto meshes = test::test_meshes();
  const RankPart p0 = my_part(meshes[0]), p1 = my_part(meshes[1]);
  HaloExchange h0(MPI_COMM_WORLD, halo_pattern(p0, false));
  HaloExchange h1(MPI_COMM_WORLD, halo_pattern(p1, false));
  std::vector<double> a(meshes[0].n, 0.0), b(meshes[1].n, 0.0);
  for (int x : p0.owned) a[x] = value(0, x, 5);
  for (int x : p1.owned) b[x] = value(1, x, 6);
  double* pa[] = {a.data()};
  double* pb[] = {b.data()};
  h1.start(pb);
  h0.start(pa);
  h0.finish();
  h1.finish();
  Mismatches bad;
  for (int x : p0.ghosts) bad.check(a[x], value(0, x, 5), "plate, ghost " + std::to_string(x));
  for (int x : p1.ghosts) bad.check(b[x], value(1, x, 6), "ct, ghost " + std::to_string(x));
  EXPECT_EQ(bad.count, 0) << bad.first;
}

}  // namespace
}  // namespace lsma

// MPI around GoogleTest: every rank runs (and prints) every test, and every rank fails if any
// rank does, so mpirun's exit status says it.
int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int failed = RUN_ALL_TESTS();
  int any = 0;
  MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return any;
}

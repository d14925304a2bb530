// The local lattice (parallel/local_lattice.hpp, docs/parallel.md): on every rank of a
// partition, the unchanged force kernels give each owned point the bits of the whole lattice's
// forces, for every kernel path (the spring sweep, the AVX2 node loop, SSE2, the node frames),
// every element model with its own force form (lsma, opt's node-frame form, cst without phi)
// and a structured and an unstructured mesh; and the loads and motions of the owned points
// keep their one-process order, each DOF on exactly one rank.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "lsma/dynamics/explicit_dynamics.hpp"
#include "lsma/forces/linear_kernel.hpp"
#include "lsma/forces/node_frame_forces.hpp"
#include "lsma/fracture/break_pass.hpp"
#include "lsma/fracture/strength.hpp"
#include "lsma/io/deck.hpp"
#include "lsma/parallel/local_lattice.hpp"
#include "lsma/parallel/partition.hpp"
#include "lsma/run/problem.hpp"

namespace lsma {
namespace {

struct Case {
  std::string deck;
  std::vector<std::string> overrides;
};

std::vector<Case> cases() {
  const std::string dir = std::string(LSMA_SOURCE_DIR) + "/examples/";
  return {{dir + "step_load/step_load.toml", {}},
          {dir + "step_load/step_load.toml", {"model.element=\"opt\""}},
          {dir + "step_load/step_load.toml", {"model.element=\"cst\""}},
          {dir + "compact_tension/ct.toml", {}}};
}

std::vector<RankPart> parts_of(const Problem& p, int ranks) {
  const auto& s = p.lattice.springs;
  const int n = p.lattice.n_nodes();
  const std::vector<int> part = partition_points(point_graph(n, s.i, s.j), ranks);
  const PointGraph needs = point_graph(n, s.i, s.j, p.mesh.tri);
  std::vector<RankPart> out;
  for (int r = 0; r < ranks; ++r)
    out.push_back(rank_part(needs, s.i, s.j, p.mesh.tri, part, ranks, r));
  return out;
}

// A displacement of the size of a small strain, random at every DOF.
void displace(Lattice& lat, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> d(-1e-5, 1e-5);
  for (int a = 0; a < lat.n_nodes(); ++a) {
    lat.nodes.u[a] = d(rng);
    lat.nodes.v[a] = d(rng);
    lat.nodes.phi[a] = lat.has_rotation() ? 100 * d(rng) : 0.0;
  }
}

using Forces = std::array<std::vector<double>, 3>;
using Kernel = std::function<void(const Lattice&, Forces&)>;

Forces forces_of(const Lattice& lat, const Kernel& kernel) {
  Forces f;
  for (auto& a : f) a.assign(lat.n_nodes(), 0.0);
  kernel(lat, f);
  return f;
}

std::vector<std::pair<std::string, Kernel>> kernels() {
  auto linear = [](KernelInstructions ins) {
    return [ins](const Lattice& lat, Forces& f) {
      SpringForceKernel k(ins);
      const auto& nd = lat.nodes;
      k.compute(lat, nd.u.data(), nd.v.data(), nd.phi.data(), f[0].data(), f[1].data(),
                f[2].data());
    };
  };
  auto frames = [](const Lattice& lat, Forces& f) {
    NodeFrameForceKernel k(NodeFrame::chords);
    const auto& nd = lat.nodes;
    k.compute(lat, nd.u.data(), nd.v.data(), nd.phi.data(), f[0].data(), f[1].data(), f[2].data());
  };
  return {{"linear best", linear(KernelInstructions::best)},
          {"linear avx2 node loop", linear(KernelInstructions::avx2_node_loop)},
          {"linear sse2", linear(KernelInstructions::sse2)},
          {"node frames (chords)", frames}};
}

TEST(LocalLattice, OwnedForcesAreTheWholeLatticesBitForBit) {
  for (const Case& c : cases()) {
    Problem p = build_problem(read_deck(c.deck, c.overrides));
    displace(p.lattice, 17);
    for (const auto& [name, kernel] : kernels()) {
      if (name == "node frames (chords)" && !p.lattice.has_rotation()) continue;
      const Forces global = forces_of(p.lattice, kernel);
      for (int ranks : {2, 3}) {
        long compared = 0;
        for (const RankPart& part : parts_of(p, ranks)) {
          const Lattice lat = local_lattice(p.lattice, part);
          ASSERT_EQ(lat.n_nodes(), static_cast<int>(part.local.size()));
          ASSERT_EQ(lat.n_springs(), static_cast<int>(part.springs.size()));
          const Forces local = forces_of(lat, kernel);
          for (int a : part.owned) {
            const int l = part.local_index(a);
            for (int k = 0; k < 3; ++k)
              ASSERT_EQ(std::bit_cast<std::uint64_t>(local[k][l]),
                        std::bit_cast<std::uint64_t>(global[k][a]))
                  << c.deck << " " << (c.overrides.empty() ? "" : c.overrides[0]) << ", " << name
                  << ", " << ranks << " ranks, rank " << part.rank << ", point " << a << ", DOF "
                  << k << ": " << local[k][l] << " vs " << global[k][a];
            ++compared;
          }
        }
        EXPECT_EQ(compared, p.lattice.n_nodes());  // every point, on exactly one rank
      }
    }
  }
}

// The test's own check that the comparison can fail: a ghost's force, which lacks the springs
// the rank does not evaluate, is not the whole lattice's.
TEST(LocalLattice, AGhostsForceLacksItsOtherSprings) {
  Problem p = build_problem(read_deck(cases()[0].deck));
  displace(p.lattice, 5);
  const Kernel kernel = kernels()[0].second;
  const Forces global = forces_of(p.lattice, kernel);
  const RankPart part = parts_of(p, 2)[0];
  const Forces local = forces_of(local_lattice(p.lattice, part), kernel);
  ASSERT_FALSE(part.ghosts.empty());
  int differ = 0;
  for (int a : part.ghosts) differ += local[1][part.local_index(a)] != global[1][a] ? 1 : 0;
  EXPECT_EQ(differ, static_cast<int>(part.ghosts.size()));
}

TEST(LocalLattice, LoadsAndMotionsKeepTheirOrderOnTheirOwners) {
  for (const Case& c : cases()) {
    const Problem p = build_problem(read_deck(c.deck, c.overrides));
    const int n = p.lattice.n_nodes(), nd = p.lattice.dofs_per_node;
    const auto driven = ExplicitDynamics::driven_dofs(n, nd, p.motions);
    const auto loaded = ExplicitDynamics::loaded_dofs(n, nd, p.timed_loads);
    for (int ranks : {2, 3}) {
      std::vector<int> seen_driven(driven.size(), 0), seen_loaded(loaded.size(), 0);
      for (const RankPart& part : parts_of(p, ranks)) {
        const auto motions = local_motions(p.motions, part);
        const auto loads = local_loads(p.timed_loads, part);
        ASSERT_EQ(motions.size(), p.motions.size());
        ASSERT_EQ(loads.size(), p.timed_loads.size());
        const int n_local = static_cast<int>(part.local.size());
        // Each rank's list, mapped to global ids, is the global list's owned entries in order.
        auto check = [&](const std::vector<std::pair<int, int>>& global_list,
                         const std::vector<std::pair<int, int>>& local_list,
                         std::vector<int>& seen) {
          std::vector<std::pair<int, int>> expected;
          for (const auto& [a, k] : global_list)
            if (std::binary_search(part.owned.begin(), part.owned.end(), a))
              expected.emplace_back(a, k);
          std::vector<std::pair<int, int>> mapped;
          for (const auto& [l, k] : local_list) mapped.emplace_back(part.local[l], k);
          EXPECT_EQ(mapped, expected) << c.deck << ", rank " << part.rank << " of " << ranks;
          for (std::size_t r = 0; r < global_list.size(); ++r)
            if (std::find(mapped.begin(), mapped.end(), global_list[r]) != mapped.end()) ++seen[r];
        };
        check(driven, ExplicitDynamics::driven_dofs(n_local, nd, motions), seen_driven);
        check(loaded, ExplicitDynamics::loaded_dofs(n_local, nd, loads), seen_loaded);
        // A load's entries keep their values.
        for (std::size_t l = 0; l < loads.size(); ++l)
          for (std::size_t k = 0; k < loads[l].node.size(); ++k) {
            const int a = part.local[loads[l].node[k]];
            const auto& g = p.timed_loads[l];
            const auto at = std::find(g.node.begin(), g.node.end(), a) - g.node.begin();
            EXPECT_EQ(loads[l].fy[k], g.fy[at]);
            EXPECT_EQ(loads[l].fx[k], g.fx[at]);
          }
      }
      for (int s : seen_driven) EXPECT_EQ(s, 1);
      for (int s : seen_loaded) EXPECT_EQ(s, 1);
      EXPECT_FALSE(driven.empty());
    }
  }
}

// The break pass of the distributed step (docs/parallel.md, "Fracture"): each rank runs the
// unchanged pass over its local lattice and mesh and keeps the springs it decides; merged in
// increasing id, these are the whole pass's breaks, with the same strains and thresholds to the
// bit, for both strain measures, with lsma's phi and with cst's triangle rotations.
TEST(LocalLattice, DecidedBreaksMergeIntoTheWholePassesBreaks) {
  const std::string deck = std::string(LSMA_SOURCE_DIR) + "/examples/compact_tension/ct.toml";
  for (const std::vector<std::string>& overrides :
       {std::vector<std::string>{},
        {"fracture.measure=\"principal\""},
        {"fracture.measure=\"principal\"", "model.element=\"cst\""}}) {
    Problem p = build_problem(read_deck(deck, overrides));
    const FractureOptions fo = fracture_options(p);
    const std::vector<double> critical = spring_critical_strains(p.lattice, fo.strength);
    // Displacements of a few critical strains over a spring, so that some springs break and
    // some do not.
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> d(-2e-6, 2e-6);
    for (int a = 0; a < p.lattice.n_nodes(); ++a) {
      p.lattice.nodes.u[a] = d(rng);
      p.lattice.nodes.v[a] = d(rng);
      p.lattice.nodes.phi[a] = p.lattice.has_rotation() ? 1e3 * d(rng) : 0.0;
    }
    Lattice whole = p.lattice;
    std::vector<BreakEvent> expected;
    BreakPass(whole, p.mesh, critical, fo.measure)
        .run(whole, whole.nodes.u.data(), whole.nodes.v.data(), whole.nodes.phi.data(), 1.0, 1,
             expected);
    ASSERT_GT(expected.size(), 0u);
    const long breakable = std::count_if(critical.begin(), critical.end(),
                                         [](double c) { return c > 0 && c < 1e300; });
    ASSERT_LT(static_cast<long>(expected.size()), breakable);
    for (int ranks : {2, 3}) {
      std::vector<BreakEvent> merged;
      for (const RankPart& part : parts_of(p, ranks)) {
        Lattice lat = local_lattice(p.lattice, part);
        std::vector<BreakEvent> log;
        BreakPass(lat, local_mesh(p.mesh, part), local_spring_values(critical, part), fo.measure)
            .run(lat, lat.nodes.u.data(), lat.nodes.v.data(), lat.nodes.phi.data(), 1.0, 1, log);
        for (BreakEvent e : log) {
          e.spring = part.springs[e.spring];
          if (std::binary_search(part.decided_springs.begin(), part.decided_springs.end(),
                                 e.spring))
            merged.push_back(e);
        }
      }
      std::sort(merged.begin(), merged.end(),
                [](const BreakEvent& a, const BreakEvent& b) { return a.spring < b.spring; });
      ASSERT_EQ(merged.size(), expected.size()) << ranks << " ranks";
      for (std::size_t k = 0; k < merged.size(); ++k) {
        EXPECT_EQ(merged[k].spring, expected[k].spring);
        EXPECT_EQ(std::bit_cast<std::uint64_t>(merged[k].strain),
                  std::bit_cast<std::uint64_t>(expected[k].strain));
        EXPECT_EQ(merged[k].threshold, expected[k].threshold);
        EXPECT_EQ(merged[k].x, expected[k].x);
        EXPECT_EQ(merged[k].y, expected[k].y);
        EXPECT_EQ(merged[k].mode, expected[k].mode);
      }
    }
  }
}

}  // namespace
}  // namespace lsma

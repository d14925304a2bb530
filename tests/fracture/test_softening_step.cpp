// The shortcuts of the softening fracture step decide nothing: the softening update's batches
// (fracture/softening.cpp: SSE2 lanes, a history of +inf for the triangles it leaves alone)
// leave every history and damage where the plain rule kappa = max(kappa, eps_eq) puts them, the
// node-frame forces at a subset of nodes are the whole pass's (forces/node_frame_forces.hpp),
// and a step whose only change is damage leaves the forces a whole evaluation gives after it
// (dynamics/explicit_dynamics.cpp).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "../support/scenes.hpp"
#include "lsma/dynamics/explicit_dynamics.hpp"
#include "lsma/forces/node_frame_forces.hpp"
#include "lsma/fracture/fracture.hpp"
#include "lsma/fracture/softening.hpp"
#include "lsma/mapping/element_blocks.hpp"

namespace lsma {
namespace {

constexpr double E = 30e9, nu = 0.2, f_t = 3e6, G_F = 100.0;
constexpr double eps_0 = f_t / E, h = 0.01;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A concrete plate of nx x ny cells of h, lsma, plane stress; `more` follows its tables.
std::string concrete_deck(int nx, int ny, bool softening, const std::string& more = "") {
  std::string t = test::plate_deck({.model = ElementModel::lsma,
                                    .plane = PlaneState::stress,
                                    .thickness = 0.01,
                                    .material = {"concrete", E, nu, 2400, 0},
                                    .lx = nx * h,
                                    .ly = ny * h,
                                    .nx = nx,
                                    .ny = ny,
                                    .diagonal = DiagonalPattern::one_way});
  if (softening) {
    t.insert(t.find("[mesh]"), "tensile_strength = " + test::deck_number(f_t) +
                                   "\nfracture_energy = " + test::deck_number(G_F) + "\n");
    t += "[fracture]\ncontact = true\n";
  }
  return t + more;
}

// Histories set by one field, then updated at others: some triangles below their history by
// far, some by a hair (1e-13 relative, and exactly at it), some above, some compressed hard
// with a tiny history, a quarter of the plate at rest (no displacement: G = 0 exactly), and
// every seventh triangle skipped (released). The update's histories and damage must be the
// plain rule's, evaluated here with the public eps_eq and omega(kappa), for both measures, in
// a field with shear and in a pure stretch (G12 = 0). On 1 thread the share of 600 triangles
// ends in a batch of 24; on 7 threads the shares of 85 and 86 end in batches of 21 and 22,
// whose odd last triangle takes the scalar code instead of an SSE2 lane.
void update_follows_the_plain_rule(SofteningMeasure measure, double shear) {
  Problem p = test::scene(concrete_deck(30, 10, false));
  add_element_blocks(p.mesh, p.fe, p.lattice);
  const auto& nd = p.lattice.nodes;
  const int n = nd.size(), nt = p.mesh.n_tris();
  SofteningLaw law{"concrete", E, f_t, G_F};
  law.measure = measure;
  law.poisson_ratio = nu;
  const std::vector<SofteningLaw> laws = {law};
  TriangleSoftening soft(p.lattice.elements, nd, p.mesh.tri_region, laws);
  std::vector<std::uint8_t> skip(nt, 0);
  for (int e = 0; e < nt; e += 7) skip[e] = 1;
  std::vector<double> u(n), v(n);
  auto field = [&](double scale, double wobble) {
    for (int a = 0; a < n; ++a) {
      const double x = nd.x0[a], y = nd.y0[a];
      const double s = x < 0.075 ? 0.0 : scale * (1 + wobble * std::sin(97 * x + 61 * y));
      u[a] = s * (eps_0 * x + shear * 0.3 * eps_0 * y * std::cos(40 * x));
      v[a] = -nu * s * eps_0 * y + shear * 0.2 * s * eps_0 * x * std::sin(30 * y);
    }
  };
  field(0.9, 0.0);
  std::vector<DamageStep> grown;
  soft.update(u.data(), v.data(), skip, grown);
  // the next fields: the same (nothing grows), 1 + 1e-13 (everything by a hair), a wobble
  // of +-1e-13 and of +-30 % around it, a hard compression, and past the onset
  struct Case {
    double scale, wobble;
  };
  for (const Case c : {Case{0.9, 0.0}, Case{0.9 * (1 + 1e-13), 0.0}, Case{0.9, 1e-13},
                       Case{0.9, 0.3}, Case{-40.0, 0.5}, Case{1.6, 0.2}, Case{1.2, 0.4}}) {
    SCOPED_TRACE(c.scale);
    SCOPED_TRACE(c.wobble);
    std::vector<double> kappa(nt), omega(nt);
    for (int e = 0; e < nt; ++e) kappa[e] = soft.history(e), omega[e] = soft.damage(e);
    field(c.scale, c.wobble);
    grown.clear();
    soft.update(u.data(), v.data(), skip, grown);
    int raised = 0, kept = 0, resting = 0;
    std::size_t next = 0;
    for (int e = 0; e < nt; ++e) {
      const double eq = soft.equivalent_strain(e, u.data(), v.data());
      const bool raise = !skip[e] && omega[e] < 1.0 && eq > kappa[e];
      if (eq == 0.0 && kappa[e] == 0.0) ++resting;
      if (kappa[e] > 0) raise ? ++raised : ++kept;  // (a history of 0: never stretched)
      ASSERT_TRUE(same_bits(soft.history(e), raise ? eq : kappa[e])) << e;
      // damage: the law's omega(kappa) once past the onset, and a step listed where it grew
      const double w = soft.band_width(e) > 0
                           ? std::max(omega[e], TriangleSoftening::damage_of(
                                                    soft.history(e), eps_0,
                                                    2 * G_F / (f_t * soft.band_width(e))))
                           : 0.0;
      ASSERT_TRUE(same_bits(soft.damage(e), w)) << e;
      if (w > omega[e]) {
        ASSERT_LT(next, grown.size());
        EXPECT_EQ(grown[next].triangle, e);
        EXPECT_EQ(grown[next].before, omega[e]);
        EXPECT_EQ(grown[next++].after, w);
      }
    }
    EXPECT_EQ(next, grown.size());
    // every case but the first three mixes raised and kept histories
    if (c.scale == 0.9 && c.wobble == 0.0) {
      EXPECT_EQ(raised, 0);
    }
    if (c.scale > 0.9 && c.wobble == 0.0) {
      // (Rankine: a history whose a tr G + b g1 nearly cancels may not move by a hair)
      EXPECT_LE(kept, measure == SofteningMeasure::rankine ? nt / 100 : 0);
    }
    if (c.wobble >= 0.2) {
      EXPECT_GT(raised * kept, 0);
    }
    EXPECT_GT(resting, nt / 5);  // the quarter at rest (and, for Rankine, compressed ones)
  }
}

// The plain-rule test in a field with shear and in a pure stretch, on 1 and 7 threads.
void plain_rule_on_threads(SofteningMeasure measure) {
  const int before = omp_get_max_threads();
  for (double shear : {1.0, 0.0})
    for (int threads : {1, 7}) {
      SCOPED_TRACE(shear);
      SCOPED_TRACE(threads);
      omp_set_num_threads(threads);
      update_follows_the_plain_rule(measure, shear);
    }
  omp_set_num_threads(before);
}

TEST(SofteningStep, TheUpdateLeavesEveryHistoryWhereThePlainRulePutsIt) {
  plain_rule_on_threads(SofteningMeasure::principal_strain);
}

TEST(SofteningStep, TheRankineUpdateLeavesEveryHistoryWhereThePlainRulePutsIt) {
  plain_rule_on_threads(SofteningMeasure::rankine);
}

// A deck in the crack band's state: stretched at 0.6 eps_0, a column of cells at 1.5 eps_0,
// held at its left and right edges; stepped with the chord-frame forces, as `lsma run` steps it.
std::string band_deck(int nx, int ny) {
  const double l = nx * h, opening = 0.9 * eps_0 * h;
  return concrete_deck(nx, ny, true,
                       "[sets.corner]\nnearest = [0.0, 0.0]\n"
                       "[[support]]\nset = \"left\"\nfix = [\"u\"]\n"
                       "[[support]]\nset = \"right\"\nu = " +
                           test::deck_number(0.6 * eps_0 * l + opening) +
                           "\n[[support]]\nset = \"corner\"\nfix = [\"v\"]\n"
                           "[analysis]\ntype = \"dynamic\"\nend_time = 1.0\n");
}

struct BandRun {
  Problem p;
  std::optional<Fracture> fracture;
  std::optional<ExplicitDynamics> sim;

  BandRun(int nx, int ny) : p(test::scene(band_deck(nx, ny))) {
    const double l = nx * h, eps = 0.6 * eps_0, xb = h * (nx / 2), opening = 0.9 * eps_0 * h;
    add_element_blocks(p.mesh, p.fe, p.lattice);
    auto& nd = p.lattice.nodes;
    for (int a = 0; a < nd.size(); ++a) {
      const double x = nd.x0[a], y = nd.y0[a];
      nd.u[a] = eps * x + opening * std::clamp((x - xb) / h, 0.0, 1.0) +
                1e-7 * std::sin(M_PI * x / l) * std::cos(23 * y);
      nd.v[a] = -nu * eps * y;
      nd.phi[a] = 0;
    }
    FractureOptions fo;
    fo.contact = true;
    for (const Material& m : p.fe.region_material) {
      fo.strength.critical_strain_by_region.push_back(m.critical_strain);
      fo.softening_by_region.push_back({m.name, m.E, m.tensile_strength, m.fracture_energy});
    }
    fracture.emplace(p.lattice, p.mesh, fo);
    DynamicsOptions options;
    options.fracture = &*fracture;
    options.forces = SpringForceModel::node_frame;
    options.frame = NodeFrame::chords;
    sim.emplace(p.lattice, p.timed_loads, p.motions, options);
  }
};

TEST(SofteningStep, ForcesAtSomeNodesAreTheWholePassesBits) {
  BandRun run(12, 6);
  const Lattice& lat = run.p.lattice;
  const auto& nd = lat.nodes;
  const int n = lat.n_nodes();
  for (int k = 0; k < 5; ++k) run.sim->step();  // damaged: weighted chords
  ASSERT_FALSE(lat.springs.frame_weight.empty());
  NodeFrameForceKernel kernel(NodeFrame::chords);
  std::vector<double> fu(n), fv(n), fp(n), gu(n, 7.0), gv(n, 7.0), gp(n, 7.0);
  kernel.compute(lat, nd.u.data(), nd.v.data(), nd.phi.data(), fu.data(), fv.data(), fp.data());
  std::vector<int> some;
  for (int a = 0; a < n; a += 3) some.push_back(a);
  kernel.compute_at(lat, some, nd.u.data(), nd.v.data(), nd.phi.data(), gu.data(), gv.data(),
                    gp.data());
  for (int a = 0; a < n; ++a) {
    const bool listed = a % 3 == 0;
    EXPECT_TRUE(same_bits(gu[a], listed ? fu[a] : 7.0)) << a;
    EXPECT_TRUE(same_bits(gv[a], listed ? fv[a] : 7.0)) << a;
    EXPECT_TRUE(same_bits(gp[a], listed ? fp[a] : 7.0)) << a;
  }
}

// After each step whose change is damage alone, the step's forces are updated at the damaged
// triangles' nodes only: they must be, bit for bit, a whole evaluation at the new state. And
// the step's damage must have been measured (the band softens in most steps).
TEST(SofteningStep, AfterADamageStepTheForcesAreAWholeEvaluationAtTheNewState) {
  BandRun run(16, 6);
  const Lattice& lat = run.p.lattice;
  const auto& nd = lat.nodes;
  const int n = lat.n_nodes();
  NodeFrameForceKernel kernel(NodeFrame::chords);
  std::vector<double> fu(n), fv(n), fp(n);
  int damage_steps = 0;
  for (int k = 0; k < 100; ++k) {
    run.sim->step();
    if (run.fracture->last_damaged().empty()) continue;
    ASSERT_EQ(run.fracture->last_broken(), 0);
    ++damage_steps;
    kernel.compute(lat, nd.u.data(), nd.v.data(), nd.phi.data(), fu.data(), fv.data(), fp.data());
    for (int a = 0; a < n; ++a) {
      ASSERT_TRUE(same_bits(run.sim->internal_force(0)[a], fu[a])) << k << " " << a;
      ASSERT_TRUE(same_bits(run.sim->internal_force(1)[a], fv[a])) << k << " " << a;
      ASSERT_TRUE(same_bits(run.sim->internal_force(2)[a], fp[a])) << k << " " << a;
    }
  }
  EXPECT_GE(damage_steps, 5);
  EXPECT_GT(run.sim->energy().softening_dissipation, 0.0);
}

}  // namespace
}  // namespace lsma

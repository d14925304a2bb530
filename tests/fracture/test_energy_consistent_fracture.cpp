// Fracture runs whose ledger must check itself (dynamics/ledger_check.hpp): the compact
// tension deck at the paper's three rates, a Brazilian disc squeezed until it breaks up and a
// block crushed between plates, all with the contact of broken springs on. Before the contact
// started from zero energy at release (fracture/contact.hpp) and the ledger took the
// co-rotated triangles' energy for the node-frame forces, each of these ran its fracture term
// backwards (by up to 2.4 J in the block) and let the kinetic energy exceed the work.
#include <gtest/gtest.h>
#include <omp.h>

#include <string>

#include "lsma/io/deck.hpp"
#include "lsma/run/dynamic_run.hpp"
#include "lsma/run/problem.hpp"

namespace lsma {
namespace {

// Runs a deck (no files) on one thread and checks the ledger's rules and that the run
// really fractured, with contact at work.
DynamicRunResult run_and_check(Deck deck, int min_broken) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  Problem p = build_problem(deck);
  const DynamicRunResult r = run_dynamic(p, "", {});
  omp_set_num_threads(threads);
  EXPECT_TRUE(r.ledger_check.ok()) << r.ledger_check.violations_text();
  EXPECT_GT(r.ledger_check.rows(), 20);
  EXPECT_GE(static_cast<int>(r.breaks.size()), min_broken);
  EXPECT_GT(r.energy.fracture_dissipation, 0);
  EXPECT_LT(r.energy.fracture_dissipation, r.energy.external_work);
  return r;
}

TEST(EnergyConsistentFracture, CompactTensionDeckAtTheThreeRatesKeepsItsLedger) {
  for (double v : {0.304, 1.375, 3.318}) {
    SCOPED_TRACE("v = " + std::to_string(v));
    Deck d = read_deck(LSMA_SOURCE_DIR "/examples/compact_tension/ct.toml");
    ASSERT_TRUE(d.fracture && d.fracture->contact);
    d.motions.at(0).value = v;
    d.analysis.dynamic.end_time = 0.6e-3 / v + 50e-6;  // the study's end time
    run_and_check(d, 60);
  }
}

TEST(EnergyConsistentFracture, BrazilianDiscSqueezedUntilItBreaksUpKeepsItsLedger) {
  for (double v : {2.0, 0.5}) {
    SCOPED_TRACE("v = " + std::to_string(v));
    Deck d = read_deck(LSMA_SOURCE_DIR "/examples/brazilian_disc/disc.toml");
    d.motions.at(0).value = -v;
    d.analysis.dynamic.end_time = 0.6e-3 / v;
    run_and_check(d, 1000);  // of 4759 springs: it breaks up
  }
}

TEST(EnergyConsistentFracture, BlockCrushedBetweenPlatesKeepsItsLedger) {
  run_and_check(read_deck(LSMA_SOURCE_DIR "/examples/crushed_block/block.toml"), 500);
}

}  // namespace
}  // namespace lsma

// The ledger's self-check (dynamics/ledger_check.hpp) on ledgers made by hand: each rule
// fires on the wrong-way term it names, and only on it.
#include <gtest/gtest.h>

#include "../support/scenes.hpp"
#include "lsma/dynamics/ledger_check.hpp"
#include "lsma/run/dynamic_run.hpp"

namespace lsma {
namespace {

// A ledger that closes: work W split into kinetic, elastic and fracture terms.
EnergyLedger closed(double t, double W, double fracture) {
  EnergyLedger e;
  e.time = t;
  e.external_work = W;
  e.fracture_dissipation = fracture;
  e.elastic = 0.3 * (W - fracture);
  e.kinetic_translational = 0.7 * (W - fracture);
  return e;
}

const LedgerInvariant& rule(const LedgerCheck& c, const std::string& name) {
  for (const auto& r : c.invariants())
    if (r.name == name) return r;
  throw std::runtime_error("no rule " + name);
}

TEST(LedgerCheck, AClosedLedgerWithGrowingTermsPassesEveryRule) {
  LedgerCheck c;
  for (int k = 0; k <= 10; ++k) c.observe(closed(k * 1e-3, 2.0 * k, 0.1 * k));
  EXPECT_TRUE(c.ok());
  EXPECT_EQ(c.rows(), 11);
  EXPECT_DOUBLE_EQ(c.scale(), 20.0);
  EXPECT_EQ(c.violations_text(), "");
}

TEST(LedgerCheck, EachWrongWayTermFailsItsOwnRule) {
  {  // fracture dissipation drops by 1e-6 of the work
    LedgerCheck c;
    c.observe(closed(0, 0, 0));
    c.observe(closed(1, 10, 1.0));
    EnergyLedger e = closed(2, 10, 1.0 - 1e-5);
    c.observe(e);
    EXPECT_FALSE(c.ok());
    EXPECT_EQ(rule(c, "fracture_never_decreases").violations, 1);
    EXPECT_DOUBLE_EQ(rule(c, "fracture_never_decreases").first_violation_time, 2);
    EXPECT_NEAR(rule(c, "fracture_never_decreases").first_violation_value, 1e-6, 1e-12);
    EXPECT_EQ(rule(c, "balance_within_1_percent").violations, 0);
    EXPECT_NE(c.violations_text().find("fracture_never_decreases"), std::string::npos);
  }
  {  // negative elastic energy, the balance kept closed by the kinetic term
    LedgerCheck c;
    EnergyLedger e = closed(1, 10, 0);
    e.elastic = -1e-6;
    e.kinetic_translational = 10 + 1e-6;
    c.observe(e);
    EXPECT_EQ(rule(c, "elastic_never_negative").violations, 1);
    EXPECT_EQ(rule(c, "kinetic_within_work").violations, 1);
    EXPECT_EQ(rule(c, "balance_within_1_percent").violations, 0);
  }
  {  // a balance off by 2 % of the work, every term the right way
    LedgerCheck c;
    EnergyLedger e = closed(1, 10, 1);
    e.elastic -= 0.2;
    c.observe(e);
    EXPECT_EQ(rule(c, "balance_within_1_percent").violations, 1);
    EXPECT_NEAR(rule(c, "balance_within_1_percent").worst, 0.02, 1e-12);
    EXPECT_EQ(rule(c, "fracture_never_decreases").violations, 0);
    EXPECT_EQ(rule(c, "elastic_never_negative").violations, 0);
    EXPECT_EQ(rule(c, "kinetic_within_work").violations, 0);
  }
}

TEST(LedgerCheck, InitialEnergyCountsAsWorkForTheKineticBound) {
  LedgerCheck c;
  EnergyLedger e;  // a body launched with 5 J and nothing else
  e.kinetic_translational = 5;
  e.initial_total = 5;
  c.observe(e);
  e.time = 1;
  e.kinetic_translational = 4;
  e.elastic = 1;
  c.observe(e);
  EXPECT_TRUE(c.ok());
  e.kinetic_translational = 5.1;  // more than it ever had
  e.elastic = 0;
  c.observe(e);
  EXPECT_EQ(rule(c, "kinetic_within_work").violations, 1);
}

}  // namespace
}  // namespace lsma

namespace lsma {
namespace {

// A plate pulled by a velocity that ramps up from rest, checked at every step: the reaction
// at t = 0 must carry the ramp's acceleration, or after the first step the driven points'
// kinetic energy is twice the work the trapezoid books (kinetic_within_work fails by 0.585 W
// and the balance by 0.8 W at step 1 without it).
TEST(LedgerCheck, ARampedVelocityDriveKeepsTheLedgerFromTheFirstStep) {
  const std::string deck =
      "[model]\nelement = \"lsma\"\nthickness = 0.01\n"
      "[[material]]\nE = 70e9\nnu = 0.3\ndensity = 2700\n"
      "[mesh]\nkind = \"rectangle\"\nsize = [0.1, 0.05]\ncells = [10, 5]\n"
      "[sets.corner]\nnearest = [0.0, 0.0]\n"
      "[[support]]\nset = \"left\"\nfix = [\"u\"]\n"
      "[[support]]\nset = \"corner\"\nfix = [\"v\"]\n"
      "[[motion]]\nset = \"right\"\ndof = \"u\"\nvalue = 1.0\n"
      "time = { kind = \"ramp\", t0 = 0.0, t1 = 2e-5 }\n"
      "[analysis]\ntype = \"dynamic\"\nend_time = 2e-5\n"
      "[output]\ncsv_interval = 1\nvtu = false\n";
  Problem p = test::scene(deck);
  const DynamicRunResult r = run_dynamic(p, "", {});
  EXPECT_GT(r.ledger_check.rows(), 20);
  EXPECT_TRUE(r.ledger_check.ok()) << r.ledger_check.violations_text();
}

}  // namespace
}  // namespace lsma

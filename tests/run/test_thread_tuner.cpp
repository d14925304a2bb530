// The thread count chosen as a run goes (run/thread_tuner.hpp): with a clock that the test
// drives, the tuner settles on the count whose steps take less time, comes back to trial and
// follows a change of the machine's load; and a run whose count changes every few steps
// writes the files of a run on one thread, byte for byte (every result is the same bits for
// any thread count, so a switch changes only the speed).
#include <gtest/gtest.h>
#include <omp.h>

#include <filesystem>
#include <string>

#include "../support/cli_process.hpp"
#include "lsma/io/deck.hpp"
#include "lsma/run/dynamic_run.hpp"
#include "lsma/run/problem.hpp"
#include "lsma/run/thread_tuner.hpp"

namespace lsma {
namespace {

namespace fs = std::filesystem;

// A clock that advances by the cost of a step at the tuner's thread count: the test's model of
// a machine on which one thread takes `one` seconds a step and N threads take `all`.
struct ModelMachine {
  double now = 0, one = 0, all = 0;
  int threads = 1;
  double step() { return now += threads == 1 ? one : all; }
};

// Steps `steps` steps; returns the fraction of them taken on one thread.
double run_steps(ThreadTuner& tuner, ModelMachine& m, long steps) {
  long on_one = 0;
  for (long k = 0; k < steps; ++k) {
    tuner.before_step();
    m.threads = tuner.threads();
    EXPECT_EQ(omp_get_max_threads(), tuner.threads());  // the count is OpenMP's
    m.step();
    tuner.after_step();
    on_one += m.threads == 1 ? 1 : 0;
  }
  return static_cast<double>(on_one) / static_cast<double>(steps);
}

class ThreadTunerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    saved_ = omp_get_max_threads();
    omp_set_num_threads(2);  // the run's N
  }
  void TearDown() override {
    omp_set_num_threads(saved_);
    set_thread_tuning(true);
  }
  int saved_ = 1;
};

TEST_F(ThreadTunerTest, SettlesOnTheFasterCountAndFollowsTheLoad) {
  ModelMachine m;
  ThreadTuner tuner(2, [&m] { return m.now; });
  ASSERT_TRUE(tuner.active());
  // Small steps (as at 1e4 points beside a busy process): one thread is faster. The windows
  // grow until one lasts 10 ms, then the trials choose one thread.
  m.one = 150e-6, m.all = 330e-6;
  const double early = run_steps(tuner, m, 20000);
  EXPECT_EQ(tuner.threads(), 1);
  const double late = run_steps(tuner, m, 200000);
  EXPECT_GT(late, 0.95);  // only the trials' N-thread windows are slower
  EXPECT_GT(late, early);
  // The load goes away and the lattice is large: N threads are faster, and the next trial
  // finds it.
  m.one = 6e-3, m.all = 3.5e-3;
  run_steps(tuner, m, 20000);
  EXPECT_EQ(tuner.threads(), 2);
  EXPECT_LT(run_steps(tuner, m, 20000), 0.05);
  EXPECT_GT(tuner.seconds_one(), 0);
  EXPECT_GT(tuner.seconds_max(), 0);
}

TEST_F(ThreadTunerTest, IsOffForOneThreadOrWhenFixed) {
  ModelMachine m;
  ThreadTuner single(1, [&m] { return m.now; });
  EXPECT_FALSE(single.active());
  set_thread_tuning(false);
  omp_set_num_threads(2);
  ThreadTuner fixed(2, [&m] { return m.now; });
  EXPECT_FALSE(fixed.active());
  m.one = 1e-6, m.all = 1.0;  // N threads hopeless: still N, as asked
  run_steps(fixed, m, 1000);
  EXPECT_EQ(fixed.threads(), 2);
  EXPECT_EQ(omp_get_max_threads(), 2);
}

TEST_F(ThreadTunerTest, PauseGivesTheCountBack) {
  ModelMachine m;
  omp_set_num_threads(2);
  {
    ThreadTuner tuner(2, [&m] { return m.now; });
    m.one = 150e-6, m.all = 330e-6;
    run_steps(tuner, m, 20000);
    ASSERT_EQ(tuner.threads(), 1);
    EXPECT_EQ(omp_get_max_threads(), 1);
    tuner.pause();
    EXPECT_EQ(omp_get_max_threads(), 2);
    tuner.before_step();
    EXPECT_EQ(omp_get_max_threads(), 1);
    tuner.after_step();
  }
  EXPECT_EQ(omp_get_max_threads(), 2);  // and so does the end of the run
}

// A run on two threads whose count the tuner switches again and again (a clock that makes
// each count look slow in turn) writes the one-thread run's files.
TEST_F(ThreadTunerTest, SwitchingCountsChangesNoByteOfTheRun) {
  const fs::path dir = fs::temp_directory_path() / ("lsma_tuner_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string deck =
      "[model]\nthickness = 0.025\n[[material]]\nE = 36e9\nnu = 0.18\ndensity = 2400.0\n"
      "critical_strain = 1.16e-4\n"
      "[mesh]\nkind = \"rectangle\"\nsize = [0.1, 0.05]\ncells = [40, 20]\n"
      "[sets.left]\nbox = [-0.001, -0.001, 0.001, 0.051]\n"
      "[sets.right]\nbox = [0.099, -0.001, 0.101, 0.051]\n"
      "[[support]]\nset = \"left\"\nfix = [\"u\", \"v\", \"phi\"]\n"
      "[[motion]]\nset = \"right\"\ndof = \"u\"\nkind = \"velocity\"\nvalue = 2.0\n"
      "[fracture]\nmeasure = \"normal\"\ncontact = true\n"
      "[analysis]\ntype = \"dynamic\"\nend_time = 6e-4\nmass_damping = 200.0\n"
      "[output]\ncsv_interval = 5\nvtu_interval = 400\n";
  auto run = [&](const fs::path& out, int threads) {
    omp_set_num_threads(threads);
    Problem p = build_problem(parse_deck(deck, (dir / "bar.toml").string()));
    return run_dynamic(p, out.string(), {});
  };
  const DynamicRunResult a = run(dir / "one", 1);
  // A clock under which the count that looks faster changes every 200 steps (two calls a
  // step): the trials follow it, and the run switches counts again and again.
  long calls = 0;
  set_tuner_clock([&calls] {
    static double now = 0;
    const int fast = (calls++ / 400) % 2 == 0 ? 1 : 2;
    return now += omp_get_max_threads() == fast ? 1e-3 : 3e-3;
  });
  const DynamicRunResult b = run(dir / "tuned", 2);
  set_tuner_clock({});
  ASSERT_GT(a.steps, 1500);
  ASSERT_GT(a.breaks.size(), 20u);
  EXPECT_EQ(a.breaks.size(), b.breaks.size());
  EXPECT_TRUE(b.thread_tuning);
  EXPECT_FALSE(a.thread_tuning);
  EXPECT_GT(b.seconds_one_thread, 0.25 * b.seconds_all_threads);  // both counts stepped
  EXPECT_GT(b.seconds_all_threads, 0.25 * b.seconds_one_thread);
  for (const char* f : {"timeseries.csv", "breaks.csv", "lattice.pvd", "frames/lattice_0000400.vtu",
                        "frames/springs_0000400.vtu"})
    EXPECT_TRUE(test::read_text(dir / "one" / f) == test::read_text(dir / "tuned" / f)) << f;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lsma

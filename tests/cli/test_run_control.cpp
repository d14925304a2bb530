// Run control of the lsma program (apps/lsma_main.cpp, run/run_control.hpp): --threads, the
// passive OpenMP wait policy it starts with when the user chose none, --set overrides as the
// program delivers them (the library tests check their messages in detail), and the progress
// line of a dynamic run when stderr is not a terminal (here: a file).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli_process.hpp"

namespace {

namespace fs = std::filesystem;
using lsma::test::CliResult;
using lsma::test::exit_status;
using lsma::test::quoted;
using lsma::test::read_text;
using lsma::test::write_text;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

class RunControl : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    root_ = fs::temp_directory_path() / ("lsma_runctl_test_" + std::to_string(::getpid()));
    dir_ = root_ / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }

  /// The program with `env` (arguments of env(1): "-u NAME", "NAME=value") set for it;
  /// stdout and stderr to files, so neither is a terminal.
  CliResult lsma(const std::string& args, const std::string& env = "") const {
    return lsma::test::run_program(LSMA_EXE, args, dir_, env);
  }

  fs::path deck(const std::string& text) const {
    const fs::path p = dir_ / "deck.toml";
    write_text(p, text);
    return p;
  }

  fs::path root_, dir_;
};

// A cantilever, 2 m x 0.5 m, clamped at the left, a total force down at the right end.
constexpr const char* cantilever = R"([[material]]
E = 2.0e11
nu = 0.3
[mesh]
kind = "rectangle"
size = [2.0, 0.5]
cells = [8, 2]
[[support]]
set = "left"
fix = ["u", "v", "phi"]
[[load]]
set = "right"
fy = -1.0e5
[[probe]]
name = "tip_v"
set = "right"
quantity = "v"
)";

nlohmann::json summary(const fs::path& out) {
  return nlohmann::json::parse(read_text(out / "summary.json"));
}

// --- --threads -----------------------------------------------------------------------

// ctest runs every test with OMP_NUM_THREADS=1: the option, not the environment, sets the team.
TEST_F(RunControl, ThreadsSetsTheOpenMpTeam) {
  const fs::path d = deck(cantilever);
  for (int n : {1, 3}) {
    const fs::path out = dir_ / ("out" + std::to_string(n));
    const CliResult r = lsma("run " + quoted(d.string()) + " --out " + quoted(out.string()) +
                                 " -q --threads " + std::to_string(n),
                             "OMP_NUM_THREADS=2");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(summary(out)["threads"], n);
  }
}

TEST_F(RunControl, BadThreadCountsAreRefusedInOneLine) {
  const fs::path d = deck(cantilever), out = dir_ / "out";
  for (const char* bad : {"0", "-2", "two", "2.5", "''", "99999999999"}) {
    const CliResult r =
        lsma("run " + quoted(d.string()) + " --out " + quoted(out.string()) + " --threads " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_EQ(r.err.rfind("--threads: `", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("is not an integer >= 1"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << bad;
  }
  const CliResult r = lsma("verify rotation --threads 0 --out " + quoted(out.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("--threads: `0`", 0), 0u) << r.err;
}

// --- the wait policy -----------------------------------------------------------------

// The spin count libgomp started with, from its own report (OMP_DISPLAY_ENV=verbose, printed
// by its start-up constructor): one entry per start of the runtime.
std::vector<std::string> spin_counts(const std::string& err) {
  std::vector<std::string> out;
  const std::regex re("GOMP_SPINCOUNT = '([0-9]+)'");
  for (auto it = std::sregex_iterator(err.begin(), err.end(), re); it != std::sregex_iterator();
       ++it)
    out.push_back((*it)[1].str());
  return out;
}

// Without a choice of the user the runtime that runs the deck starts passive (spin count 0):
// the process executes itself once, after libgomp's default start (300000).
TEST_F(RunControl, OpenMpStartsPassiveWhenTheUserChoseNoPolicy) {
  const fs::path d = deck(cantilever), out = dir_ / "out";
  const std::string args = "run " + quoted(d.string()) + " --out " + quoted(out.string()) + " -q";
  const CliResult r = lsma(args, "-u OMP_WAIT_POLICY -u GOMP_SPINCOUNT OMP_DISPLAY_ENV=verbose");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto spins = spin_counts(r.err);
  ASSERT_EQ(spins.size(), 2u) << r.err;
  EXPECT_EQ(spins[1], "0");
  EXPECT_EQ(summary(out)["wait_policy"], "passive (lsma's default)");
}

// A policy the user set is kept, and the program starts once.
TEST_F(RunControl, TheUsersWaitPolicyIsKept) {
  const fs::path d = deck(cantilever), out = dir_ / "out";
  const std::string args =
      "run " + quoted(d.string()) + " --out " + quoted(out.string()) + " --overwrite -q";
  const struct {
    const char* env;
    const char* spins;
    const char* policy;
  } cases[] = {
      {"-u GOMP_SPINCOUNT OMP_WAIT_POLICY=active", "30000000000", "OMP_WAIT_POLICY=active"},
      {"-u OMP_WAIT_POLICY GOMP_SPINCOUNT=1234", "1234", "GOMP_SPINCOUNT=1234"}};
  for (const auto& c : cases) {
    const CliResult r = lsma(args, std::string(c.env) + " OMP_DISPLAY_ENV=verbose");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(spin_counts(r.err), std::vector<std::string>{c.spins}) << c.env << "\n" << r.err;
    EXPECT_EQ(summary(out)["wait_policy"], c.policy);
  }
}

// --- --set -----------------------------------------------------------------------------

// A cantilever's tip deflection is linear in 1/E (load, geometry and nu fixed): an override
// of E by a factor 4 divides it by 4, and the override is echoed in summary.json. Given
// before the deck, the option takes one value, not the deck's path.
TEST_F(RunControl, SetOverridesTheDeckAndIsEchoed) {
  const fs::path d = deck(cantilever), base = dir_ / "base", stiff = dir_ / "stiff";
  ASSERT_EQ(lsma("run " + quoted(d.string()) + " --out " + quoted(base.string()) + " -q").exit_code,
            0);
  const CliResult r = lsma("run --set material.1.E=8e11 --set 'model.plane=\"stress\"' " +
                           quoted(d.string()) + " --out " + quoted(stiff.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s0 = summary(base), s = summary(stiff);
  EXPECT_EQ(s["overrides"], nlohmann::json::array({"material.1.E=8e11", "model.plane=\"stress\""}));
  EXPECT_EQ(s0["overrides"], nlohmann::json::array());
  EXPECT_EQ(s["resolved_deck"]["material"][0]["E"], 8e11);
  const double v0 = s0["probes"]["tip_v"], v = s["probes"]["tip_v"];
  ASSERT_LT(v0, 0.0);
  EXPECT_NEAR(v / v0, 0.25, 1e-9);
}

TEST_F(RunControl, BadSetIsRefusedInOneLineNamingTheOption) {
  const fs::path d = deck(cantilever), out = dir_ / "out";
  const struct {
    const char* arg;
    const char* phrase;
  } cases[] = {{"model.thickness", "no '=' given"},
               {"model.thicknes=0.1", "unknown key 'model.thicknes'"},
               {"'model.thickness=\"thin\"'", "key 'model.thickness': expected a number"},
               {"material.E=1e9", "[[material]] is an array of tables"},
               {"material.2.E=1e9", "the deck has 1 [[material]] table"}};
  for (const auto& c : cases) {
    const CliResult r =
        lsma("run " + quoted(d.string()) + " --out " + quoted(out.string()) + " --set " + c.arg);
    EXPECT_EQ(r.exit_code, 2) << c.arg;
    EXPECT_EQ(r.err.rfind("--set ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.phrase), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.arg;
  }
}

// --- the progress line off a terminal, and lsma crack after --set ------------------------

// The pulled strip (examples/pulled_strip) on a finer lattice, run until its stop rule: with
// stderr in a file the progress comes as whole lines (no carriage return), few of them (a
// tenth of the run or 10 s apart, and the last), each with the broken springs and
// |balance|/work; the last gives the run's final step and broken count as summary.json does.
TEST_F(RunControl, ProgressIsWholeLinesWithBrokenSpringsAndBalanceOffATerminal) {
  const fs::path strip = fs::path(LSMA_SOURCE_DIR) / "examples" / "pulled_strip" / "strip.toml";
  const fs::path out = dir_ / "out";
  const CliResult r = lsma("run " + quoted(strip.string()) + " --out " + quoted(out.string()) +
                           " --threads 1 --set 'mesh.cells=[80, 16]'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos);
  EXPECT_EQ(r.err.find("\033["), std::string::npos) << "terminal escapes in a file";
  const nlohmann::json s = summary(out);
  ASSERT_EQ(s["dynamics"]["stopped_by"], "load_dropped");  // before end_time: not at 100 %
  const std::regex line(
      R"(\[ *([0-9.]+)%\] step ([0-9]+)/([0-9]+)  \S+ steps/s  [0-9]+ s left  broken ([0-9]+)  \|balance\|/work ([0-9.]+e[-+][0-9]+))");
  const auto lines = lines_of(r.err);
  ASSERT_GE(lines.size(), 2u) << r.err;
  EXPECT_LE(lines.size(), 12u) << r.err;
  long step = 0, broken = 0;
  for (const std::string& l : lines) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(l, m, line)) << "line: " << l;
    EXPECT_GT(std::stol(m[2].str()), step) << l;
    EXPECT_GE(std::stol(m[4].str()), broken) << l;
    EXPECT_LE(std::stod(m[5].str()), 0.01) << "the ledger's own 1 % rule: " << l;
    step = std::stol(m[2].str());
    broken = std::stol(m[4].str());
  }
  EXPECT_EQ(step, s["dynamics"]["steps"].get<long>());
  EXPECT_EQ(broken, s["fracture"]["broken"].get<long>());
  EXPECT_GT(broken, 0);

  // lsma crack rebuilds the run's lattice with the run's overrides (summary.json's), not the
  // deck's 50 x 10 cells: it would refuse a lattice of other counts.
  const CliResult c = lsma("crack " + quoted(out.string()) + " --no-figure -q");
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_TRUE(fs::is_regular_file(out / "crack.json"));
}

// On a terminal (a pseudo-terminal of script(1), util-linux) the line is rewritten in place:
// a carriage return before it, an erase to the end of the line after it, and a newline after
// the last; the same run into a file has neither.
TEST_F(RunControl, ProgressIsRewrittenInPlaceOnATerminal) {
  if (exit_status(std::system("script --version >/dev/null 2>&1")) != 0)
    GTEST_SKIP() << "no script(1) to give the program a terminal";
  const fs::path step = fs::path(LSMA_SOURCE_DIR) / "examples" / "step_load" / "step_load.toml";
  const fs::path out = dir_ / "out", typescript = dir_ / "terminal.txt";
  const std::string run =
      quoted(LSMA_EXE) + " run " + quoted(step.string()) + " --out " + quoted(out.string());
  ASSERT_EQ(exit_status(std::system(("script -qec " + quoted(run) + " /dev/null >" +
                                     quoted(typescript.string()) + " 2>&1 </dev/null")
                                        .c_str())),
            0);
  const std::string terminal = read_text(typescript);
  const auto last = terminal.find("\r[100.0%] step ");
  ASSERT_NE(last, std::string::npos) << terminal;
  const auto end = terminal.find('\n', last);
  ASSERT_NE(end, std::string::npos);
  EXPECT_NE(terminal.substr(last, end - last).find("|balance|/work"), std::string::npos);
  EXPECT_NE(terminal.substr(last, end - last).find("\033[K"), std::string::npos) << terminal;

  const CliResult file =
      lsma("run " + quoted(step.string()) + " --out " + quoted(out.string()) + " --overwrite");
  ASSERT_EQ(file.exit_code, 0) << file.err;
  EXPECT_EQ(file.err.find('\r'), std::string::npos) << file.err;
  EXPECT_NE(file.err.find("[100.0%] step "), std::string::npos) << file.err;
}

}  // namespace

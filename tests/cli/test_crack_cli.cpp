// `lsma crack DIR` on the output of a real fracture run (a small pulled plate), and every bad
// input it refuses: exit 2 and one line naming the file (with line and column) or the option.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../support/cli_process.hpp"

namespace {

namespace fs = std::filesystem;
using lsma::test::CliResult;
using lsma::test::exit_status;
using lsma::test::quoted;
using lsma::test::read_text;
using lsma::test::write_text;

// A plane-strain plate (nu = 0.25: a Poisson solid) pulled at its right edge until 60 springs
// have broken; Weibull strengths, so that cracks nucleate apart and link up.
constexpr const char* plate_deck = R"(title = "pulled plate"
[model]
plane = "strain"
[[material]]
name = "rock"
E = 30e9
nu = 0.25
density = 2400.0
critical_strain = 1e-4
[mesh]
kind = "rectangle"
size = [0.1, 0.05]
cells = [40, 20]
[fracture]
weibull_modulus = 4.0
[sets.corner]
nearest = [0.0, 0.0]
[[support]]
set = "left"
fix = ["u"]
[[support]]
set = "corner"
fix = ["v"]
[[motion]]
set = "right"
dof = "u"
kind = "velocity"
value = 1.0
time = { kind = "ramp", t0 = 0.0, t1 = 20e-6 }
[[stop]]
name = "cracked"
broken_at_least = 60
[analysis]
type = "dynamic"
end_time = 1e-3
[output]
vtu = false
)";

// One run of the plate per test process, shared by the tests (each copies it to change it).
class CrackCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("lsma_crack_cli_test_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    write_text(root_ / "plate.toml", plate_deck);
    run_ = root_ / "run";
    const CliResult r = lsma("run " + quoted((root_ / "plate.toml").string()) + " --out " +
                             quoted(run_.string()) + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }

  static CliResult lsma(const std::string& args) {
    return lsma::test::run_program(LSMA_EXE, args, root_);
  }

  /// A copy of the run's folder, to be changed.
  static fs::path copy_of_run(const std::string& name) {
    const fs::path d = root_ / name;
    fs::remove_all(d);
    fs::copy(run_, d, fs::copy_options::recursive);
    return d;
  }

  /// Replaces line `line` (1-based) of a file.
  static void replace_line(const fs::path& p, int line, const std::string& text) {
    std::istringstream in(read_text(p));
    std::string out, l;
    for (int k = 1; std::getline(in, l); ++k) out += (k == line ? text : l) + "\n";
    write_text(p, out);
  }

  /// Exit 2 and one line on stderr holding `needle`.
  static void expect_refused(const CliResult& r, const std::string& needle) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }

  static fs::path root_, run_;
};

fs::path CrackCli::root_, CrackCli::run_;

TEST_F(CrackCli, TracksTheRunAndWritesCrackJson) {
  const fs::path d = copy_of_run("good");
  const CliResult r = lsma("crack " + quoted(d.string()) + " --no-figure");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("tip speed"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(read_text(d / "crack.json"));

  // Every row of breaks.csv is one event (each spring breaks once), in one cluster.
  std::istringstream csv(read_text(d / "breaks.csv"));
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) rows += !line.empty();
  ASSERT_GT(rows, 0);
  EXPECT_EQ(j["events"].get<int>(), rows);
  EXPECT_EQ(j["run"]["breaks"].get<int>(), rows);
  int in_survivors = 0;
  for (const auto& c : j["clusters"])
    if (c["absorbed_into"].get<int>() < 0) in_survivors += c["springs"].get<int>();
  EXPECT_EQ(in_survivors, rows);
  EXPECT_EQ(j["nucleations"].get<int>(), static_cast<int>(j["clusters"].size()));
  EXPECT_EQ(j["link_up_count"].get<int>(), static_cast<int>(j["link_ups"].size()));
  EXPECT_EQ(j["nucleations"].get<int>() + j["growth"].get<int>() + j["link_up_count"].get<int>(),
            rows);

  // The Rayleigh speed of the rock: for a Poisson solid in plane strain, c_R / c_s =
  // sqrt(2 - 2 / sqrt(3)), with c_s = sqrt(E / (2 rho (1 + nu))).
  const double cs = std::sqrt(30e9 / (2 * 2400.0 * 1.25));
  EXPECT_NEAR(j["rayleigh_speed"].get<double>(), std::sqrt(2 - 2 / std::sqrt(3.0)) * cs, 1e-6 * cs);
  EXPECT_EQ(j["rayleigh_speed_from"], "material rock");
  // No accepted window runs faster than the Rayleigh speed, and each advanced >= 3 h.
  const double h = j["mean_spring_length"].get<double>();
  for (const auto& w : j["speed_windows"]) {
    EXPECT_LT(w["speed"].get<double>(), j["rayleigh_speed"].get<double>());
    EXPECT_GE(w["advance"].get<double>(), 3 * h);
  }
  EXPECT_TRUE(j["below_rayleigh"].get<bool>());
  EXPECT_FALSE(fs::exists(d / "crack.png"));
}

TEST_F(CrackCli, OptionsReachTheTracker) {
  const fs::path d = copy_of_run("options");
  const CliResult r = lsma("crack " + quoted(d.string()) +
                           " --no-figure --rayleigh-speed 1500 --window 2e-5 --depth 0.01"
                           " --gauge 0,0.025,0.1,0.025 --gauge 0.05,0,0.05,0.05");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_text(d / "crack.json"));
  EXPECT_EQ(j["rayleigh_speed"].get<double>(), 1500.0);
  EXPECT_EQ(j["rayleigh_speed_from"], "option");
  EXPECT_EQ(j["window"].get<double>(), 2e-5);
  EXPECT_EQ(j["deviation"]["depth"].get<double>(), 0.01);
  ASSERT_EQ(j["gauges"].size(), 2u);
  EXPECT_EQ(j["gauges"][1]["line"], nlohmann::json({0.05, 0.0, 0.05, 0.05}));
}

bool matplotlib_available() {
  return exit_status(std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1")) == 0;
}

TEST_F(CrackCli, DrawsTheFigure) {
  if (!matplotlib_available()) GTEST_SKIP() << "no /usr/bin/python3 with matplotlib";
  const fs::path d = copy_of_run("figure");
  const CliResult r = lsma("crack " + quoted(d.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(d / "crack.png")) << r.err;
  EXPECT_TRUE(fs::exists(d / "crack.json"));
}

TEST_F(CrackCli, MissingFolder) {
  expect_refused(lsma("crack " + quoted((root_ / "nowhere").string())), "nowhere: no such folder");
}

TEST_F(CrackCli, MissingSummary) {
  const fs::path d = copy_of_run("no_summary");
  fs::remove(d / "summary.json");
  expect_refused(lsma("crack " + quoted(d.string())), "summary.json: missing");
}

TEST_F(CrackCli, SummaryThatIsNoJson) {
  const fs::path d = copy_of_run("bad_summary");
  write_text(d / "summary.json", "{\n  \"deck\": ,\n}\n");
  expect_refused(lsma("crack " + quoted(d.string())), "summary.json:2:11: not JSON");
}

TEST_F(CrackCli, SummaryWithoutDeckFile) {
  const fs::path d = copy_of_run("old_summary");
  nlohmann::json s = nlohmann::json::parse(read_text(d / "summary.json"));
  s.erase("deck_file");
  write_text(d / "summary.json", s.dump());
  expect_refused(lsma("crack " + quoted(d.string())), "no string `deck_file`");
}

TEST_F(CrackCli, MissingBreakLog) {
  const fs::path d = copy_of_run("no_breaks");
  fs::remove(d / "breaks.csv");
  expect_refused(lsma("crack " + quoted(d.string())), "breaks.csv: missing");
}

TEST_F(CrackCli, BadHeader) {
  const fs::path d = copy_of_run("bad_header");
  replace_line(d / "breaks.csv", 1, "time,step,spring");
  expect_refused(lsma("crack " + quoted(d.string())), "breaks.csv:1:1: the header must be");
}

TEST_F(CrackCli, RowWithAWrongFieldCount) {
  const fs::path d = copy_of_run("short_row");
  replace_line(d / "breaks.csv", 3, "1e-6,3,17");
  expect_refused(lsma("crack " + quoted(d.string())), "breaks.csv:3:1: a row has 8 fields");
}

TEST_F(CrackCli, RowWithAFieldThatIsNoNumber) {
  const fs::path d = copy_of_run("bad_number");
  replace_line(d / "breaks.csv", 4, "1e-6,3,17,abc,0.01,1e-4,1e-4,normal");
  expect_refused(lsma("crack " + quoted(d.string())), "breaks.csv:4:11: x: `abc` is no finite");
}

TEST_F(CrackCli, RowWithAnUnknownMode) {
  const fs::path d = copy_of_run("bad_mode");
  replace_line(d / "breaks.csv", 2, "1e-6,3,17,0.01,0.01,1e-4,1e-4,torn");
  expect_refused(lsma("crack " + quoted(d.string())), "breaks.csv:2:31: mode: `torn`");
}

TEST_F(CrackCli, RowOfASpringTheLatticeDoesNotHave) {
  const fs::path d = copy_of_run("bad_spring");
  replace_line(d / "breaks.csv", 2, "1e-6,3,99999,0.01,0.01,1e-4,1e-4,normal");
  expect_refused(lsma("crack " + quoted(d.string())), "breaks.csv:2: spring: 99999");
}

TEST_F(CrackCli, RowWhoseMidpointIsNotItsSprings) {
  const fs::path d = copy_of_run("moved");
  replace_line(d / "breaks.csv", 2, "1e-6,3,0,0.5,0.5,1e-4,1e-4,normal");
  expect_refused(lsma("crack " + quoted(d.string())),
                 "breaks.csv:2: x, y: not the midpoint of spring 0");
}

TEST_F(CrackCli, BadOptions) {
  const std::string d = quoted(run_.string());
  expect_refused(lsma("crack " + d + " --notch-tip 1,a"), "--notch-tip: `1,a` is not 2 numbers");
  expect_refused(lsma("crack " + d + " --direction 0,0"), "--direction: `0,0` is the zero vector");
  expect_refused(lsma("crack " + d + " --gauge 0,0,1"), "--gauge: `0,0,1` is not 4 numbers");
  expect_refused(lsma("crack " + d + " --gauge 1,1,1,1"), "--gauge: `1,1,1,1` has zero length");
  expect_refused(lsma("crack " + d + " --depth -1"), "--depth: -1 must be a finite number > 0");
  expect_refused(lsma("crack " + d + " --rayleigh-speed 0"), "--rayleigh-speed: 0 must be");
  // The option parser's own refusals exit 2 as well (its message and a hint: two lines).
  const CliResult r = lsma("crack " + d + " --bogus");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--bogus"), std::string::npos) << r.err;
}

}  // namespace

// What a dynamic run's folder says while it runs and after it ends, through the program
// (apps/lsma_main.cpp, run/dynamic_run.hpp, run/output_dir.hpp): SIGINT and SIGTERM end
// the run after a step with a checkpoint, status "interrupted" and exit 128 + signal; a run
// killed by SIGKILL leaves files that end at a whole row and frames that are whole, and can
// be continued from its last checkpoint into the files of the run that was never stopped;
// a non-empty --out is refused unless --overwrite, which clears it.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../support/cli_process.hpp"

namespace {

namespace fs = std::filesystem;
using lsma::test::CliResult;
using lsma::test::quoted;
using lsma::test::read_text;
using lsma::test::write_text;

// A concrete block crushed by a rough plate, its springs breaking: long enough (a few
// thousand steps) to be stopped in the middle, with a checkpoint every 300 steps.
const char* block_deck =
    "[model]\nthickness = 0.025\n"
    "[[material]]\nE = 36e9\nnu = 0.18\ndensity = 2400.0\ncritical_strain = 1.16e-4\n"
    "[mesh]\nkind = \"rectangle\"\nsize = [0.05, 0.1]\ncells = [16, 32]\n"
    "[fracture]\nmeasure = \"normal\"\ncontact = true\n"
    "[[support]]\nset = \"bottom\"\nfix = [\"u\", \"v\"]\n"
    "[[wall]]\nname = \"top\"\npoint = [0.0, 0.1]\nnormal = [0.0, -1.0]\nfriction = 0.2\n"
    "kind = \"velocity\"\nvalue = [0.0, -4.0]\ntime = { kind = \"ramp\", t0 = 0.0, t1 = 10e-6 }\n"
    "[[probe]]\nname = \"load\"\nwall = \"top\"\nquantity = \"reaction_y\"\n"
    "[analysis]\ntype = \"dynamic\"\nend_time = 3e-4\ndt_safety = 0.4\n"
    "[output]\ncsv_interval = 10\nvtu_interval = 500\ncheckpoint_interval = 300\n";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

class RunState : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("lsma_run_state_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    write_text(root_ / "block.toml", block_deck);
    // The reference: the same deck, never stopped.
    const CliResult r =
        lsma::test::run_program(LSMA_EXE,
                                "run -q " + quoted((root_ / "block.toml").string()) + " --out " +
                                    quoted((root_ / "whole").string()),
                                root_);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  void SetUp() override {
    dir_ = root_ / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(dir_);
  }
  CliResult lsma(const std::string& args) const {
    return lsma::test::run_program(LSMA_EXE, args, dir_);
  }
  std::string deck() const { return quoted((root_ / "block.toml").string()); }

  // `lsma run` started in the background into `out`; sends `signal` (twice at once, but
  // SIGKILL) once the run has written its first checkpoint and 40 rows; returns the exit status
  // (128 + signal for a process the signal killed, as sh reports it).
  int run_and_signal(const fs::path& out, int signal) const {
    const pid_t pid = ::fork();
    if (pid == 0) {
      const std::string o = out.string(), d = (root_ / "block.toml").string();
      ::execl(LSMA_EXE, LSMA_EXE, "run", "-q", d.c_str(), "--out", o.c_str(),
              static_cast<char*>(nullptr));
      std::_Exit(127);
    }
    const auto start = std::chrono::steady_clock::now();
    int status = 0;
    for (;;) {  // until the first checkpoint, or the run has ended (then the test fails)
      if (::waitpid(pid, &status, WNOHANG) == pid) return -1;
      if (fs::exists(out / "checkpoint.lsma") &&
          lines_of(read_text(out / "timeseries.csv")).size() > 40)
        break;
      if (std::chrono::steady_clock::now() - start > std::chrono::minutes(5)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ::kill(pid, signal);
    // A signal delivered twice at once (timeout(1) signals the command, then its process
    // group) is one request: the run still ends after its step, with its checkpoint.
    if (signal != SIGKILL) ::kill(pid, signal);
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

  static fs::path root_;
  fs::path dir_;
};
fs::path RunState::root_;

bool has_temporaries(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
  return false;
}

// The folder of a run stopped at any moment: every line of the CSV files whole (as many
// fields as the header), every frame a .pvd lists there and whole, summary.json whole.
void expect_readable_frames(const fs::path& out);
void expect_readable(const fs::path& out) {
  for (const char* csv : {"timeseries.csv", "breaks.csv"}) {
    SCOPED_TRACE(csv);
    const std::string text = read_text(out / csv);
    ASSERT_FALSE(text.empty());
    EXPECT_EQ(text.back(), '\n');
    const auto lines = lines_of(text);
    const auto fields = std::count(lines[0].begin(), lines[0].end(), ',');
    for (const auto& l : lines) EXPECT_EQ(std::count(l.begin(), l.end(), ','), fields) << l;
  }
  expect_readable_frames(out);
  EXPECT_NO_THROW((void)nlohmann::json::parse(read_text(out / "summary.json")));
}

void expect_readable_frames(const fs::path& out) {
  const std::string pvd = read_text(out / "lattice.pvd");
  EXPECT_NE(pvd.find("</VTKFile>"), std::string::npos);
  int frames = 0;
  for (std::size_t at = pvd.find("file=\""); at != std::string::npos;
       at = pvd.find("file=\"", at + 1)) {
    const std::string file = pvd.substr(at + 6, pvd.find('"', at + 6) - at - 6);
    const std::string vtu = read_text(out / file);
    EXPECT_NE(vtu.find("</VTKFile>"), std::string::npos) << file;
    ++frames;
  }
  EXPECT_GE(frames, 1);
}

void expect_same_files(const fs::path& a, const fs::path& b) {
  for (const char* f : {"timeseries.csv", "breaks.csv", "lattice.pvd", "springs.pvd"})
    EXPECT_TRUE(read_text(a / f) == read_text(b / f)) << f << " differs";
  for (const auto& e : fs::directory_iterator(a / "frames"))
    EXPECT_TRUE(read_text(e.path()) == read_text(b / "frames" / e.path().filename()))
        << e.path().filename() << " differs";
  const auto sa = nlohmann::json::parse(read_text(a / "summary.json"));
  const auto sb = nlohmann::json::parse(read_text(b / "summary.json"));
  EXPECT_EQ(sa["energy"], sb["energy"]);
  EXPECT_EQ(sb["status"], "completed");
}

TEST_F(RunState, SigintAndSigtermEndTheRunWithACheckpointAndStatusInterrupted) {
  for (int signal : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(signal);
    const fs::path out = dir_ / ("out" + std::to_string(signal));
    EXPECT_EQ(run_and_signal(out, signal), 128 + signal);
    const auto s = nlohmann::json::parse(read_text(out / "summary.json"));
    EXPECT_EQ(s["status"], "interrupted");
    EXPECT_NE(s["reason"].get<std::string>().find(signal == SIGINT ? "SIGINT" : "SIGTERM"),
              std::string::npos);
    EXPECT_TRUE(fs::exists(out / "checkpoint.lsma"));
    EXPECT_FALSE(has_temporaries(out));
    expect_readable(out);
    const CliResult r = lsma("run -q " + deck() + " --resume " + quoted(out.string()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expect_same_files(root_ / "whole", out);
  }
}

TEST_F(RunState, ARunKilledOutrightLeavesReadableFilesAndContinuesFromItsLastCheckpoint) {
  const fs::path out = dir_ / "out";
  EXPECT_EQ(run_and_signal(out, SIGKILL), 128 + SIGKILL);
  EXPECT_EQ(nlohmann::json::parse(read_text(out / "summary.json"))["status"], "running");
  expect_readable(out);
  const CliResult r = lsma("run -q " + deck() + " --resume " + quoted(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(has_temporaries(out));
  expect_same_files(root_ / "whole", out);
}

TEST_F(RunState, ANonEmptyOutIsRefusedUnlessOverwriteWhichClearsIt) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out / "summary.json");  // a directory where the run's file goes
  write_text(out / "mine.txt", "a file of the user's");
  const std::string static_deck =
      "[[material]]\nE = 1e9\nnu = 0.25\n"
      "[mesh]\nkind = \"rectangle\"\nsize = [1.0, 0.2]\ncells = [4, 2]\n"
      "[[support]]\nset = \"left\"\nfix = [\"u\", \"v\", \"phi\"]\n"
      "[[load]]\nset = \"right\"\nfy = -1.0\n";
  write_text(dir_ / "static.toml", static_deck);
  for (const std::string d : {deck(), quoted((dir_ / "static.toml").string())}) {
    const CliResult refused = lsma("run " + d + " --out " + quoted(out.string()));
    EXPECT_EQ(refused.exit_code, 2);
    EXPECT_NE(refused.err.find("--out is not empty"), std::string::npos) << refused.err;
    EXPECT_NE(refused.err.find("--overwrite"), std::string::npos) << refused.err;
    EXPECT_EQ(lines_of(refused.err).size(), 1u) << refused.err;
    EXPECT_EQ(read_text(out / "mine.txt"), "a file of the user's");  // untouched
  }
  const CliResult cleared = lsma("run -q " + quoted((dir_ / "static.toml").string()) + " --out " +
                                 quoted(out.string()) + " --overwrite");
  ASSERT_EQ(cleared.exit_code, 0) << cleared.err;
  EXPECT_FALSE(fs::exists(out / "mine.txt"));
  EXPECT_TRUE(fs::is_regular_file(out / "summary.json"));
  EXPECT_EQ(nlohmann::json::parse(read_text(out / "summary.json"))["status"], "completed");

  // --overwrite never clears the working directory or a parent of it.
  const CliResult cwd = lsma("run -q " + quoted((dir_ / "static.toml").string()) + " --out " +
                             quoted(fs::current_path().string()) + " --overwrite");
  EXPECT_EQ(cwd.exit_code, 2);
  EXPECT_NE(cwd.err.find("working directory"), std::string::npos) << cwd.err;
  // A file as --out, and --resume of a static deck or a folder without a checkpoint.
  write_text(dir_ / "file", "x");
  const CliResult file = lsma("run -q " + deck() + " --out " + quoted((dir_ / "file").string()));
  EXPECT_EQ(file.exit_code, 2);
  EXPECT_NE(file.err.find("not a directory"), std::string::npos) << file.err;
  const CliResult static_resume = lsma("run -q " + quoted((dir_ / "static.toml").string()) +
                                       " --resume " + quoted(out.string()));
  EXPECT_EQ(static_resume.exit_code, 2);
  EXPECT_NE(static_resume.err.find("--resume continues dynamic runs"), std::string::npos)
      << static_resume.err;
  const CliResult no_checkpoint = lsma("run -q " + deck() + " --resume " + quoted(out.string()));
  EXPECT_EQ(no_checkpoint.exit_code, 2);
  EXPECT_NE(no_checkpoint.err.find("no checkpoint to resume from"), std::string::npos)
      << no_checkpoint.err;
  for (const char* option : {"--out", "--resume"}) {
    const CliResult empty = lsma("run -q " + deck() + " " + option + " ''");
    EXPECT_EQ(empty.exit_code, 2);
    EXPECT_NE(empty.err.find("names no folder"), std::string::npos) << empty.err;
  }
  const CliResult both = lsma("run -q " + deck() + " --out " + quoted(out.string()) + " --resume " +
                              quoted(out.string()));
  EXPECT_EQ(both.exit_code, 2);
}

// A load of -1e308 N: the run's values overflow within steps. The guard (run/run_guard.hpp)
// ends the run at the first output row where a value is not finite or runs away, exit 3,
// naming step, point and quantity; summary.json says "failed" with that reason; the frames and
// rows kept are those before it, each whole, and no temporary file is left.
TEST_F(RunState, ARunawayRunStopsWithExit3KeepingItsLastGoodRowsAndFrames) {
  write_text(dir_ / "runaway.toml",
             "[model]\nthickness = 0.01\n"
             "[[material]]\nE = 210e9\nnu = 0.3\ndensity = 7800\n"
             "[mesh]\nkind = \"rectangle\"\nsize = [0.2, 0.02]\ncells = [10, 2]\n"
             "[[support]]\nset = \"left\"\nfix = [\"u\", \"v\", \"phi\"]\n"
             "[[load]]\nset = \"right\"\nfy = -1e308\n"
             "[analysis]\ntype = \"dynamic\"\nend_time = 1e-3\n"
             "[output]\ncsv_interval = 5\nvtu_interval = 5\n");
  const fs::path out = dir_ / "out";
  const CliResult r =
      lsma("run -q " + quoted((dir_ / "runaway.toml").string()) + " --out " + quoted(out.string()));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
  EXPECT_EQ(r.err.rfind("error: run failed: step ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(" of point "), std::string::npos) << r.err;
  const auto s = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(s["status"], "failed");
  EXPECT_NE(s["reason"].get<std::string>().find(" of point "), std::string::npos);
  EXPECT_FALSE(has_temporaries(out));
  // Every row and frame kept is finite: the failed row is not among them.
  const auto rows = lines_of(read_text(out / "timeseries.csv"));
  ASSERT_GE(rows.size(), 2u);
  for (std::size_t k = 1; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].find("nan"), std::string::npos) << rows[k];
    EXPECT_EQ(rows[k].find("inf"), std::string::npos) << rows[k];
  }
  const long failed_step = std::stol(r.err.substr(std::string("error: run failed: step ").size()));
  for (const auto& e : fs::directory_iterator(out / "frames")) {
    long step = -1;
    std::sscanf(e.path().filename().string().c_str(), "%*[a-z]_%ld.vtu", &step);
    EXPECT_LT(step, failed_step) << e.path();
  }
  expect_readable_frames(out);
}

}  // namespace

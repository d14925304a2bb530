// The lsma program as a user runs it: decks on disk, `lsma run DECK --out DIR`, exit codes,
// stderr, and what is (or is not) left in DIR. The library tests check the messages in
// detail; these check that the program delivers them, one line each, and writes nothing
// when it fails.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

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

// One folder per test, under one folder per test process, so parallel ctest runs and
// reruns never see each other's files.
class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    // Parameterised test names hold a '/', which must not become a sub-folder.
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    for (char& c : name)
      if (c == '/') c = '_';
    root_ = fs::temp_directory_path() / ("lsma_cli_test_" + std::to_string(::getpid()));
    dir_ = root_ / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }

  fs::path deck(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    write_text(p, text);
    return p;
  }

  CliResult lsma(const std::string& args) const { return lsma_with_env("", args); }

  /// The program with `env` (e.g. "NAME=value") set for it.
  CliResult lsma_with_env(const std::string& env, const std::string& args) const {
    return lsma::test::run_program(LSMA_EXE, args, dir_, env);
  }

  CliResult run(const fs::path& deck_path, const fs::path& out_dir) const {
    return lsma("run " + quoted(deck_path.string()) + " --out " + quoted(out_dir.string()));
  }

  fs::path root_, dir_;
};

constexpr const char* good_deck = R"(title = "cantilever"
[[material]]
name = "steel"
E = 2.0e11
nu = 0.3
[mesh]
kind = "rectangle"
size = [2.0, 0.5]
cells = [8, 2]
[sets.tip]
nearest = [2.0, 0.25]
[[support]]
set = "left"
fix = ["u", "v", "phi"]
[[load]]
set = "right"
type = "traction"
ty = -1.0e6
[[probe]]
name = "tip_deflection"
set = "tip"
quantity = "v"
[[probe]]
name = "tip_rotation"
set = "right"
quantity = "section_rotation"
)";

// The integer after `attr="` in an XML start tag, or -1.
long long xml_attribute(const std::string& xml, const std::string& attr) {
  std::smatch m;
  if (!std::regex_search(xml, m, std::regex(attr + "=\"([0-9]+)\""))) return -1;
  return std::stoll(m[1].str());
}

bool python3_available() {
  return exit_status(std::system("python3 -c pass >/dev/null 2>&1")) == 0;
}

TEST_F(Cli, GoodDeckWritesSummaryAndVtu) {
  const fs::path out = dir_ / "out";
  const CliResult r = run(deck("good.toml", good_deck), out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");

  ASSERT_TRUE(fs::is_regular_file(out / "summary.json"));
  const nlohmann::json s = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(s["nodes"], 27);  // 9 x 3 lattice points
  ASSERT_TRUE(s["springs"].is_number_integer());
  EXPECT_GT(s["springs"].get<int>(), 0);
  const auto& rd = s["resolved_deck"];
  EXPECT_EQ(rd["title"], "cantilever");
  EXPECT_EQ(rd["model"]["element"], "lsma");  // defaults are echoed
  EXPECT_EQ(rd["model"]["plane"], "stress");
  EXPECT_EQ(rd["model"]["thickness"], 1.0);
  EXPECT_EQ(rd["material"][0]["density"], 0.0);
  EXPECT_EQ(rd["mesh"]["diagonal"], "alternating");
  EXPECT_EQ(rd["output"]["vtu"], true);
  for (const char* phase : {"mesh", "mapping", "solve", "output"}) {
    ASSERT_TRUE(s["timings_seconds"].contains(phase)) << phase;
    EXPECT_GE(s["timings_seconds"][phase].get<double>(), 0.0);
  }
  ASSERT_TRUE(s["probes"].contains("tip_deflection"));
  EXPECT_LT(s["probes"]["tip_deflection"].get<double>(), 0.0);  // pushed down, moves down
  ASSERT_TRUE(s["probes"].contains("tip_rotation"));
  EXPECT_LT(s["probes"]["tip_rotation"].get<double>(), 0.0);

  // The triangles and the springs, binary by default (zlib-compressed appended arrays), their
  // floating-point arrays Float32 ([output] vtu_precision's default).
  for (const char* file : {"lattice.vtu", "springs.vtu"}) {
    SCOPED_TRACE(file);
    ASSERT_TRUE(fs::is_regular_file(out / file));
    const std::string vtu = read_text(out / file);
    EXPECT_EQ(vtu.rfind("<?xml", 0), 0u);
    EXPECT_NE(vtu.find("<VTKFile type=\"UnstructuredGrid\""), std::string::npos);
    EXPECT_NE(vtu.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
    EXPECT_NE(vtu.find("<AppendedData encoding=\"raw\">"), std::string::npos);
    EXPECT_NE(vtu.find("<DataArray type=\"Float32\""), std::string::npos);
    EXPECT_EQ(vtu.find("Float64"), std::string::npos);
    EXPECT_EQ(xml_attribute(vtu, "NumberOfPoints"), s["nodes"].get<long long>());
    EXPECT_EQ(xml_attribute(vtu, "NumberOfCells"),
              s[file == std::string("lattice.vtu") ? "triangles" : "springs"].get<long long>());
    EXPECT_NE(vtu.find("</VTKFile>"), std::string::npos);
  }

  // Only the three outputs: no staging files left behind by the atomic writes.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(out)) ++files;
  EXPECT_EQ(files, 3);

  // ASCII on request: a real XML parser and a count of the numbers, when python3 is there
  // (stdlib only).
  const fs::path ascii = dir_ / "ascii";
  const CliResult ra =
      run(deck("ascii.toml", std::string(good_deck) + "[output]\nvtu_format = \"ascii\"\n"), ascii);
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  if (python3_available()) {
    const fs::path script = dir_ / "check_vtu.py";
    write_text(script,
               "import sys, xml.etree.ElementTree as ET\n"
               "root = ET.parse(sys.argv[1]).getroot()\n"
               "corners = int(sys.argv[2])\n"
               "piece = root.find('UnstructuredGrid/Piece')\n"
               "n, m = int(piece.get('NumberOfPoints')), int(piece.get('NumberOfCells'))\n"
               "def count(a): return len(a.text.split())\n"
               "assert count(piece.find('Points/DataArray')) == 3 * n\n"
               "cells = {a.get('Name'): a for a in piece.find('Cells')}\n"
               "assert count(cells['connectivity']) == corners * m\n"
               "assert count(cells['offsets']) == m and count(cells['types']) == m\n"
               "for a in piece.find('PointData'):\n"
               "    assert count(a) == n * int(a.get('NumberOfComponents', '1')), a.get('Name')\n"
               "for a in piece.find('CellData'):\n"
               "    assert count(a) == m * int(a.get('NumberOfComponents', '1')), a.get('Name')\n");
    for (const auto& [file, corners] : {std::pair{"lattice.vtu", "3"}, {"springs.vtu", "2"}})
      EXPECT_EQ(exit_status(std::system(("python3 " + quoted(script.string()) + " " +
                                         quoted((ascii / file).string()) + " " + corners)
                                            .c_str())),
                0)
          << file;
  }
}

TEST_F(Cli, VtuIsSkippedWhenSwitchedOff) {
  const fs::path out = dir_ / "out";
  const CliResult r =
      run(deck("novtu.toml", std::string(good_deck) + "[output]\nvtu = false\n"), out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "lattice.vtu"));
  EXPECT_FALSE(fs::exists(out / "springs.vtu"));
}

struct BadCliDeck {
  const char* name;
  const char* toml;
  int line, column;
  const char* phrase;
};

void PrintTo(const BadCliDeck& c, std::ostream* os) { *os << c.name; }

const std::vector<BadCliDeck> bad_cli_decks = {
    {"SyntaxError", "[model\n", 1, 7, "TOML syntax error"},
    {"UnknownModelKey", "[model]\nelemnt = \"cst\"\n", 2, 1, "unknown key 'model.elemnt'"},
    {"NuAtHalfInPlaneStrain", "[model]\nplane = \"strain\"\n[[material]]\nE = 1e9\nnu = 0.5\n", 5,
     6, "key 'material[1].nu'"},
    // Relative mesh files are looked up beside the deck; the message gives the resolved path.
    {"MissingGmshFile",
     "[[material]]\nE = 1e9\nnu = 0.3\n[mesh]\nkind = \"gmsh\"\nfile = \"meshes/none.msh\"\n", 6, 8,
     "meshes/none.msh\" does not exist"},
    {"UndefinedSet",
     "[[material]]\nE = 1e9\nnu = 0.3\n[mesh]\nkind = \"rectangle\"\nsize = [1.0, 1.0]\ncells = "
     "[2, 2]\n"
     "[[support]]\nset = \"clamp\"\nfix = [\"u\", \"v\", \"phi\"]\n",
     9, 7, "key 'support[1].set'"},
    {"SectionRotationOnOnePoint",
     "[[material]]\nE = 1e9\nnu = 0.3\n[mesh]\nkind = \"rectangle\"\nsize = [1.0, 1.0]\ncells = "
     "[2, 2]\n"
     "[sets.p]\nnearest = [1.0, 0.5]\n"
     "[[support]]\nset = \"left\"\nfix = [\"u\", \"v\", \"phi\"]\n"
     "[[probe]]\nname = \"rot\"\nset = \"p\"\nquantity = \"section_rotation\"\n",
     15, 7, "key 'probe[1].set'"},
    // Run-time refusals of a dynamic analysis still point at the deck and leave nothing.
    {"TimeStepAboveTheStableLimit",
     "[[material]]\nE = 1e9\nnu = 0.3\ndensity = 1000.0\n[mesh]\nkind = \"rectangle\"\nsize = "
     "[1.0, 1.0]\ncells = [2, 2]\n"
     "[analysis]\ntype = \"dynamic\"\nend_time = 1.0\ndt = 1.0\n",
     12, 6, "exceeds the stable limit"},
    {"VtuPrecisionNotAType",
     "[[material]]\nE = 1e9\nnu = 0.3\n[mesh]\nkind = \"rectangle\"\nsize = [1.0, 1.0]\ncells = "
     "[2, 2]\n"
     "[output]\nvtu_precision = \"double\"\n",
     9, 17, "key 'output.vtu_precision': \"double\" is not one of \"float32\", \"float64\""},
    {"DynamicAnalysisWithoutDensity",
     "[[material]]\nE = 1e9\nnu = 0.3\n[mesh]\nkind = \"rectangle\"\nsize = [1.0, 1.0]\ncells = "
     "[2, 2]\n"
     "[analysis]\ntype = \"dynamic\"\nend_time = 1.0\n",
     8, 1, "density > 0"},
    // A history needs time: a deck without [analysis] is static, and refuses it as such.
    {"MotionWithoutAnAnalysisTable",
     "[[material]]\nE = 1e9\nnu = 0.3\n[mesh]\nkind = \"rectangle\"\nsize = [1.0, 1.0]\ncells = "
     "[2, 2]\n[[motion]]\nset = \"right\"\ndof = \"u\"\nvalue = 0.1\n",
     8, 1, "no [analysis] table"},
    // Step counts that no long holds (the run formed -2^63 steps and exited 0).
    {"TimeStepTooSmallForTheEndTime",
     "[[material]]\nE = 1e9\nnu = 0.3\ndensity = 1000.0\n[mesh]\nkind = \"rectangle\"\nsize = "
     "[1.0, 1.0]\ncells = [2, 2]\n"
     "[analysis]\ntype = \"dynamic\"\nend_time = 1.0\ndt = 1e-300\n",
     11, 12,
     "key 'analysis.end_time': end_time / dt = 1 s / 1e-300 s (analysis.dt) = 1e+300 steps"},
    // Mass damping beyond Beeman's damped stability (alpha dt < 3/5) ran to NaN energies.
    {"MassDampingBeyondTheDampedStability",
     "[[material]]\nE = 1e9\nnu = 0.3\ndensity = 1000.0\n[mesh]\nkind = \"rectangle\"\nsize = "
     "[1.0, 1.0]\ncells = [2, 2]\n"
     "[analysis]\ntype = \"dynamic\"\nend_time = 1e-3\ndt = 1e-5\nmass_damping = 1e12\n",
     13, 16, "key 'analysis.mass_damping'"},
    // The same without dt: the count is formed from the stable limit's dt, after the setup.
    {"EndTimeBeyondTheStepsARunMayTake",
     "[[material]]\nE = 1e9\nnu = 0.3\ndensity = 1000.0\n[mesh]\nkind = \"rectangle\"\nsize = "
     "[1.0, 1.0]\ncells = [2, 2]\n"
     "[analysis]\ntype = \"dynamic\"\nend_time = 1e30\n",
     11, 12, "more than the 1e+12 steps a run may take"},
};

class CliBadDeck : public Cli, public ::testing::WithParamInterface<BadCliDeck> {};

TEST_P(CliBadDeck, FailsWithOnePositionedLineAndNoOutput) {
  const BadCliDeck& c = GetParam();
  const fs::path deck_path = deck("bad.toml", c.toml), out = dir_ / "out";
  const CliResult r = run(deck_path, out);
  EXPECT_EQ(r.exit_code, 2);  // an input error
  const std::string prefix =
      deck_path.string() + ":" + std::to_string(c.line) + ":" + std::to_string(c.column) + ":";
  EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << "stderr: " << r.err << "expected prefix: " << prefix;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not exactly one line: " << r.err;
  EXPECT_NE(r.err.find(c.phrase), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(out)) << "output directory left behind";
}

INSTANTIATE_TEST_SUITE_P(Bad, CliBadDeck, ::testing::ValuesIn(bad_cli_decks),
                         [](const ::testing::TestParamInfo<BadCliDeck>& i) {
                           return std::string(i.param.name);
                         });

// The worked example of docs/deck.md must stay a deck that runs.
TEST_F(Cli, DocumentedExampleDeckRuns) {
  const std::string doc = read_text(fs::path(LSMA_SOURCE_DIR) / "docs" / "deck.md");
  const std::string open = "```toml\n";
  const auto begin = doc.find(open);
  ASSERT_NE(begin, std::string::npos) << "no ```toml block in docs/deck.md";
  const auto end = doc.find("```", begin + open.size());
  ASSERT_NE(end, std::string::npos);
  const fs::path out = dir_ / "out";
  const CliResult r =
      run(deck("example.toml", doc.substr(begin + open.size(), end - begin - open.size())), out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(s["nodes"], 41 * 11);
  for (const char* probe : {"tip_deflection", "tip_rotation", "mid_max_u"})
    EXPECT_TRUE(s["probes"].contains(probe)) << probe;
}

TEST_F(Cli, MissingDeckFileIsNamed) {
  const fs::path missing = dir_ / "no_such_deck.toml", out = dir_ / "out";
  const CliResult r = run(missing, out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(missing.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot open"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// A folder opens as a stream that reads nothing: it was read as an empty deck.
TEST_F(Cli, ADirectoryGivenAsTheDeckIsNamed) {
  const fs::path folder = dir_ / "decks", out = dir_ / "out";
  fs::create_directories(folder);
  const CliResult r = run(folder, out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, folder.string() + ": is a directory, not a deck file\n");
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Cli, ADeckThatCannotBeReadIsNamedWithTheReason) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads any file";
  const fs::path locked = deck("locked.toml", good_deck), out = dir_ / "out";
  fs::permissions(locked, fs::perms::none);
  const CliResult r = run(locked, out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, locked.string() + ": cannot open deck file: Permission denied\n");
  EXPECT_FALSE(fs::exists(out));
}

// A file name is bytes, JSON is UTF-8: a deck, a mesh folder and an output folder named in
// Latin-1 (0xE9, 0xFF, 0xFE are no UTF-8) run, and summary.json is valid JSON with U+FFFD in
// place of the stray bytes (it ended in "internal error: [json.exception.type_error.316]"
// after part of the output was written).
TEST_F(Cli, FileNamesThatAreNotUtf8RunAndWriteValidJson) {
  const std::string replacement = "\xEF\xBF\xBD";
  {
    const fs::path out = dir_ / "out\xFE";
    const CliResult r = run(deck("caf\xE9.toml", good_deck), out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json s = nlohmann::json::parse(read_text(out / "summary.json"));
    EXPECT_EQ(s["deck"], (dir_ / ("caf" + replacement + ".toml")).string());
    EXPECT_TRUE(fs::is_regular_file(out / "lattice.vtu"));
  }
  // Dynamic, its Gmsh mesh in the same folder: the resolved mesh path is a name too.
  const fs::path folder = dir_ / "m\xFF";
  fs::create_directories(folder);
  fs::copy_file(fs::path(LSMA_SOURCE_DIR) / "tests" / "data" / "two_material_v41.msh",
                folder / "mesh.msh");
  write_text(folder / "dyn.toml",
             "[[material]]\nE = 1e9\nnu = 0.3\ndensity = 1000.0\n"
             "[mesh]\nkind = \"gmsh\"\nfile = \"mesh.msh\"\n"
             "[analysis]\ntype = \"dynamic\"\nend_time = 1e-6\n");
  const fs::path out = dir_ / "dyn\xFE";
  const CliResult r = run(folder / "dyn.toml", out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = nlohmann::json::parse(read_text(out / "summary.json"));
  const std::string clean = (dir_ / ("m" + replacement)).string();
  EXPECT_EQ(s["deck"], clean + "/dyn.toml");
  EXPECT_EQ(s["resolved_deck"]["mesh"]["file"], clean + "/mesh.msh");
  EXPECT_GT(s["dynamics"]["steps"].get<long>(), 0);
}

// u and v held along a whole side stop both translations// u and v held along a whole side stop
// both translations and the rigid rotation, but not Allman's equal-rotation mode (phi = const, u =
// v = 0): the solver must say so, not produce garbage.
TEST_F(Cli, UnheldPhiIsReportedAsTheEqualRotationMode) {
  const fs::path out = dir_ / "out";
  const CliResult r = run(deck("singular.toml",
                               "[[material]]\nE = 1e9\nnu = 0.3\n"
                               "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
                               "[[support]]\nset = \"left\"\nfix = [\"u\", \"v\"]\n"
                               "[[load]]\nset = \"right\"\nfy = -1.0\n"),
                          out);
  EXPECT_EQ(r.exit_code, 3);  // a solve error
  EXPECT_NE(r.err.find("equal-rotation"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("rigid rotation"), std::string::npos) << "only phi is free: " << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// A nonlinear analysis whose Newton solves cannot converge (one iteration allowed) halves
// its step down to the floor, then stops with a solve error that says how far it got, and
// writes nothing.
TEST_F(Cli, NonlinearAnalysisThatCannotConvergeIsASolveError) {
  const fs::path out = dir_ / "out";
  const CliResult r =
      run(deck("newton.toml",
               "[model]\nthickness = 1.0\n[[material]]\nE = 1.2e6\nnu = 0.0\n"
               "[mesh]\nkind = \"rectangle\"\nsize = [10.0, 0.1]\ncells = [50, 1]\n"
               "[[support]]\nset = \"left\"\nfix = [\"u\", \"v\", \"phi\"]\n"
               "[[load]]\nset = \"top\"\ntype = \"follower\"\nq = 1.0\n"
               "[analysis]\ntype = \"nonlinear\"\nload_steps = 1\nmax_iterations = 1\n"
               "tolerance = 1e-14\n"),
          out);
  EXPECT_EQ(r.exit_code, 3);  // a solve error
  EXPECT_NE(r.err.find("Newton failed to go beyond load factor"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// The nonlinear analysis checks the supports as the linear solve does: a clamp that holds
// u and v but no phi leaves Allman's equal-rotation mode free, and Newton's LU would not
// always say so.
TEST_F(Cli, NonlinearAnalysisReportsFreeModesOfTheSupports) {
  const fs::path out = dir_ / "out";
  const CliResult r = run(deck("free.toml",
                               "[[material]]\nE = 1e9\nnu = 0.3\n"
                               "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
                               "[[support]]\nset = \"left\"\nfix = [\"u\", \"v\"]\n"
                               "[[load]]\nset = \"right\"\nfy = -1.0\n"
                               "[analysis]\ntype = \"nonlinear\"\nforces = \"node_frame\"\n"),
                          out);
  EXPECT_EQ(r.exit_code, 3);  // a solve error
  EXPECT_NE(r.err.find("equal-rotation"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Cli, RunWithoutOutIsRefused) {
  const CliResult r = lsma("run " + quoted(deck("good.toml", good_deck).string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("give --out DIR"), std::string::npos) << r.err;
}

}  // namespace

namespace {

// The studies find their data (figure scripts, meshes) at run time beside the binary, not
// through a source path compiled in: a run from an unrelated working folder draws the
// rotation study's figure with the copied scripts/plot_rotation.py.
TEST_F(Cli, StudiesFindTheirDataFromAnotherWorkingFolder) {
  const fs::path elsewhere = dir_ / "elsewhere";
  fs::create_directories(elsewhere);
  const std::string cmd = "cd " + quoted(elsewhere.string()) + " && env -u LSMA_DATA_DIR " +
                          quoted(LSMA_EXE) + " verify rotation --quiet --out out >" +
                          quoted((dir_ / "stdout.txt").string()) + " 2>" +
                          quoted((dir_ / "stderr.txt").string());
  ASSERT_EQ(exit_status(std::system(cmd.c_str())), 0) << read_text(dir_ / "stderr.txt");
  const std::string md = read_text(elsewhere / "out" / "rotation.md");
  EXPECT_EQ(md.find("was not made"), std::string::npos) << md;
  EXPECT_TRUE(fs::exists(elsewhere / "out" / "rotation.png"));
}

// A data folder set by hand that holds no data is refused, named, before any study runs.
TEST_F(Cli, AWrongDataFolderIsNamed) {
  const fs::path empty = dir_ / "no_data_here";
  fs::create_directories(empty);
  // rotation needs its data only for the figure, after its tables: still refused first.
  for (const char* study : {"ct", "rotation"}) {
    const fs::path out = dir_ / (std::string("out_") + study);
    const CliResult r =
        lsma_with_env("LSMA_DATA_DIR=" + quoted(empty.string()),
                      std::string("verify ") + study + " --out " + quoted(out.string()));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("LSMA_DATA_DIR=" + empty.string()), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << study;
  }
}

// The rotation study describes its plate from its deck: a data folder whose rotation deck is
// not one generated rectangle is refused, named, before anything is written.
TEST_F(Cli, RotationStudyRefusesADeckThatIsNoRectangle) {
  const fs::path data = dir_ / "data";
  fs::create_directories(data / "examples" / "rotation");
  fs::create_directories(data / "scripts");
  const fs::path deck_path = data / "examples" / "rotation" / "rotation.toml";
  std::ofstream(deck_path) << "[[material]]\nregion = \"plate\"\nE = 70e9\nnu = 0.33\n"
                              "[mesh]\nkind = \"gmsh\"\nfile = \"" LSMA_SOURCE_DIR
                              "/examples/plate_hole/plate_hole.msh\"\n";
  const fs::path out = dir_ / "out_rotation";
  const CliResult r = lsma_with_env("LSMA_DATA_DIR=" + quoted(data.string()),
                                    "verify rotation --out " + quoted(out.string()));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(deck_path.string() + ": the rotation study needs a rectangle [mesh]"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace

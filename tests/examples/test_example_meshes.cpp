// The committed Gmsh meshes of the examples are the files their .geo comments say how to
// make: every `gmsh ...` command (or `for ... done` loop of them) in a .geo's comments runs as
// written, by /bin/sh, in a scratch folder holding a copy of the .geo, and every .msh it writes
// must equal the committed file of that name byte for byte; every committed .msh under
// examples/ must be made so. Gmsh's meshes change between its versions: each .geo names the
// version it was meshed with ("Gmsh 4.8.4"), and the test runs only with that Gmsh on the
// machine (found by CMake; otherwise it is skipped, saying so). Label "examples": Gmsh takes
// seconds per mesh.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "../support/cli_process.hpp"

namespace lsma {
namespace {

namespace fs = std::filesystem;

const fs::path kExamples = fs::path(LSMA_SOURCE_DIR) / "examples";

std::vector<std::string> files_with_extension(const std::string& ext) {
  std::vector<std::string> v;
  for (const auto& f : fs::recursive_directory_iterator(kExamples))
    if (f.path().extension() == ext)
      v.push_back(f.path().lexically_relative(kExamples).generic_string());
  std::sort(v.begin(), v.end());
  return v;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

int count_word(const std::string& s, const std::string& word) {
  const std::regex re("\\b" + word + "\\b");
  return static_cast<int>(std::distance(std::sregex_iterator(s.begin(), s.end(), re), {}));
}

struct GeoComments {
  std::vector<std::string> commands;  // whole shell commands, continuation lines joined
  std::string gmsh_version;           // "4.8.4" of "Gmsh 4.8.4", empty if none is named
};

// A command begins at a comment line whose text begins with "gmsh " or "for "; it goes on to
// the next comment line while it ends in a backslash or has more `do` than `done`.
GeoComments geo_comments(const std::string& geo) {
  GeoComments g;
  std::ifstream in(kExamples / geo);
  std::string open;
  const std::regex version("Gmsh ([0-9]+\\.[0-9]+\\.[0-9]+)");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("//", 0) != 0) continue;
    std::string text = trim(line.substr(2));
    std::smatch m;
    if (g.gmsh_version.empty() && std::regex_search(text, m, version)) g.gmsh_version = m[1];
    if (open.empty() && text.rfind("gmsh ", 0) != 0 && text.rfind("for ", 0) != 0) continue;
    if (!open.empty()) open += ' ';
    if (!text.empty() && text.back() == '\\') text.pop_back();
    open += trim(text);
    const bool continued =
        trim(line).back() == '\\' || count_word(open, "do") > count_word(open, "done");
    if (!continued) g.commands.push_back(open), open.clear();
  }
  EXPECT_TRUE(open.empty()) << geo << ": unfinished command " << open;
  return g;
}

std::string identifier(std::string s) {
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

#ifdef LSMA_GMSH
// The .msh files the commands of `geo` make, in a scratch folder; each compared with the
// committed one. Returns their paths relative to examples/.
std::set<std::string> regenerate_and_compare(const std::string& geo) {
  std::set<std::string> made;
  const GeoComments g = geo_comments(geo);
  const fs::path scratch = fs::temp_directory_path() /
                           ("lsma_geo_" + identifier(geo) + "_" + std::to_string(::getpid()));
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  fs::copy_file(kExamples / geo, scratch / fs::path(geo).filename());
  const std::string path = fs::path(LSMA_GMSH).parent_path().string() + ":/usr/bin:/bin";
  for (const std::string& cmd : g.commands) {
    SCOPED_TRACE(cmd);
    const std::string sh = "cd " + test::quoted(scratch.string()) +
                           " && PATH=" + test::quoted(path) + " /bin/sh -c " + test::quoted(cmd) +
                           " >gmsh.log 2>&1";
    EXPECT_EQ(test::exit_status(std::system(sh.c_str())), 0)
        << test::read_text(scratch / "gmsh.log");
  }
  const fs::path folder = fs::path(geo).parent_path();
  for (const auto& f : fs::directory_iterator(scratch)) {
    if (f.path().extension() != ".msh") continue;
    const std::string name = (folder / f.path().filename()).generic_string();
    SCOPED_TRACE(name);
    made.insert(name);
    if (!fs::exists(kExamples / name)) {
      ADD_FAILURE() << "made, but not committed";
      continue;
    }
    EXPECT_TRUE(test::read_text(f.path()) == test::read_text(kExamples / name))
        << "differs from the committed file";
  }
  if (!::testing::Test::HasFailure()) fs::remove_all(scratch);
  return made;
}
#endif

// Every .geo names the Gmsh it was meshed with; with that Gmsh on the machine, its commands
// remake its meshes byte for byte, and together they make every committed .msh.
TEST(ExampleMeshes, GeoCommandsRemakeEveryCommittedMesh) {
  const std::vector<std::string> geos = files_with_extension(".geo");
  ASSERT_GT(geos.size(), 5u);
  std::set<std::string> versions;
  for (const std::string& geo : geos) {
    const GeoComments g = geo_comments(geo);
    EXPECT_FALSE(g.gmsh_version.empty()) << geo << " names no Gmsh version";
    EXPECT_FALSE(g.commands.empty()) << geo << " says nowhere how its meshes are made";
    versions.insert(g.gmsh_version);
  }
#ifdef LSMA_GMSH
  ASSERT_EQ(versions.size(), 1u) << "the .geo files name different Gmsh versions";
  if (*versions.begin() != LSMA_GMSH_VERSION)
    GTEST_SKIP() << "the meshes were made with Gmsh " << *versions.begin() << ", " << LSMA_GMSH
                 << " is " << LSMA_GMSH_VERSION;
  std::set<std::string> made;
  for (const std::string& geo : geos) {
    const std::set<std::string> m = regenerate_and_compare(geo);
    EXPECT_FALSE(m.empty()) << geo << " made no .msh";
    made.insert(m.begin(), m.end());
  }
  for (const std::string& msh : files_with_extension(".msh"))
    EXPECT_TRUE(made.count(msh)) << msh << " is made by no .geo command beside it";
#else
  GTEST_SKIP() << "no gmsh found by CMake: the meshes are not remade";
#endif
}

}  // namespace
}  // namespace lsma

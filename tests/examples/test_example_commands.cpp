// Every example deck says how it is run: its one `# Run:` comment line, and any further
// comment line that is a `./build/lsma ...` command (the crack tracker on the run's folder, the
// static variant of a dynamic deck). Here those lines run as written, by /bin/sh, from a
// scratch folder laid out like the repository's root for them (`build` -> the folder of the
// lsma executable, `examples` -> the source examples), so that `out/` lands in the scratch
// folder; a command the decks give that the program no longer accepts fails here. Each deck
// is one test (label "examples": the sanitizer build skips them, its other tests cover the
// same code on smaller scenes).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../support/cli_process.hpp"

namespace lsma {
namespace {

namespace fs = std::filesystem;

const fs::path kExamples = fs::path(LSMA_SOURCE_DIR) / "examples";
constexpr const char* kRunTag = "# Run:";

// The decks under examples/, as paths relative to it ("cantilever/cantilever.toml"), sorted.
std::vector<std::string> example_decks() {
  std::vector<std::string> decks;
  for (const auto& f : fs::recursive_directory_iterator(kExamples))
    if (f.path().extension() == ".toml")
      decks.push_back(f.path().lexically_relative(kExamples).generic_string());
  std::sort(decks.begin(), decks.end());
  return decks;
}

// The deck's path as a name: every character but letters and digits an underscore.
std::string identifier(std::string s) {
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

struct DeckCommands {
  int run_lines = 0;             // lines that begin with "# Run:"
  std::vector<std::string> run;  // the commands, in file order: the `# Run:` line's first
};

// A comment line is a command when it is the `# Run:` line or when its text, after the '#',
// begins with "./build/lsma ".
DeckCommands deck_commands(const std::string& deck) {
  DeckCommands c;
  std::ifstream in(kExamples / deck);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(kRunTag, 0) == 0) {
      ++c.run_lines;
      c.run.insert(c.run.begin(), trim(line.substr(std::string(kRunTag).size())));
    } else if (line.rfind('#', 0) == 0 && trim(line.substr(1)).rfind("./build/lsma ", 0) == 0) {
      c.run.push_back(trim(line.substr(1)));
    }
  }
  return c;
}

// The words of a command as sh splits them (blanks outside quotes; single and double quotes
// removed), enough for the decks' lines.
std::vector<std::string> words(const std::string& cmd) {
  std::vector<std::string> w;
  std::string cur;
  bool in_word = false;
  char quote = 0;
  for (char ch : cmd) {
    if (quote) {
      if (ch == quote)
        quote = 0;
      else
        cur += ch;
    } else if (ch == '\'' || ch == '"') {
      quote = ch;
      in_word = true;
    } else if (ch == ' ' || ch == '\t') {
      if (in_word) w.push_back(cur), cur.clear(), in_word = false;
    } else {
      cur += ch;
      in_word = true;
    }
  }
  if (in_word) w.push_back(cur);
  return w;
}

std::string option_value(const std::vector<std::string>& w, const std::string& option) {
  const auto it = std::find(w.begin(), w.end(), option);
  return it != w.end() && it + 1 != w.end() ? *(it + 1) : std::string();
}

// Every deck has exactly one `# Run:` line, which runs that deck (`lsma run examples/<deck>`)
// into an --out folder of its own: two examples run one after the other must not write into
// one folder.
TEST(ExampleCommands, EveryDeckHasOneRunLineIntoAFolderOfItsOwn) {
  const std::vector<std::string> decks = example_decks();
  ASSERT_GT(decks.size(), 10u);
  std::map<std::string, std::string> owner;  // --out folder -> deck
  for (const std::string& deck : decks) {
    SCOPED_TRACE(deck);
    const DeckCommands c = deck_commands(deck);
    ASSERT_EQ(c.run_lines, 1);
    const std::vector<std::string> w = words(c.run.front());
    ASSERT_GE(w.size(), 5u) << c.run.front();
    EXPECT_EQ(w[0], "./build/lsma");
    EXPECT_EQ(w[1], "run");
    EXPECT_EQ(w[2], "examples/" + deck);
    const std::string out = option_value(w, "--out");
    ASSERT_FALSE(out.empty()) << c.run.front();
    EXPECT_EQ(out.rfind("out/", 0), 0u) << out;
    const auto [it, fresh] = owner.emplace(out, deck);
    EXPECT_TRUE(fresh) << out << " is also the folder of " << it->second;
  }
}

class ExampleDeck : public ::testing::TestWithParam<std::string> {};

// A run's folder: summary.json is there, is JSON, and does not say the run failed. (The
// energy ledger's checks are the run's findings, printed as warnings, not its state: the wave
// decks' pulses start from rest, and in their first steps |balance| passes 1 % of a work
// that is itself ~1e-6 of the final one.)
void expect_finished_run(const fs::path& out) {
  ASSERT_TRUE(fs::exists(out / "summary.json")) << out;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(out / "summary.json"));
  for (const char* key : {"status", "state"}) {
    if (j.contains(key)) {
      EXPECT_EQ(j[key].get<std::string>().find("fail"), std::string::npos) << j[key];
    }
  }
}

TEST_P(ExampleDeck, CommandsRunAsWritten) {
  const std::string deck = GetParam();
  const DeckCommands c = deck_commands(deck);
  ASSERT_FALSE(c.run.empty());
  const fs::path scratch = fs::temp_directory_path() /
                           ("lsma_example_" + identifier(deck) + "_" + std::to_string(::getpid()));
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  fs::create_directory_symlink(fs::path(LSMA_EXE).parent_path(), scratch / "build");
  fs::create_directory_symlink(kExamples, scratch / "examples");
  for (const std::string& cmd : c.run) {
    SCOPED_TRACE(cmd);
    const auto t0 = std::chrono::steady_clock::now();
    const std::string sh = "cd " + test::quoted(scratch.string()) + " && /bin/sh -c " +
                           test::quoted(cmd) + " >stdout.txt 2>stderr.txt";
    const int code = test::exit_status(std::system(sh.c_str()));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s: %.1f s\n", cmd.c_str(), seconds);
    ASSERT_EQ(code, 0) << test::read_text(scratch / "stderr.txt");
    const std::vector<std::string> w = words(cmd);
    ASSERT_GE(w.size(), 3u);
    if (w[1] == "run") {
      expect_finished_run(scratch / option_value(w, "--out"));
    } else if (w[1] == "crack") {
      EXPECT_TRUE(fs::exists(scratch / w[2] / "crack.json")) << w[2];
    }
  }
  if (!HasFailure()) fs::remove_all(scratch);
}

INSTANTIATE_TEST_SUITE_P(Examples, ExampleDeck, ::testing::ValuesIn(example_decks()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return identifier(fs::path(info.param).replace_extension().string());
                         });

}  // namespace
}  // namespace lsma

// --set overrides of a deck (io/deck.hpp, read_deck): an override is the value written in the
// deck, so the deck read with it equals the deck whose text holds the value (compared as the
// resolved deck, every default filled in); a bad override is refused as the deck would refuse
// the value, in one line that names the option instead of a line of the file.
#include <gtest/gtest.h>

#include <ostream>
#include <string>
#include <vector>

#include "lsma/core/error.hpp"
#include "lsma/io/deck.hpp"
#include "lsma/run/problem.hpp"

namespace {

// One material, a support and two loads (lines 1-3, 4-7, 8-10, 11-14, 15-17).
constexpr const char* base_deck =
    "[[material]]\nE = 1e9\nnu = 0.25\n"
    "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
    "[[support]]\nset = \"left\"\nfix = [\"u\", \"v\", \"phi\"]\n"
    "[[load]]\nset = \"right\"\nfy = -1.0\ntime = { kind = \"ramp\", t0 = 0.0, t1 = 1.0 }\n"
    "[[load]]\nset = \"top\"\nfx = 0.5\n";

// The resolved deck (the echo of summary.json), which holds every value read.
nlohmann::json resolved(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return lsma::parse_deck(text, "deck.toml", overrides).resolved();
}

// Replaces the one occurrence of `from` in the base deck by `to`: the deck as written by hand.
std::string edited(const std::string& from, const std::string& to) {
  std::string s = base_deck;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(s.find(from, at + 1), std::string::npos) << from << " is not unique";
  return s.replace(at, from.size(), to);
}

struct Written {
  const char* name;
  std::vector<std::string> overrides;
  std::string text;  // the same values written in the deck
};
void PrintTo(const Written& c, std::ostream* os) { *os << c.name; }

std::vector<Written> written_cases() {
  return {
      {"SectionTheDeckLacks",
       {"model.thickness=0.02"},
       std::string(base_deck) + "[model]\nthickness = 0.02\n"},
      {"KeyTheDeckHas", {"mesh.cells=[8, 4]"}, edited("cells = [4, 2]", "cells = [8, 4]")},
      {"SecondTableOfAnArray", {"load.2.fx=0.25"}, edited("fx = 0.5", "fx = 0.25")},
      {"KeyNewToATableOfAnArray",
       {"material.1.density=1000.0"},
       edited("E = 1e9\n", "E = 1e9\ndensity = 1000.0\n")},
      {"InsideAnInlineTable", {"load.1.time.t1=2.5"}, edited("t1 = 1.0", "t1 = 2.5")},
      {"ANewNamedSet",
       {"sets.tip.nearest=[2.0, 0.5]"},
       std::string(base_deck) + "[sets.tip]\nnearest = [2.0, 0.5]\n"},
      {"AnAnalysisTypeWithItsKeys",
       {"analysis.type=\"relaxation\"", "analysis.tolerance=1e-8"},
       std::string(base_deck) + "[analysis]\ntype = \"relaxation\"\ntolerance = 1e-8\n"},
      {"TheLastOfTwoWins",
       {"material.1.nu=0.2", "material.1.nu=0.35"},
       edited("nu = 0.25", "nu = 0.35")},
      {"AnInlineTableReplacesTheTable",
       {"load.1.time={kind = \"step\", t0 = 0.5}"},
       edited("time = { kind = \"ramp\", t0 = 0.0, t1 = 1.0 }",
              "time = { kind = \"step\", t0 = 0.5 }")},
      {"AnInlineTableReplacesATableOfAnArray",
       {"load.2={set = \"bottom\", fy = 2.0}"},
       edited("[[load]]\nset = \"top\"\nfx = 0.5\n", "[[load]]\nset = \"bottom\"\nfy = 2.0\n")},
      {"AWholeArrayReplaced",
       {"support.1.fix=[\"u\", \"v\"]"},
       edited("fix = [\"u\", \"v\", \"phi\"]", "fix = [\"u\", \"v\"]")},
  };
}

class OverrideAsWritten : public ::testing::TestWithParam<Written> {};

TEST_P(OverrideAsWritten, EqualsTheDeckWithTheValueWritten) {
  const Written& c = GetParam();
  const nlohmann::json by_hand = resolved(c.text);
  const nlohmann::json overridden = resolved(base_deck, c.overrides);
  EXPECT_EQ(overridden, by_hand) << "overridden: " << overridden.dump()
                                 << "\nwritten: " << by_hand.dump();
  EXPECT_NE(overridden, resolved(base_deck)) << "the override changed nothing";
}

INSTANTIATE_TEST_SUITE_P(Set, OverrideAsWritten, ::testing::ValuesIn(written_cases()),
                         [](const ::testing::TestParamInfo<Written>& i) {
                           return std::string(i.param.name);
                         });

TEST(Overrides, AreKeptAsGivenInOrder) {
  const std::vector<std::string> o = {"material.1.nu=0.2", "model.thickness=0.5"};
  EXPECT_EQ(lsma::parse_deck(base_deck, "deck.toml", o).overrides, o);
  EXPECT_TRUE(lsma::parse_deck(base_deck, "deck.toml").overrides.empty());
}

// The deck's own errors keep their file positions when overrides are given.
TEST(Overrides, LeaveTheDecksOwnErrorsAtTheirLines) {
  try {
    (void)lsma::parse_deck(std::string(base_deck) + "[model]\nthicknes = 1\n", "deck.toml",
                           {"model.thickness=0.5"});
    FAIL() << "accepted";
  } catch (const lsma::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("deck.toml:19:1: unknown key 'model.thicknes'", 0), 0u)
        << e.what();
  }
}

struct BadSet {
  const char* name;
  std::string set;
  std::vector<std::string> phrases;
  bool problem = false;  // refused by build_problem (needs the mesh), not by parse_deck
};
void PrintTo(const BadSet& c, std::ostream* os) { *os << c.name; }

const std::vector<BadSet> bad_sets = {
    {"NoEquals", "model.thickness", {"expected section.key=value", "no '=' given"}},
    {"BareWordIsNoTomlValue", "analysis.type=dynamic", {"TOML value", "a string is quoted"}},
    {"EmptyValue", "model.thickness=", {"TOML value"}},
    {"NoKey", "=1", {"TOML value"}},
    {"UnknownKey", "model.thicknes=0.1", {"unknown key 'model.thicknes'", "'model.thickness'"}},
    {"UnknownSection", "modle.thickness=0.1", {"unknown key 'modle'"}},
    {"WrongType", "model.thickness=\"thin\"", {"key 'model.thickness'", "expected a number"}},
    {"StringsForIntegers", "mesh.cells=[\"4\", 2]", {"key 'mesh.cells'"}},
    {"OutOfRange", "model.thickness=-1", {"key 'model.thickness'", "must be > 0 (got -1)"}},
    {"UnknownName", "model.element=\"q4\"", {"key 'model.element'", "is not one of"}},
    {"KeyOfAnotherAnalysisType", "analysis.end_time=1.0", {"key 'analysis.end_time'", "only for"}},
    {"ArrayOfTablesWithoutANumber", "load.fx=3.0", {"[[load]] is an array of tables", "load.1.fx"}},
    {"ArrayOfTablesNumberZero", "load.0.fx=3.0", {"the deck has 2 [[load]] tables (1 to 2)"}},
    {"ArrayOfTablesNumberPastTheEnd",
     "material.2.E=3e9",
     {"key 'material.2'", "the deck has 1 [[material]] table (1 to 1)", "it makes none"}},
    {"ArrayOfTablesTheDeckLacks", "stop.1.at_time=0.5", {"the deck has no [[stop]] table"}},
    {"ArrayOfTablesEntryGivenAsAValue", "load.1=3.0", {"is not a value", "load.1.KEY=VALUE"}},
    {"UnknownKeyOfAnArraysTable", "load.2.fxx=3.0", {"unknown key 'load[2].fxx'"}},
    {"ARuleBetweenKeys",
     "material.1.tensile_strength=3e6",
     {"key 'material[1].tensile_strength'", "fracture_energy"}},
    // Checked against the mesh in build_problem, still named by the option.
    {"UnknownSetAgainstTheMesh", "support.1.set=\"clamp\"", {"key 'support[1].set'"}, true},
};

class OverrideRefused : public ::testing::TestWithParam<BadSet> {};

TEST_P(OverrideRefused, InOneLineNamingTheOptionAndTheKey) {
  const BadSet& c = GetParam();
  std::string message;
  try {
    const lsma::Deck deck = lsma::parse_deck(base_deck, "deck.toml", {"material.1.nu=0.2", c.set});
    ASSERT_TRUE(c.problem) << "parse_deck accepted --set " << c.set;
    (void)lsma::build_problem(deck);
    FAIL() << "build_problem accepted --set " << c.set;
  } catch (const lsma::InputError& e) {
    message = e.what();
  }
  // The option, as given, is the position; not the deck file and not the other override.
  const std::string prefix = "--set " + c.set + ": ";
  EXPECT_EQ(message.rfind(prefix, 0), 0u) << "message: " << message;
  for (const std::string& p : c.phrases)
    EXPECT_NE(message.find(p), std::string::npos) << "message: " << message << "\nmissing: " << p;
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
}

INSTANTIATE_TEST_SUITE_P(Set, OverrideRefused, ::testing::ValuesIn(bad_sets),
                         [](const ::testing::TestParamInfo<BadSet>& i) {
                           return std::string(i.param.name);
                         });

}  // namespace

// Strict deck validation: every bad input gives an InputError whose message starts with
// "bad.toml:LINE:COL:" and names the key. One table row per case, so adding a case is one
// line of data; the expected positions are counted by hand from the text (1-based, at the
// value, at the key for unknown keys, at the table header when a key is missing).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "lsma/core/error.hpp"
#include "lsma/io/deck.hpp"
#include "lsma/io/key_table.hpp"
#include "lsma/run/dynamic_run.hpp"
#include "lsma/run/problem.hpp"
#include "lsma/run/static_run.hpp"

namespace {

enum class Level { deck, problem };  // parse_deck alone, or parse_deck + build_problem

struct BadDeck {
  const char* name;
  Level level;
  const char* toml;
  std::size_t line;
  std::size_t column;                 // 0: only the line is checked
  std::vector<std::string> expected;  // the key, and the phrase
};

// gtest prints parameters on failure; the name says which row failed.
void PrintTo(const BadDeck& c, std::ostream* os) { *os << c.name; }

// Shared lines 1-3 and 4-7 of most decks, spelled out in each text so positions stay visible:
//   1 [[material]]  2 E = 1e9  3 nu = 0.25
//   4 [mesh]  5 kind = "rectangle"  6 size = [2.0, 1.0]  7 cells = [4, 2]
// The first 12 lines of the [[wall]] cases: a dynamic analysis and a wall named "w".
#define WALL_DECK                                                     \
  "[[material]]\nE = 1e9\nnu = 0.25\n"                                \
  "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n" \
  "[analysis]\ntype = \"dynamic\"\nend_time = 1.0\n"                  \
  "[[wall]]\nname = \"w\"\n"

const std::vector<BadDeck> bad_decks = {
    // --- TOML itself -------------------------------------------------------------------
    {"TomlSyntaxErrorIsRefused",
     Level::deck,
     "[model\nelement = \"lsma\"\n",
     1,
     7,
     {"TOML syntax error"}},
    {"RedefinedKeyIsRefused",
     Level::deck,
     "[model]\nthickness = 1\nthickness = 2\n",
     3,
     13,
     {"TOML syntax error", "thickness"}},

    // --- unknown keys ------------------------------------------------------------------
    {"UnknownTopLevelKeyIsRefused",
     Level::deck,
     "titel = \"x\"\n[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n",
     1,
     1,
     {"unknown key 'titel'"}},
    {"UnknownKeyInModelIsRefused",
     Level::deck,
     "[model]\nelement = \"lsma\"\nthicknes = 2\n",
     3,
     1,
     {"unknown key 'model.thicknes'"}},
    {"UnknownKeyInMaterialIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\nrho = 7800\n",
     4,
     1,
     {"unknown key 'material[1].rho'"}},
    {"UnknownKeyInMeshIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n  diagonals = \"crossed\"\n",
     8,
     3,
     {"unknown key 'mesh.diagonals'"}},
    {"UnknownKeyInSupportIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[support]]\nset = \"left\"\nfix = [\"u\"]\nw = 0.0\n",
     11,
     1,
     {"unknown key 'support[1].w'"}},

    // --- wrong types -------------------------------------------------------------------
    {"StringForEIsRefused",
     Level::deck,
     "[[material]]\nE = \"200e9\"\nnu = 0.3\n",
     2,
     5,
     {"material[1].E", "expected a number, got a string"}},
    {"NumberForTitleIsRefused",
     Level::deck,
     "title = 3\n",
     1,
     9,
     {"'title'", "expected a string, got an integer"}},
    {"StringForOutputVtuIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[output]\nvtu = \"yes\"\n",
     9,
     7,
     {"output.vtu", "expected true or false"}},
    {"UnknownVtuFormatIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[output]\n"
     "vtu_format = \"hdf5\"\n",
     9,
     14,
     {"output.vtu_format", "\"hdf5\" is not one of \"binary\", \"ascii\""}},
    {"UnknownVtuPrecisionIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[output]\n"
     "vtu_precision = \"float16\"\n",
     9,
     17,
     {"output.vtu_precision", "\"float16\" is not one of \"float32\", \"float64\""}},
    {"VtuPrecisionOfAsciiFilesIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[output]\n"
     "vtu_format = \"ascii\"\nvtu_precision = \"float64\"\n",
     10,
     17,
     {"output.vtu_precision", "applies to vtu_format = \"binary\" only"}},
    {"FloatCellCountsAreRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4.0, 2]\n",
     7,
     9,
     {"mesh.cells", "array of 2 integers"}},

    // --- out-of-range values -----------------------------------------------------------
    {"NegativeEIsRefused",
     Level::deck,
     "[[material]]\nE = -1.0\nnu = 0.3\n",
     2,
     5,
     {"material[1].E", "must be > 0"}},
    {"ZeroEIsRefused",
     Level::deck,
     "[[material]]\nE = 0\nnu = 0.3\n",
     2,
     5,
     {"material[1].E", "must be > 0"}},
    {"NuAtHalfInPlaneStrainIsRefused",
     Level::deck,
     "[model]\nplane = \"strain\"\n[[material]]\nE = 1e9\nnu = 0.5\n",
     5,
     6,
     {"material[1].nu", "(-1, 0.5) for plane strain"}},
    // The message echoes the value as given, not rounded to six decimals.
    {"NuJustAboveHalfIsRefusedShowingItsValue",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.5000001\n",
     3,
     6,
     {"material[1].nu", "0.5000001 is outside"}},
    {"NuAtMinusOneIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = -1\n",
     3,
     6,
     {"material[1].nu", "(-1, 0.5] for plane stress"}},
    {"NuAboveHalfInPlaneStressIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.6\n",
     3,
     6,
     {"material[1].nu", "for plane stress"}},
    {"ZeroThicknessIsRefused",
     Level::deck,
     "[model]\nthickness = 0\n",
     2,
     13,
     {"model.thickness", "must be > 0"}},
    {"NegativeThicknessIsRefused",
     Level::deck,
     "[model]\nthickness = -0.1\n",
     2,
     13,
     {"model.thickness", "must be > 0"}},
    {"NegativeDensityIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.3\ndensity = -1\n",
     4,
     11,
     {"material[1].density", "must be >= 0"}},
    {"InfiniteEIsRefused",
     Level::deck,
     "[[material]]\nE = inf\nnu = 0.3\n",
     2,
     5,
     {"material[1].E", "finite"}},
    {"NonPositiveSizeIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [0.0, 1.0]\ncells = [4, 2]\n",
     6,
     8,
     {"mesh.size", "must be > 0"}},
    {"FewerThanTwoPointsAreRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\npoints = [1, 5]\n",
     7,
     10,
     {"mesh.points", ">= 2"}},
    {"ZeroCellsAreRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 0]\n",
     7,
     9,
     {"mesh.cells", ">= 1"}},
    // The product of huge counts used to overflow before the size check.
    {"HugeCountsAreRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [9223372036854775807, 2]\n",
     7,
     9,
     {"mesh.cells", "more than"}},
    {"BoxWithXminAboveXmaxIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[sets.a]\nbox = [1.0, 0.0, 0.0, 1.0]\n",
     9,
     7,
     {"sets.a.box", "xmin <= xmax"}},

    // --- missing required keys and tables ----------------------------------------------
    {"MissingMaterialIsRefused",
     Level::deck,
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n",
     1,
     1,
     {"[[material]]", "at least one material"}},
    {"MissingEIsRefused",
     Level::deck,
     "[model]\nplane = \"stress\"\n[[material]]\nnu = 0.3\n",
     3,
     1,
     {"material[1].E", "missing"}},
    {"MissingNuIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\n",
     1,
     1,
     {"material[1].nu", "missing"}},
    {"MissingMeshIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n",
     1,
     1,
     {"[mesh]", "missing"}},
    {"MissingMeshKindIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n[mesh]\nsize = [2.0, 1.0]\ncells = [4, 2]\n",
     4,
     1,
     {"mesh.kind", "missing"}},
    {"MissingSizeIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n[mesh]\nkind = \"rectangle\"\ncells = [4, 2]\n",
     4,
     1,
     {"mesh.size", "missing"}},
    {"MissingSupportSetIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[[support]]\nfix = "
     "[\"u\"]\n",
     8,
     1,
     {"support[1].set", "missing"}},
    {"ProbeWithoutQuantityIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[probe]]\nname = \"tip\"\nset = \"right\"\n",
     8,
     1,
     {"probe[1].quantity", "missing"}},

    // --- choices and combinations ------------------------------------------------------
    {"UnknownElementIsRefused",
     Level::deck,
     "[model]\nelement = \"q4\"\n",
     2,
     11,
     {"model.element", "\"q4\" is not one of \"lsma\", \"cst\", \"born\", \"opt\""}},
    {"UnknownMeshKindIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n[mesh]\nkind = \"quad\"\n",
     5,
     8,
     {"mesh.kind", "is not one of \"rectangle\", \"gmsh\""}},
    {"PointsAndCellsTogetherAreRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\npoints = [5, 3]\ncells = [4, 2]\n",
     8,
     9,
     {"mesh.cells", "exactly one of 'points'"}},
    {"NeitherPointsNorCellsIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\n",
     4,
     1,
     {"mesh.points", "exactly one of 'points'"}},
    {"UnknownDiagonalIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\ndiagonal = \"zigzag\"\n",
     8,
     12,
     {"mesh.diagonal", "\"zigzag\" is not one of"}},
    {"SetWithTwoSelectorsIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[sets.a]\ngroup = \"left\"\nnearest = [0.0, 0.0]\n",
     8,
     1,
     {"sets.a", "exactly one of 'group', 'box' or 'nearest'"}},
    {"SupportPrescribingNothingIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[[support]]\nset = "
     "\"left\"\n",
     9,
     7,
     {"support[1].set", "prescribes nothing"}},
    {"FixWithUnknownDofIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[support]]\nset = \"left\"\nfix = [\"u\", \"w\"]\n",
     10,
     7,
     {"support[1].fix", "\"w\" is not one of"}},
    {"FixAndNonzeroValueOfOneDofAreRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[support]]\nset = \"left\"\nu = 0.1\nfix = [\"u\"]\n",
     11,
     7,
     {"support[1].fix", "both fixed"}},
    {"UnknownLoadTypeIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[load]]\nset = \"right\"\ntype = \"pressure\"\n",
     10,
     8,
     {"load[1].type", "\"pressure\" is not one of"}},
    {"TractionWithFxIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[load]]\nset = \"right\"\ntype = \"traction\"\nfx = 1.0\n",
     11,
     1,
     {"key 'load[1].fx' is only for type = \"total\" or \"nodal\""}},
    {"MomentWithCstModelIsRefused",
     Level::deck,
     "[model]\nelement = \"cst\"\n[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[load]]\nset = \"right\"\nmoment = 1.0\n",
     12,
     10,
     {"load[1].moment", "cst"}},
    // --- nonlinear analysis and follower loads ------------------------------------------
    {"FollowerLoadInALinearAnalysisIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[load]]\nset = \"top\"\ntype = \"follower\"\nq = 1.0\n",
     10,
     8,
     {"load[1].type", "needs [analysis] type = \"nonlinear\""}},
    {"FollowerLoadWithoutQIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[load]]\nset = \"top\"\ntype = \"follower\"\n[analysis]\ntype = \"nonlinear\"\n",
     8,
     1,
     {"load[1].q"}},
    {"FollowerLoadWithFxIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[load]]\nset = \"top\"\ntype = \"follower\"\nq = 1.0\nfx = 1.0\n[analysis]\ntype = "
     "\"nonlinear\"\n",
     12,
     1,
     {"key 'load[1].fx' is only for type = \"total\" or \"nodal\""}},
    {"LoadStepsBelowOneAreRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[analysis]\ntype = \"nonlinear\"\nload_steps = 0\n",
     10,
     14,
     {"analysis.load_steps", "must lie in [1, 1e+12] (got 0)"}},
    {"NodeFrameForcesWithCstAreRefused",
     Level::deck,
     "[model]\nelement = \"cst\"\n"
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[analysis]\ntype = \"nonlinear\"\nforces = \"node_frame\"\n",
     12,
     10,
     {"analysis.forces", "cst"}},
    {"UnknownForcesAreRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[analysis]\ntype = \"nonlinear\"\nforces = \"beam\"\n",
     10,
     10,
     {"analysis.forces", "\"beam\" is not one of"}},
    {"BornModelInANonlinearAnalysisIsRefused",
     Level::deck,
     "[model]\nelement = \"born\"\n"
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[analysis]\ntype = \"nonlinear\"\n",
     11,
     8,
     {"analysis.type", "born", "not objective"}},
    {"HugeMaxIterationsAreRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[analysis]\ntype = \"nonlinear\"\nmax_iterations = 4294967297\n",
     10,
     18,
     {"analysis.max_iterations", "[1, 100000]"}},
    {"LoadStepsInALinearAnalysisAreRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[analysis]\ntype = \"static\"\nload_steps = 5\n",
     10,
     1,
     {"key 'analysis.load_steps' is only for type = \"nonlinear\""}},
    {"DuplicateProbeNameIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[probe]]\nname = \"tip\"\nset = \"right\"\nquantity = \"v\"\n"
     "[[probe]]\nname = \"tip\"\nset = \"right\"\nquantity = \"u\"\n",
     13,
     8,
     {"probe[2].name", "defined twice"}},
    {"SectionRotationWithMaxIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[probe]]\nname = \"rot\"\nset = \"right\"\nquantity = \"section_rotation\"\nstat = "
     "\"max\"\n",
     12,
     8,
     {"probe[1].stat", "use stat = \"mean\""}},
    {"UnknownAnalysisTypeIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"implicit\"\n",
     9,
     8,
     {"analysis.type", "\"implicit\" is not one of \"static\", \"dynamic\", \"relaxation\""}},
    {"DynamicAnalysisWithoutEndTimeIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\n",
     8,
     1,
     {"analysis.end_time", "missing"}},
    {"NegativeTimeStepIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\n"
     "end_time = 1e-3\ndt = -1e-7\n",
     11,
     6,
     {"analysis.dt", "must be > 0"}},
    {"RampEndingBeforeItStartsIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[load]]\nset = \"right\"\nfx = 1.0\ntime = { kind = \"ramp\", t0 = 2.0, t1 = 1.0 }\n",
     11,
     40,
     {"load[1].time.t1", "t1 > t0"}},
    {"UnknownTimeFunctionKindIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[load]]\nset = \"right\"\nfx = 1.0\ntime = { kind = \"sine\" }\n",
     11,
     17,
     {"load[1].time.kind", "\"sine\" is not one of"}},
    {"TableTimesNotIncreasingAreRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[load]]\nset = \"right\"\nfx = 1.0\ntime = { kind = \"table\", times = [0.0, 0.0], values = "
     "[1.0, 2.0] }\n",
     11,
     34,
     {"load[1].time.times", "increase strictly"}},
    // --- fracture ------------------------------------------------------------------------
    {"NegativeCriticalStrainIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = -1e-4\n",
     4,
     19,
     {"material[1].critical_strain", "must be >= 0 (got -0.0001)", "never breaks"}},
    {"TensileStrengthWithoutFractureEnergyIsRefused",
     Level::deck,
     "[[material]]\nE = 30e9\nnu = 0.2\ntensile_strength = 3e6\n",
     4,
     20,
     {"material[1].tensile_strength", "needs both tensile_strength and fracture_energy"}},
    {"SofteningTogetherWithCriticalStrainIsRefused",
     Level::deck,
     "[[material]]\nE = 30e9\nnu = 0.2\ntensile_strength = 3e6\nfracture_energy = 100.0\n"
     "critical_strain = 1e-4\n",
     6,
     19,
     {"material[1].critical_strain", "not both"}},
    {"NegativeFractureEnergyIsRefused",
     Level::deck,
     "[[material]]\nE = 30e9\nnu = 0.2\ntensile_strength = 3e6\nfracture_energy = -1.0\n",
     5,
     19,
     {"material[1].fracture_energy", "must be >= 0"}},
    {"EquivalentStrainWithoutTensileStrengthIsRefused",
     Level::deck,
     "[[material]]\nE = 30e9\nnu = 0.2\nequivalent_strain = \"rankine\"\n",
     4,
     21,
     {"material[1].equivalent_strain", "give it with tensile_strength and fracture_energy"}},
    {"UnknownEquivalentStrainIsRefused",
     Level::deck,
     "[[material]]\nE = 30e9\nnu = 0.2\ntensile_strength = 3e6\nfracture_energy = 100.0\n"
     "equivalent_strain = \"mazars\"\n",
     6,
     21,
     {"material[1].equivalent_strain", "\"mazars\" is not one of", "\"rankine\""}},
    {"RateLawWithoutTensileStrengthIsRefused",
     Level::deck,
     "[[material]]\nE = 30e9\nnu = 0.2\ncritical_strain = 1e-4\nrate_law = \"fib_mc2010\"\n",
     5,
     12,
     {"material[1].rate_law", "give it with tensile_strength and fracture_energy"}},
    {"UnknownRateLawIsRefused",
     Level::deck,
     "[[material]]\nE = 30e9\nnu = 0.2\ntensile_strength = 3e6\nfracture_energy = 100.0\n"
     "rate_law = \"fib\"\n",
     6,
     12,
     {"material[1].rate_law", "\"fib\" is not one of", "\"fib_mc2010\""}},
    {"RateLawInAStaticAnalysisIsRefused",
     Level::deck,
     "[[material]]\nE = 30e9\nnu = 0.2\ntensile_strength = 3e6\nfracture_energy = 100.0\n"
     "rate_law = \"fib_mc2010\"\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [0.1, 0.05]\ncells = [4, 2]\n",
     6,
     12,
     {"material[1].rate_law", "needs [analysis] type = \"dynamic\"", "no strain rate"}},
    {"RateLawInASequentiallyLinearAnalysisIsRefused",
     Level::deck,
     "[[material]]\nE = 30e9\nnu = 0.2\ntensile_strength = 3e6\nfracture_energy = 100.0\n"
     "rate_law = \"fib_mc2010\"\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [0.1, 0.05]\ncells = [4, 2]\n[fracture]\n"
     "[analysis]\ntype = \"sequentially_linear\"\n",
     6,
     12,
     {"material[1].rate_law", "needs [analysis] type = \"dynamic\""}},
    {"SofteningTrianglesLargerThanTwiceTheCharacteristicLengthAreRefused",
     Level::problem,
     "[[material]]\nE = 30e9\nnu = 0.2\ntensile_strength = 3e6\nfracture_energy = 100.0\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [2, 1]\n",
     1,
     1,
     {"material[1].fracture_energy", "side of 1.414213562 m reaches 2 l_ch",
      "refine the mesh below 0.6666666667 m"}},
    {"FractureInStaticAnalysisIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[fracture]\n",
     9,
     1,
     {"[fracture]", "needs [analysis] type = \"dynamic\" or \"sequentially_linear\""}},
    {"SequentiallyLinearWithoutFractureIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\n"
     "type = \"sequentially_linear\"\n",
     9,
     1,
     {"analysis.type", "needs a [fracture] table"}},
    {"SawToothRatioOfOneIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\n"
     "type = \"sequentially_linear\"\nsaw_tooth_ratio = 1.0\n[fracture]\n",
     11,
     19,
     {"analysis.saw_tooth_ratio"}},
    {"SawToothRatioInADynamicAnalysisIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\n"
     "type = \"dynamic\"\nend_time = 1e-3\nsaw_tooth_ratio = 1.5\n[fracture]\n",
     12,
     1,
     {"analysis.saw_tooth_ratio"}},
    {"SequentiallyLinearWithThePrincipalMeasureIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\n"
     "type = \"sequentially_linear\"\n[fracture]\nmeasure = \"principal\"\n",
     11,
     1,
     {"[fracture]", "normal strain only"}},
    {"SequentiallyLinearWithOptIsRefused",
     Level::deck,
     "[model]\nelement = \"opt\"\n[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\n"
     "type = \"sequentially_linear\"\n[fracture]\n",
     13,
     1,
     {"[fracture]", "\"lsma\" or \"cst\""}},
    {"StopAtTimeInASequentiallyLinearAnalysisIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\n"
     "type = \"sequentially_linear\"\n[fracture]\n[[stop]]\nat_time = 1.0\n",
     13,
     11,
     {"stop[1].at_time", "has no time"}},
    {"FractureWithoutABreakableMaterialIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\n"
     "end_time = 1e-3\n[fracture]\nmeasure = \"normal\"\n",
     11,
     1,
     {"[fracture]", "no material can break"}},
    {"FractureWithTheBornModelIsRefused",
     Level::deck,
     "[model]\nelement = \"born\"\n[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\n"
     "end_time = 1e-3\n[fracture]\n",
     14,
     1,
     {"[fracture]", "\"born\" cannot break"}},
    {"UnknownStrainMeasureIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\n"
     "end_time = 1e-3\n[fracture]\nmeasure = \"shear\"\n",
     13,
     11,
     {"fracture.measure", "\"shear\" is not one of \"normal\", \"principal\""}},
    {"NegativeWeibullModulusIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\n"
     "end_time = 1e-3\n[fracture]\nweibull_modulus = -2\n",
     13,
     19,
     {"fracture.weibull_modulus", "must be >= 0"}},
    {"NegativeWeibullSeedIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\n"
     "end_time = 1e-3\n[fracture]\nweibull_seed = -1\n",
     13,
     16,
     {"fracture.weibull_seed", "must be >= 0"}},
    {"UnknownKeyInFractureIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\n"
     "end_time = 1e-3\n[fracture]\ncriterion = \"normal\"\n",
     13,
     1,
     {"unknown key 'fracture.criterion'"}},
    // Lines 1-4 material (breakable), 5-8 mesh, 9-11 [analysis] dynamic with end_time.
    {"DtAndDtSafetyTogetherAreRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\nend_time = 1e-3\n"
     "dt = 1e-7\ndt_safety = 0.3\n",
     13,
     13,
     {"analysis.dt_safety", "'analysis.dt'", "not both"}},
    {"DtSafetyAboveOneIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\nend_time = 1e-3\n"
     "dt_safety = 1.5\n",
     12,
     13,
     {"analysis.dt_safety", "must lie in (0, 1] (got 1.5)"}},
    {"DtSafetyOfZeroIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\nend_time = 1e-3\n"
     "dt_safety = 0\n",
     12,
     13,
     {"analysis.dt_safety", "must lie in (0, 1]"}},
    {"DtSafetyInAStaticAnalysisIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"static\"\ndt_safety = 0.3\n",
     10,
     1,
     {"key 'analysis.dt_safety' is only for type = \"dynamic\""}},
    {"RotationByLessThanAQuarterTurnIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\nrotate = 45\n",
     8,
     10,
     {"mesh.rotate", "45 is not a multiple of 90"}},
    {"RotationCentreOfOneNumberIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\nrotate = 90\n"
     "rotate_about = [1.0]\n",
     9,
     16,
     {"mesh.rotate_about"}},
    {"StopWithoutFractureIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\nend_time = 1e-3\n[[stop]]\nbreak_in = [0.0, 0.0, 2.0, 0.1]\n",
     12,
     12,
     {"stop[1].break_in", "only with a [fracture] table"}},
    {"StopInAStaticAnalysisIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[stop]]\nbreak_in = [0.0, 0.0, 2.0, 0.1]\n",
     9,
     12,
     {"stop[1].break_in", "needs [analysis] type = \"dynamic\""}},
    {"StopBoxInsideOutIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\nend_time = 1e-3\n"
     "[fracture]\n[[stop]]\nbreak_in = [2.0, 0.0, 0.0, 0.1]\n",
     14,
     12,
     {"stop[1].break_in", "xmin <= xmax"}},
    {"StopWithoutACriterionIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\nend_time = 1e-3\n"
     "[fracture]\n[[stop]]\nname = \"edge\"\n",
     13,
     1,
     {"key 'stop[1]'", "no stop criterion", "'break_in'", "'at_time'"}},
    // Refused at the criterion that comes second in the file (not in the alphabet).
    {"StopWithTwoCriteriaIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\nend_time = 1e-3\n"
     "[fracture]\n[[stop]]\nbreak_in = [0.0, 0.0, 2.0, 0.1]\nat_time = 1e-4\n",
     15,
     11,
     {"stop[1].at_time", "exactly one criterion", "'break_in' is given too"}},
    {"StopCountBelowOneIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\nend_time = 1e-3\n"
     "[fracture]\n[[stop]]\nbroken_at_least = 0\n",
     14,
     19,
     {"stop[1].broken_at_least", "must be >= 1 (got 0)"}},
    {"StopCountWithoutFractureIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\nend_time = 1e-3\n[[stop]]\nbroken_at_least = 5\n",
     12,
     19,
     {"stop[1].broken_at_least", "only with a [fracture] table"}},
    {"StopAtTimeAfterTheEndIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\nend_time = 1e-3\n[[stop]]\nat_time = 2e-3\n",
     12,
     11,
     {"stop[1].at_time", "after analysis.end_time"}},
    {"StopAtTimeNotPositiveIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\nend_time = 1e-3\n[[stop]]\nat_time = 0.0\n",
     12,
     11,
     {"stop[1].at_time", "must be > 0"}},
    {"StopOnAnUnknownProbeIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[probe]]\nname = \"tip\"\nset = \"right\"\nquantity = \"v\"\n"
     "[analysis]\ntype = \"dynamic\"\nend_time = 1e-3\n"
     "[[stop]]\nprobe = \"tipp\"\nbelow_fraction_of_peak = 0.5\n",
     16,
     9,
     {"stop[1].probe", "\"tipp\" is not a [[probe]]", "\"tip\""}},
    {"StopFractionAboveOneIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[probe]]\nname = \"tip\"\nset = \"right\"\nquantity = \"v\"\n"
     "[analysis]\ntype = \"dynamic\"\nend_time = 1e-3\n"
     "[[stop]]\nprobe = \"tip\"\nbelow_fraction_of_peak = 1.5\n",
     17,
     26,
     {"stop[1].below_fraction_of_peak", "must lie in (0, 1) (got 1.5)"}},
    {"StopFractionZeroIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[probe]]\nname = \"tip\"\nset = \"right\"\nquantity = \"v\"\n"
     "[analysis]\ntype = \"dynamic\"\nend_time = 1e-3\n"
     "[[stop]]\nprobe = \"tip\"\nbelow_fraction_of_peak = 0\n",
     17,
     26,
     {"stop[1].below_fraction_of_peak", "must lie in (0, 1) (got 0)"}},
    {"StopProbeWithoutAFractionIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[probe]]\nname = \"tip\"\nset = \"right\"\nquantity = \"v\"\n"
     "[analysis]\ntype = \"dynamic\"\nend_time = 1e-3\n"
     "[[stop]]\nprobe = \"tip\"\n",
     15,
     1,
     {"stop[1].below_fraction_of_peak", "missing"}},
    {"StopFractionWithoutAProbeIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[probe]]\nname = \"tip\"\nset = \"right\"\nquantity = \"v\"\n"
     "[analysis]\ntype = \"dynamic\"\nend_time = 1e-3\n"
     "[[stop]]\nat_time = 1e-4\nbelow_fraction_of_peak = 0.5\n",
     17,
     26,
     {"stop[1].below_fraction_of_peak", "modifies the 'probe' criterion only"}},
    {"StopRowsBelowOneIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[probe]]\nname = \"tip\"\nset = \"right\"\nquantity = \"v\"\n"
     "[analysis]\ntype = \"dynamic\"\nend_time = 1e-3\n"
     "[[stop]]\nprobe = \"tip\"\nbelow_fraction_of_peak = 0.5\nrows_below = 0\n",
     18,
     14,
     {"stop[1].rows_below", "must be >= 1 (got 0)"}},
    {"StopProbeRuleInAStaticAnalysisIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[probe]]\nname = \"tip\"\nset = \"right\"\nquantity = \"v\"\n"
     "[[stop]]\nprobe = \"tip\"\nbelow_fraction_of_peak = 0.5\n",
     13,
     9,
     {"stop[1].probe", "needs [analysis] type = \"dynamic\""}},
    {"MisspeltStopBoxIsNamed",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\ncritical_strain = 1e-4\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\nend_time = 1e-3\n"
     "[fracture]\n[[stop]]\nbrake_in = [0.0, 0.0, 2.0, 0.1]\n",
     14,
     1,
     {"unknown key 'stop[1].brake_in'", "did you mean 'stop[1].break_in'"}},
    // --- force probes ----------------------------------------------------------------
    {"ForceProbeWithAStatisticIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[probe]]\nname = \"r\"\nset = \"left\"\nquantity = \"reaction_y\"\nstat = \"max\"\n",
     12,
     8,
     {"probe[1].stat", "reaction_y is a sum over the set"}},
    {"PointOfADisplacementProbeIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[probe]]\nname = \"r\"\nset = \"left\"\nquantity = \"internal_x\"\nabout = [0.0, 0.0]\n",
     12,
     9,
     {"probe[1].about", "only moments", "not internal_x"}},
    {"PointWithOneNumberIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[probe]]\nname = \"m\"\nset = \"left\"\nquantity = \"reaction_moment\"\nabout = [1.0]\n",
     12,
     9,
     {"probe[1].about"}},
    {"MotionInStaticAnalysisIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[motion]]\nset = \"right\"\ndof = \"u\"\nvalue = 0.3\n[analysis]\ntype = \"static\"\n",
     13,
     8,
     {"analysis.type", "need type = \"dynamic\""}},
    // No [analysis] table: the static default, which refuses histories as type = "static"
    // does.
    {"MotionWithoutAnAnalysisTableIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[motion]]\nset = \"right\"\ndof = \"u\"\nvalue = 0.3\n",
     8,
     1,
     {"motion[1]", "need [analysis] type = \"dynamic\"", "no [analysis] table"}},
    // Step counts (io/deck.hpp, max_steps): end_time / dt beyond 1e12 steps, refused when the
    // deck gives dt; and the counts of the static analyses and the output intervals.
    {"TimeStepTooSmallForTheEndTimeIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\n"
     "end_time = 1e-3\ndt = 1e-300\n",
     10,
     12,
     {"analysis.end_time", "= 1e+297 steps", "more than the 1e+12 steps a run may take"}},
    {"EndTimeOfMoreThanMaxStepsIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\n"
     "end_time = 1e30\ndt = 1e-6\n",
     10,
     12,
     {"analysis.end_time", "1e+36 steps"}},
    {"MassDampingBeyondTheDampedStabilityIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"dynamic\"\n"
     "end_time = 1e-3\ndt = 1e-6\nmass_damping = 1e12\n",
     12,
     16,
     {"analysis.mass_damping", "alpha dt = 1e+12 /s x 1e-06 s (analysis.dt) = 1000000",
      "unless alpha dt < 0.6", "alpha must be < 600000 /s"}},
    {"LoadStepsBeyondMaxStepsAreRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"nonlinear\"\nload_steps = 9223372036854775807\n",
     10,
     14,
     {"analysis.load_steps", "must lie in [1, 1e+12]"}},
    {"RelaxationIterationsBeyondMaxStepsAreRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[analysis]\ntype = "
     "\"relaxation\"\nmax_iterations = 1000000000001\n",
     10,
     18,
     {"analysis.max_iterations", "must lie in [1, 1e+12]"}},
    {"CsvIntervalBeyondMaxStepsIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[output]\n"
     "csv_interval = 2000000000000\n",
     9,
     16,
     {"output.csv_interval", "must lie in [1, 1e+12]"}},
    {"MotionOfPhiInCstIsRefused",
     Level::deck,
     "[model]\nelement = \"cst\"\n[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[motion]]\nset = \"right\"\ndof = \"phi\"\nvalue = 0.3\n",
     12,
     7,
     {"motion[1].dof", "no rotation DOF"}},
    {"TwoDefaultMaterialsAreRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n[[material]]\nE = 2e9\nnu = 0.3\n",
     5,
     5,
     {"material[2]", "only one default material"}},
    {"TwoMaterialsForOneRegionAreRefused",
     Level::deck,
     "[[material]]\nregion = \"a\"\nE = 1e9\nnu = 0.25\n[[material]]\nregion = \"a\"\nE = 2e9\nnu "
     "= 0.3\n",
     6,
     10,
     {"material[2].region", "already has a material"}},
    {"MissingGmshFileIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n[mesh]\nkind = \"gmsh\"\nfile = \"no_such_mesh.msh\"\n",
     6,
     8,
     {"mesh.file", "\"no_such_mesh.msh\" does not exist"}},

    // --- checks that need the mesh: build_problem ---------------------------------------
    {"UnknownGroupNameIsRefused",
     Level::problem,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[sets.clamp]\ngroup = \"lft\"\n[[support]]\nset = \"clamp\"\nfix = [\"u\", \"v\", \"phi\"]\n",
     9,
     9,
     {"sets.clamp.group", "no group \"lft\"", "left"}},
    // A set no support, load or probe names is still checked: a typo must not pass silently.
    {"UnusedSetWithUnknownGroupIsRefused",
     Level::problem,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n[sets.spare]\ngroup = "
     "\"middle\"\n",
     9,
     9,
     {"sets.spare.group", "no group \"middle\""}},
    {"BoxSelectingNoNodeIsRefused",
     Level::problem,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[sets.far]\nbox = [5.0, 5.0, 6.0, 6.0]\n[[support]]\nset = \"far\"\nfix = [\"u\"]\n",
     9,
     7,
     {"sets.far.box", "no lattice point"}},
    {"MaterialRegionNotInMeshIsRefused",
     Level::problem,
     "[[material]]\nregion = \"steel\"\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n",
     1,
     1,
     {"material[1].region", "no region \"steel\""}},
    {"TractionOnSetWithoutBoundaryEdgeIsRefused",
     Level::problem,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[sets.corner]\nnearest = [0.0, 0.0]\n[[load]]\nset = \"corner\"\ntype = \"traction\"\nty = "
     "-1.0\n",
     11,
     7,
     {"load[1].set", "no boundary edge"}},
    {"FollowerLoadOnSetWithoutBoundaryEdgeIsRefused",
     Level::problem,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[sets.corner]\nnearest = [0.0, 0.0]\n[[load]]\nset = \"corner\"\ntype = \"follower\"\nq = "
     "1.0\n"
     "[analysis]\ntype = \"nonlinear\"\n",
     11,
     7,
     {"load[1].set", "no boundary edge"}},
    {"UndefinedSetNameIsRefused",
     Level::problem,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[support]]\nset = \"clamp\"\nfix = [\"u\", \"v\"]\n",
     9,
     7,
     {"support[1].set", "\"clamp\" is neither a set of [sets]", "left, right"}},
    {"ProbeOnUndefinedSetIsRefused",
     Level::problem,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[probe]]\nname = \"tip\"\nset = \"tipp\"\nquantity = \"v\"\n",
     10,
     7,
     {"probe[1].set", "\"tipp\" is neither"}},
    // Checked with the mesh, before the solve, so that no solve is wasted on it.
    {"SectionRotationOnOnePointIsRefused",
     Level::problem,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[sets.tip]\nnearest = [2.0, 0.5]\n[[probe]]\nname = \"rot\"\nset = \"tip\"\n"
     "quantity = \"section_rotation\"\n",
     12,
     7,
     {"probe[1].set", "two different y"}},
    // --- keys of another variant, and suggestions ----------------------------------------
    {"EndTimeInAStaticDeckIsOnlyForDynamic",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[analysis]\ntype = \"static\"\nend_time = 1.0\n",
     10,
     1,
     {"key 'analysis.end_time' is only for type = \"dynamic\""}},
    // No 'type' at all is the static default, and says so in the same words.
    {"EndTimeWithoutTypeIsOnlyForDynamic",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[analysis]\nend_time = 1.0\n",
     9,
     1,
     {"key 'analysis.end_time' is only for type = \"dynamic\""}},
    // A key of two analysis types lists both.
    {"ToleranceInADynamicDeckNamesBothTypes",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[analysis]\ntype = \"dynamic\"\nend_time = 1.0\ntolerance = 1e-8\n",
     11,
     1,
     {"key 'analysis.tolerance' is only for type = \"relaxation\" or \"nonlinear\""}},
    {"GmshFileInARectangleMeshIsOnlyForGmsh",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\nfile = \"a.msh\"\n",
     8,
     1,
     {"key 'mesh.file' is only for kind = \"gmsh\""}},
    {"RampEndOfAStepIsOnlyForRamp",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[load]]\nset = \"right\"\nfy = 1.0\ntime = { kind = \"step\", t1 = 1e-3 }\n",
     11,
     25,
     {"key 'load[1].time.t1' is only for kind = \"ramp\""}},
    {"MisspeltModelKeyGetsASuggestion",
     Level::deck,
     "[model]\nthicknes = 2\n",
     2,
     1,
     {"unknown key 'model.thicknes': did you mean 'model.thickness'?"}},
    {"SwappedLettersGetASuggestion",
     Level::deck,
     "titel = \"x\"\n[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n",
     1,
     1,
     {"unknown key 'titel': did you mean 'title'?"}},
    // Suggestions come from the keys of the deck's own analysis type.
    {"MisspeltDynamicKeyGetsASuggestion",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[analysis]\ntype = \"dynamic\"\nend_time = 1.0\nmass_dampng = 1.0\n",
     11,
     1,
     {"unknown key 'analysis.mass_dampng': did you mean 'analysis.mass_damping'?"}},
    {"MisspeltTableGetsASuggestion",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[suport]]\nset = \"left\"\nfix = [\"u\"]\n",
     8,
     3,
     {"unknown key 'suport': did you mean 'support'?"}},
    // --- [[wall]] (lines 1-10: material, mesh, a dynamic analysis; 11 [[wall]], 12 name) ----
    {"WallUnknownKeyIsRefused",
     Level::deck,
     WALL_DECK "point = [0.0, 0.0]\nnormal = [0.0, 1.0]\nfrction = 0.1\n",
     15,
     1,
     {"unknown key 'wall[1].frction': did you mean 'wall[1].friction'?"}},
    {"WallZeroNormalIsRefused",
     Level::deck,
     WALL_DECK "point = [0.0, 0.0]\nnormal = [0.0, 0.0]\n",
     14,
     10,
     {"wall[1].normal", "must not be zero"}},
    {"WallDegenerateSegmentIsRefused",
     Level::deck,
     WALL_DECK "from = [1.0, 0.0]\nto = [1.0, 0.0]\n",
     14,
     6,
     {"wall[1].to", "zero length"}},
    {"WallWithBothGeometriesIsRefused",
     Level::deck,
     WALL_DECK "point = [0.0, 0.0]\nnormal = [0.0, 1.0]\nfrom = [1.0, 0.0]\nto = [2.0, 0.0]\n",
     15,
     8,
     {"wall[1].from", "not both"}},
    {"WallWithoutGeometryIsRefused",
     Level::deck,
     WALL_DECK "friction = 0.1\n",
     11,
     1,
     {"wall[1].point", "half-plane"}},
    {"WallNegativeStiffnessIsRefused",
     Level::deck,
     WALL_DECK "point = [0.0, 0.0]\nnormal = [0.0, 1.0]\nstiffness = -1.0\n",
     15,
     13,
     {"wall[1].stiffness", "must be > 0"}},
    {"WallNegativeFrictionIsRefused",
     Level::deck,
     WALL_DECK "point = [0.0, 0.0]\nnormal = [0.0, 1.0]\nfriction = -0.1\n",
     15,
     12,
     {"wall[1].friction", "must be >= 0"}},
    {"WallNegativeMassIsRefused",
     Level::deck,
     WALL_DECK "point = [0.0, 0.0]\nnormal = [0.0, 1.0]\nmass = -1.0\n",
     15,
     8,
     {"wall[1].mass", "must be > 0"}},
    {"WallWithMotionAndMassIsRefused",
     Level::deck,
     WALL_DECK "point = [0.0, 0.0]\nnormal = [0.0, 1.0]\nmass = 1.0\nvalue = [0.0, -1.0]\n",
     16,
     9,
     {"wall[1].value", "not both"}},
    {"WallGroundSpringWithoutMassIsRefused",
     Level::deck,
     WALL_DECK "point = [0.0, 0.0]\nnormal = [0.0, 1.0]\nground_stiffness = 1e6\n",
     15,
     20,
     {"wall[1].ground_stiffness", "free wall"}},
    {"ProbeOfAnUnknownWallIsRefused",
     Level::deck,
     WALL_DECK "point = [0.0, 0.0]\nnormal = [0.0, 1.0]\n"
               "[[probe]]\nname = \"p\"\nwall = \"nope\"\nquantity = \"reaction_y\"\n",
     17,
     8,
     {"probe[1].wall", "\"nope\" is not a [[wall]]", "(its walls: \"w\")"}},
    {"ProbeOfAWallReadsItsForceOrDisplacementOnly",
     Level::deck,
     WALL_DECK "point = [0.0, 0.0]\nnormal = [0.0, 1.0]\n"
               "[[probe]]\nname = \"p\"\nwall = \"w\"\nquantity = \"phi\"\n",
     18,
     12,
     {"probe[1].quantity", "reaction_x, reaction_y, u or v"}},
    {"WallSetWithoutABoundaryEdgeAlongItIsRefused",
     Level::problem,
     WALL_DECK "point = [0.0, 0.0]\nnormal = [0.0, 1.0]\nset = \"mid\"\n"
               "[sets.mid]\nnearest = [1.0, 0.5]\n",
     15,
     7,
     {"wall[1].set", "no boundary point of set \"mid\""}},
    {"WallInAStaticAnalysisIsRefused",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[[wall]]\nname = \"w\"\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n",
     8,
     1,
     {"[[wall]] 'w'", "need [analysis] type = \"dynamic\""}},
    {"RangeRefusalQuotesTheValue",
     Level::deck,
     "[[material]]\nE = 1e9\nnu = 0.25\n"
     "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
     "[analysis]\ntype = \"relaxation\"\ntolerance = 2\n",
     10,
     13,
     {"key 'analysis.tolerance': must lie in (0, 1) (got 2)"}},
};

class DeckErrors : public ::testing::TestWithParam<BadDeck> {};

TEST_P(DeckErrors, IsRefusedAtItsPositionNamingTheKey) {
  const BadDeck& c = GetParam();
  std::string message;
  try {
    const lsma::Deck deck = lsma::parse_deck(c.toml, "bad.toml");
    ASSERT_EQ(c.level, Level::problem) << "parse_deck accepted the deck";
    (void)lsma::build_problem(deck);
    FAIL() << "build_problem accepted the deck";
  } catch (const lsma::InputError& e) {
    message = e.what();
  }
  std::string prefix = "bad.toml:" + std::to_string(c.line) + ":";
  if (c.column > 0) prefix += std::to_string(c.column) + ":";
  EXPECT_EQ(message.rfind(prefix, 0), 0u)
      << "message: " << message << "\nexpected prefix: " << prefix;
  if (c.column == 0) {  // still a full "line:col:" position, whatever the column is
    const std::string rest = message.substr(std::min(prefix.size(), message.size()));
    EXPECT_TRUE(!rest.empty() && std::isdigit(static_cast<unsigned char>(rest[0])) &&
                rest.find(':') != std::string::npos)
        << "message: " << message;
  }
  for (const std::string& s : c.expected)
    EXPECT_NE(message.find(s), std::string::npos) << "message: " << message << "\nmissing: " << s;
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
}

INSTANTIATE_TEST_SUITE_P(Bad, DeckErrors, ::testing::ValuesIn(bad_decks),
                         [](const ::testing::TestParamInfo<BadDeck>& i) {
                           return std::string(i.param.name);
                         });

// --- accepted decks ------------------------------------------------------------------

constexpr const char* minimal_deck =
    "[[material]]\nE = 1e9\nnu = 0.25\n"
    "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n";

TEST(DeckDefaults, MinimalDeckGetsTheDocumentedDefaults) {
  const lsma::Deck d = lsma::parse_deck(minimal_deck, "good.toml");
  EXPECT_EQ(d.title, "");
  EXPECT_EQ(d.model, lsma::ElementModel::lsma);
  EXPECT_EQ(d.plane, lsma::PlaneState::stress);
  EXPECT_EQ(d.thickness, 1.0);
  ASSERT_EQ(d.materials.size(), 1u);
  EXPECT_EQ(d.materials[0].name, "material1");
  EXPECT_EQ(d.materials[0].region, "");
  EXPECT_EQ(d.materials[0].density, 0.0);
  EXPECT_EQ(d.mesh.kind, lsma::MeshSpec::Kind::rectangle);
  EXPECT_EQ(d.mesh.rectangle.x0, 0.0);
  EXPECT_EQ(d.mesh.rectangle.y0, 0.0);
  EXPECT_EQ(d.mesh.rectangle.diagonal, lsma::DiagonalPattern::alternating);
  EXPECT_TRUE(d.output.vtu);
  EXPECT_TRUE(d.sets.empty());
  EXPECT_TRUE(d.supports.empty());
}

TEST(DeckDefaults, ResolvedDeckEchoesTheDefaults) {
  const nlohmann::json j = lsma::parse_deck(minimal_deck, "good.toml").resolved();
  EXPECT_EQ(j["model"]["element"], "lsma");
  EXPECT_EQ(j["model"]["plane"], "stress");
  EXPECT_EQ(j["model"]["thickness"], 1.0);
  EXPECT_EQ(j["material"][0]["density"], 0.0);
  EXPECT_EQ(j["mesh"]["diagonal"], "alternating");
  EXPECT_EQ(j["mesh"]["points"], nlohmann::json({5, 3}));
  EXPECT_EQ(j["analysis"]["type"], "static");
  EXPECT_EQ(j["output"]["vtu"], true);
}

TEST(DeckDefaults, PointsAreCellsPlusOne) {
  const lsma::Deck d = lsma::parse_deck(
      "[[material]]\nE = 1e9\nnu = 0.25\n"
      "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\npoints = [5, 3]\n",
      "good.toml");
  EXPECT_EQ(d.mesh.rectangle.nx, 4);
  EXPECT_EQ(d.mesh.rectangle.ny, 2);
  EXPECT_EQ(d.mesh.count_reading, "points");
}

TEST(DeckDefaults, LoadIsTotalAndProbeStatIsMeanByDefault) {
  const lsma::Deck d = lsma::parse_deck(std::string(minimal_deck) +
                                            "[[load]]\nset = \"right\"\nfy = -1.0\n[[probe]]\nname "
                                            "= \"tip\"\nset = \"right\"\nquantity = \"v\"\n",
                                        "good.toml");
  ASSERT_EQ(d.loads.size(), 1u);
  EXPECT_EQ(d.loads[0].kind, lsma::LoadSpec::Kind::total);
  EXPECT_EQ(d.loads[0].fx, 0.0);
  EXPECT_EQ(d.loads[0].moment, 0.0);
  ASSERT_EQ(d.probes.size(), 1u);
  EXPECT_EQ(d.probes[0].stat, lsma::ProbeSpec::Stat::mean);
}

// A stop rule is echoed with its criterion's keys only; a moment probe with its point.
TEST(DeckDefaults, ResolvedDeckEchoesStopRulesAndMomentPoints) {
  const nlohmann::json j =
      lsma::parse_deck(std::string(minimal_deck) +
                           "[[probe]]\nname = \"m\"\nset = \"left\"\nquantity = "
                           "\"reaction_moment\"\nabout = [0.5, 0.25]\n"
                           "[analysis]\ntype = \"dynamic\"\nend_time = 1e-3\n"
                           "[[stop]]\nprobe = \"m\"\nbelow_fraction_of_peak = 0.3\n"
                           "[[stop]]\nname = \"late\"\nat_time = 5e-4\n",
                       "good.toml")
          .resolved();
  EXPECT_EQ(j["probe"][0]["about"], nlohmann::json({0.5, 0.25}));
  EXPECT_EQ(
      j["stop"][0],
      nlohmann::json(
          {{"name", "stop1"}, {"probe", "m"}, {"below_fraction_of_peak", 0.3}, {"rows_below", 1}}));
  EXPECT_EQ(j["stop"][1], nlohmann::json({{"name", "late"}, {"at_time", 5e-4}}));
}

TEST(DeckDefaults, NuAtHalfIsAcceptedInPlaneStress) {
  EXPECT_NO_THROW(
      lsma::parse_deck("[[material]]\nE = 1e9\nnu = 0.5\n[mesh]\nkind = \"rectangle\"\nsize = "
                       "[1.0, 1.0]\ncells = [1, 1]\n",
                       "good.toml"));
}

// An integer too large for an exact double is still a number (it used to escape as an
// internal error from toml++'s lossless conversion).
TEST(DeckDefaults, LargeIntegerModulusIsReadAsANumber) {
  const lsma::Deck d = lsma::parse_deck(
      "[[material]]\nE = 9007199254740993\nnu = 0.25\n"
      "[mesh]\nkind = \"rectangle\"\nsize = [1.0, 1.0]\ncells = [1, 1]\n",
      "good.toml");
  EXPECT_DOUBLE_EQ(d.materials[0].E, 9007199254740993.0);
}

TEST(DeckDefaults, FixAndValuesCombinePerDof) {
  const lsma::Deck d =
      lsma::parse_deck(std::string(minimal_deck) +
                           "[[support]]\nset = \"left\"\nfix = [\"u\", \"phi\"]\nv = 0.001\n",
                       "good.toml");
  ASSERT_EQ(d.supports.size(), 1u);
  EXPECT_EQ(d.supports[0].value[0], 0.0);
  EXPECT_EQ(d.supports[0].value[1], 0.001);
  EXPECT_EQ(d.supports[0].value[2], 0.0);
}

TEST(DeckProblem, RectangleGroupsAndSetsResolve) {
  const lsma::Problem p = lsma::build_problem(lsma::parse_deck(
      std::string(minimal_deck) + "[sets.mid]\nbox = [1.0, 0.0, 1.0, 1.0]\n"
                                  "[[support]]\nset = \"left\"\nfix = [\"u\", \"v\", \"phi\"]\n"
                                  "[[load]]\nset = \"right\"\ntype = \"traction\"\nty = -1.0\n",
      "good.toml"));
  EXPECT_EQ(p.lattice.n_nodes(), 15);
  EXPECT_EQ(p.sets.at("left").size(), 3u);
  EXPECT_EQ(p.sets.at("mid").size(), 3u);
}

// cst has no phi: a support on phi is accepted and ignored, so a clamp copied from an lsma
// deck still solves.
TEST(DeckProblem, CstIgnoresPhiSupports) {
  lsma::Problem p = lsma::build_problem(
      lsma::parse_deck("[model]\nelement = \"cst\"\n" + std::string(minimal_deck) +
                           "[[support]]\nset = \"left\"\nfix = [\"u\", \"v\", "
                           "\"phi\"]\n[[load]]\nset = \"right\"\nfy = -1.0\n",
                       "good.toml"));
  const lsma::StaticRun run = lsma::run_static(p);
  EXPECT_LT(run.solution.relative_residual, 1e-10);
}

// opt is Allman's nine DOFs with Felippa's optimal element: phi is a DOF (moments are
// loads on it), and a clamp on u, v alone is enough (its uniform-phi mode carries energy).
TEST(DeckProblem, OptIsAcceptedAndSolvesWithoutAPhiSupport) {
  const lsma::Deck d = lsma::parse_deck("[model]\nelement = \"opt\"\n" + std::string(minimal_deck) +
                                            "[[support]]\nset = \"left\"\nfix = [\"u\", "
                                            "\"v\"]\n[[load]]\nset = \"right\"\nfy = -1.0\n",
                                        "good.toml");
  EXPECT_EQ(d.model, lsma::ElementModel::opt);
  EXPECT_EQ(d.resolved()["model"]["element"], "opt");
  lsma::Problem p = lsma::build_problem(d);
  const lsma::StaticRun run = lsma::run_static(p);
  EXPECT_LT(run.solution.relative_residual, 1e-10);
}

// --- suggestions only when close and unambiguous ----------------------------------------

std::string refusal(const std::string& toml) {
  try {
    (void)lsma::parse_deck(toml, "bad.toml");
  } catch (const lsma::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DeckSuggestions, AFarOffKeyGetsNone) {
  const std::string m = refusal("[[material]]\nE = 1e9\nnu = 0.25\nrho = 7800\n");
  EXPECT_NE(m.find("unknown key 'material[1].rho'"), std::string::npos) << m;
  EXPECT_EQ(m.find("did you mean"), std::string::npos) << m;
}

// 'w' is one edit from both 'u' and 'v': naming either would be a guess.
TEST(DeckSuggestions, ATieGetsNone) {
  const std::string m =
      refusal(std::string(minimal_deck) + "[[support]]\nset = \"left\"\nu = 0.0\nw = 0.0\n");
  EXPECT_NE(m.find("unknown key 'support[1].w'"), std::string::npos) << m;
  EXPECT_EQ(m.find("did you mean"), std::string::npos) << m;
}

TEST(DeckSuggestions, ClosestNameKeepsShortNamesToOneEdit) {
  EXPECT_EQ(lsma::closest_name("thicknes", {"element", "plane", "thickness"}), "thickness");
  EXPECT_EQ(lsma::closest_name("titel", {"title", "model"}), "title");
  EXPECT_EQ(lsma::closest_name("xy", {"u", "v", "phi"}), "");  // two edits from a short name
  EXPECT_EQ(lsma::closest_name("phy", {"u", "v", "phi"}), "phi");
  EXPECT_EQ(lsma::closest_name("criterion", {"measure", "contact"}), "");
}

// --- the key tables against the vocabulary and the docs ---------------------------------

// Every word of a row's only_for must be a value of its section's switch, or the key could
// never be read.
TEST(DeckKeyTables, OnlyForNamesValuesOfTheSwitch) {
  for (const auto& section : lsma::deck_sections())
    for (const auto& key : section.keys) {
      std::istringstream words{std::string(key.only_for)};
      for (std::string w; words >> w;) {
        bool known = false;
        if (section.switch_key.empty())
          known = false;
        else if (section.heading == "`[analysis]`")
          known = lsma::parse_name<lsma::AnalysisType>(w).has_value();
        else if (section.heading == "`[[load]]`")
          known = lsma::parse_name<lsma::LoadKind>(w).has_value();
        else if (section.heading == "`[mesh]`")
          known = lsma::parse_name<lsma::MeshKind>(w).has_value();
        else if (section.heading == "Time functions")
          known = lsma::parse_name<lsma::TimeFunctionKind>(w).has_value();
        EXPECT_TRUE(known) << section.heading << " key " << key.name << ": \"" << w << "\"";
      }
      EXPECT_FALSE(key.doc.empty()) << section.heading << " key " << key.name;
    }
}

// docs/deck.md is written by hand: each key of each table must appear, as `key`, under the
// section's heading (up to the next heading of the same level).
TEST(DeckKeyTables, DocsListEveryKey) {
  std::ifstream in(LSMA_SOURCE_DIR "/docs/deck.md");
  ASSERT_TRUE(in) << "docs/deck.md";
  std::ostringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  for (const auto& section : lsma::deck_sections()) {
    std::string heading = "\n## ";
    heading += section.heading;
    const std::size_t begin = doc.find(heading);
    ASSERT_NE(begin, std::string::npos) << "no heading " << heading;
    const std::size_t end = doc.find("\n## ", begin + heading.size());
    const std::string part = doc.substr(begin, end - begin);
    for (const auto& key : section.keys) {
      std::string quoted(1, '`');
      quoted.append(key.name).push_back('`');
      EXPECT_NE(part.find(quoted), std::string::npos)
          << "docs/deck.md, " << section.heading << ": key " << quoted << " not documented";
    }
  }
}

// Every name of the vocabulary reads back as its value, and no name is used twice.
template <lsma::NamedEnum E>
void expect_round_trip() {
  std::vector<std::string_view> seen;
  for (const auto& n : lsma::Vocabulary<E>::names) {
    EXPECT_EQ(lsma::parse_name<E>(n.name), n.value) << n.name;
    EXPECT_EQ(lsma::name_of(n.value), n.name);
    EXPECT_EQ(std::count(seen.begin(), seen.end(), n.name), 0) << n.name;
    seen.push_back(n.name);
  }
  EXPECT_FALSE(lsma::parse_name<E>("no such name").has_value());
}

TEST(Vocabulary, EveryNameReadsBackAsItsValue) {
  expect_round_trip<lsma::ElementModel>();
  expect_round_trip<lsma::PlaneState>();
  expect_round_trip<lsma::MeshKind>();
  expect_round_trip<lsma::DiagonalPattern>();
  expect_round_trip<lsma::SetKind>();
  expect_round_trip<lsma::Dof>();
  expect_round_trip<lsma::LoadKind>();
  expect_round_trip<lsma::TimeFunctionKind>();
  expect_round_trip<lsma::MotionKind>();
  expect_round_trip<lsma::AnalysisType>();
  expect_round_trip<lsma::NonlinearForces>();
  expect_round_trip<lsma::StrainMeasure>();
  expect_round_trip<lsma::ProbeQuantity>();
  expect_round_trip<lsma::ProbeStat>();
  EXPECT_EQ(lsma::name_list<lsma::ElementModel>(), "\"lsma\", \"cst\", \"born\", \"opt\"");
}

// The split of max_iterations: relaxation and Newton each keep their own default.
TEST(DeckDefaults, MaxIterationsDefaultPerAnalysisType) {
  const auto relax = lsma::parse_deck(
      std::string(minimal_deck) + "[analysis]\ntype = \"relaxation\"\n", "good.toml");
  EXPECT_EQ(relax.resolved()["analysis"]["max_iterations"], 1000000);
  const auto newton = lsma::parse_deck(
      std::string(minimal_deck) + "[analysis]\ntype = \"nonlinear\"\n", "good.toml");
  EXPECT_EQ(newton.resolved()["analysis"]["max_iterations"], 25);
  EXPECT_EQ(newton.resolved()["analysis"]["load_steps"], 10);
  EXPECT_EQ(newton.resolved()["analysis"].count("end_time"), 0u);
}

}  // namespace

// [mesh] rotate turns the whole scene: the mesh, box and nearest sets, the directions of
// supports and loads. The lattice models are covariant (isotropic materials, springs on
// chords), so the turned deck's answer is the unturned one turned, point by point (the
// lattice keeps its point ids): d' = R d, phi' = phi, to solver round-off.
TEST(DeckProblem, ATurnedDeckSolvesTheSameProblemTurned) {
  const std::string scene = std::string(minimal_deck) +
                            "[sets.mid]\nbox = [1.0, 0.0, 1.0, 1.0]\n"
                            "[sets.tip]\nnearest = [2.0, 1.0]\n"
                            "[[support]]\nset = \"left\"\nfix = [\"u\", \"v\", \"phi\"]\n"
                            "[[support]]\nset = \"tip\"\nv = 1e-3\n"
                            "[[load]]\nset = \"mid\"\nfx = 0.5\nfy = -1.0\n"
                            "[[load]]\nset = \"right\"\ntype = \"traction\"\ntx = 2.0\nty = 1.0\n";
  lsma::Problem p = lsma::build_problem(lsma::parse_deck(scene, "good.toml"));
  const lsma::StaticRun base = lsma::run_static(p);
  double scale = 0;
  for (int a = 0; a < p.mesh.n_nodes(); ++a)
    scale = std::max({scale, std::abs(base.solution.u[a]), std::abs(base.solution.v[a])});
  ASSERT_GT(scale, 0);
  const double cx = 0.7, cy = 0.3;
  for (int quarter : {1, 2, -1}) {
    const double deg = 90.0 * quarter, c = std::round(std::cos(deg * M_PI / 180)),
                 s = std::round(std::sin(deg * M_PI / 180));
    lsma::Deck d = lsma::parse_deck(scene, "good.toml");
    d.mesh.rotate = deg;
    d.mesh.rotate_about = {cx, cy};
    lsma::Problem q = lsma::build_problem(d);
    EXPECT_EQ(q.sets.at("mid"), p.sets.at("mid")) << deg;
    EXPECT_EQ(q.sets.at("tip"), p.sets.at("tip")) << deg;
    const lsma::StaticRun turned = lsma::run_static(q);
    for (int a = 0; a < p.mesh.n_nodes(); ++a) {
      const double dx = p.mesh.x[a] - cx, dy = p.mesh.y[a] - cy;
      EXPECT_NEAR(q.mesh.x[a], cx + c * dx - s * dy, 1e-15) << deg;
      EXPECT_NEAR(q.mesh.y[a], cy + s * dx + c * dy, 1e-15) << deg;
      const double u = base.solution.u[a], v = base.solution.v[a];
      EXPECT_NEAR(turned.solution.u[a], c * u - s * v, 1e-9 * scale) << deg << " point " << a;
      EXPECT_NEAR(turned.solution.v[a], s * u + c * v, 1e-9 * scale) << deg << " point " << a;
      EXPECT_NEAR(turned.solution.phi[a], base.solution.phi[a], 1e-9 * scale) << deg;
    }
  }
}

// dt_safety needs the stable limit, which needs every point's mass: a dynamic deck without a
// density is refused at the key, before anything is written.
TEST(DeckProblem, DtSafetyWithoutAMassIsRefusedAtItsKey) {
  lsma::Problem p = lsma::build_problem(
      lsma::parse_deck(std::string(minimal_deck) +
                           "[analysis]\ntype = \"dynamic\"\nend_time = 1e-3\ndt_safety = 0.5\n",
                       "bad.toml"));
  std::string message;
  try {
    (void)lsma::run_dynamic(p, "", {});
  } catch (const lsma::InputError& e) {
    message = e.what();
  }
  EXPECT_EQ(message.rfind("bad.toml:11:13: key 'analysis.dt_safety': ", 0), 0u) << message;
  EXPECT_NE(message.find("density > 0"), std::string::npos) << message;
}

// dt_safety is the fraction of the stable limit the run steps with; without a [[stop]] rule
// the run goes to end_time, and says so.
TEST(DeckProblem, DtSafetyIsTheFractionOfTheStableLimit) {
  lsma::Problem p = lsma::build_problem(
      lsma::parse_deck("[[material]]\nE = 1e9\nnu = 0.25\ndensity = 1000.0\n"
                       "[mesh]\nkind = \"rectangle\"\nsize = [2.0, 1.0]\ncells = [4, 2]\n"
                       "[analysis]\ntype = \"dynamic\"\nend_time = 1e-3\ndt_safety = 0.5\n",
                       "good.toml"));
  const lsma::DynamicRunResult r = lsma::run_dynamic(p, "", {});
  EXPECT_EQ(r.dt, 0.5 * r.dt_limit);
  EXPECT_EQ(r.steps, static_cast<long>(std::ceil(1e-3 / r.dt - 1e-9)));
  EXPECT_EQ(r.stopped_by, "end_time");
  EXPECT_GE(r.end_time, 1e-3 * (1 - 1e-12));
}

// The step count of a dynamic run whose dt the run derives (dt_safety, or the default): the
// checks that need dt happen when the run knows it, at the deck's keys.
std::string step_count_refusal(const char* analysis, double dt) {
  const lsma::Deck deck = lsma::parse_deck(std::string(minimal_deck) + analysis, "bad.toml");
  try {
    (void)lsma::dynamic_step_count(deck.analysis, dt);
  } catch (const lsma::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DeckStepCount, IsTheCeilingOfEndTimeOverDt) {
  const lsma::Deck deck = lsma::parse_deck(
      std::string(minimal_deck) + "[analysis]\ntype = \"dynamic\"\nend_time = 1e-3\n", "good.toml");
  EXPECT_EQ(lsma::dynamic_step_count(deck.analysis, 1e-6), 1000);  // 1e-3 / 1e-6 = 1000 + ulps
  EXPECT_EQ(lsma::dynamic_step_count(deck.analysis, 3e-7), 3334);  // 3333.33...: a partial step
  EXPECT_EQ(lsma::dynamic_step_count(deck.analysis, std::ldexp(1.0, -30)), 1073742);  // exact
}

TEST(DeckStepCount, AnEndTimeOfMoreThanMaxStepsOfTheDerivedDtIsRefusedAtTheEndTime) {
  const std::string m = step_count_refusal(
      "[analysis]\ntype = \"dynamic\"\nend_time = 1e30\ndt_safety = 0.5\n", 1e-6);
  EXPECT_EQ(m.rfind("bad.toml:10:12: key 'analysis.end_time': ", 0), 0u) << m;
  EXPECT_NE(m.find("dt_safety = 0.5 x the stable limit"), std::string::npos) << m;
  EXPECT_NE(m.find("1e+36 steps: more than the 1e+12 steps a run may take"), std::string::npos)
      << m;
  // Past what a long holds too (the count the run formed before: -2^63 steps).
  const std::string huge =
      step_count_refusal("[analysis]\ntype = \"dynamic\"\nend_time = 1e300\n", 1e-300);
  EXPECT_NE(huge.find("the default 0.9 x the stable limit"), std::string::npos) << huge;
  EXPECT_NE(huge.find("inf steps"), std::string::npos) << huge;
}

// alpha dt < 3/5 (io/deck.hpp, max_damping_dt): the edge of Beeman's damped stability for a
// mode without stiffness.
TEST(DeckStepCount, MassDampingOfTheDerivedDtIsRefusedAtItsKeyFromThreeFifthsPerStep) {
  const char* deck = "[analysis]\ntype = \"dynamic\"\nend_time = 1e-3\nmass_damping = 1e6\n";
  EXPECT_EQ(step_count_refusal(deck, 0.59e-6), "");
  const std::string m = step_count_refusal(deck, 0.6e-6);
  EXPECT_EQ(m.rfind("bad.toml:11:16: key 'analysis.mass_damping': ", 0), 0u) << m;
  EXPECT_NE(m.find("unless alpha dt < 0.6"), std::string::npos) << m;
  const std::string big = step_count_refusal(
      "[analysis]\ntype = \"dynamic\"\nend_time = 1e-3\nmass_damping = 1e12\n", 1e-7);
  EXPECT_EQ(big.rfind("bad.toml:11:16: key 'analysis.mass_damping': ", 0), 0u) << big;
}

// The static analysis of a problem, its probes, and its output directory.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lsma/dynamics/dynamic_relaxation.hpp"
#include "lsma/run/probes.hpp"
#include "lsma/run/problem.hpp"
#include "lsma/statics/sequentially_linear.hpp"
#include "lsma/statics/static_solver.hpp"

namespace lsma {

/// One load level of a nonlinear analysis: the equilibrium at load factor k / load_steps.
struct LoadLevel {
  double load_factor = 0;
  int newton_iterations = 0;  // every attempt of the level, failed ones included
  int step_cuts = 0;          // halvings of the level's step
  double relative_residual = 0;
  std::vector<ProbeValue> probes;
};

/// One event of a sequentially linear analysis with the probes at its equilibrium.
struct EventLevel {
  SequentialEvent event;
  std::vector<ProbeValue> probes;
};

struct StaticRun {
  StaticSolution solution;
  std::optional<SequentialResult> sequential;  // sequentially linear analysis
  std::vector<EventLevel> events;              // its events
  std::vector<double> triangle_weights;  // its triangles' stiffness left: 1 - omega, 0 released
  std::string stopped_by;                // its end: a [[stop]] rule's name, or the reason
  int stop_rule = -1;                    // index into the deck's stops, -1: none
  std::optional<RelaxationResult> relaxation;  // when solved by dynamic relaxation
  std::vector<LoadLevel> levels;               // nonlinear analysis
  std::vector<ProbeValue> probes;
};

/// Called after each converged level of a nonlinear analysis, the lattice at that level's
/// equilibrium (for what the probes do not hold, e.g. a deformed line of points).
using LevelCallback = std::function<void(const Problem&, const LoadLevel&)>;

/// The linear static solve of a lattice under supports: solve_static's signature, for another
/// solver of the same system (parallel/petsc_static_solve.hpp).
using LinearStaticSolve =
    std::function<StaticSolution(const Lattice& lattice, const BoundaryConditions& bc)>;

/// The static answer of the problem: a sparse direct solve (or `linear_solve` if given), dynamic
/// relaxation when the deck asks for analysis type "relaxation", Newton over load levels with
/// objective spring forces and follower loads for "nonlinear" (SolveError if it does not converge;
/// on_level, if given, sees every level), or the event-by-event fracture of
/// "sequentially_linear" (statics/sequentially_linear.hpp; its [[stop]] rules are checked at
/// every event). The lattice's nodes hold the final state.
StaticRun run_static(Problem& problem, const LevelCallback& on_level = {},
                     const LinearStaticSolve& linear_solve = {});

/// summary.json of a run: counts, resolved deck, timings, probes, solver figures.
nlohmann::json run_summary(const Problem& problem, const StaticRun& run);

/// Writes DIR/summary.json, DIR/levels.csv (nonlinear, sequentially linear), DIR/breaks.csv
/// (sequentially linear) and (if enabled) DIR/lattice.vtu and DIR/springs.vtu,
/// after everything succeeded.
void write_static_outputs(const std::string& dir, Problem& problem, const StaticRun& run);

}  // namespace lsma

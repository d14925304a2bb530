// The static analysis of a problem, its probes, and its output directory.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lsma/dynamics/dynamic_relaxation.hpp"
#include "lsma/run/probes.hpp"
#include "lsma/run/problem.hpp"
#include "lsma/statics/static_solver.hpp"

namespace lsma {

struct StaticRun {
  StaticSolution solution;
  std::optional<RelaxationResult> relaxation;  // when solved by dynamic relaxation
  std::vector<ProbeValue> probes;
};

/// The static answer of the problem: a sparse direct solve, or dynamic relaxation when the
/// deck asks for analysis type "relaxation" (SolveError if it does not converge).
StaticRun run_static(Problem& problem);

/// summary.json of a run: counts, resolved deck, timings, probes, solver figures.
nlohmann::json run_summary(const Problem& problem, const StaticRun& run);

/// Writes DIR/summary.json and (if enabled) DIR/lattice.vtu, after everything succeeded.
void write_static_outputs(const std::string& dir, Problem& problem, const StaticRun& run);

}  // namespace lsma

// The static analysis of a problem, its probes, and its output directory.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lsma/run/problem.hpp"
#include "lsma/statics/static_solver.hpp"

namespace lsma {

struct ProbeValue {
  std::string name;
  double value;
};

struct StaticRun {
  StaticSolution solution;
  std::vector<ProbeValue> probes;
};

/// Mean/min/max of u, v or phi over the set; section_rotation is the least-squares
/// rotation of the set's points from displacements alone, theta = -du/dy (the set should
/// be a cross-section x = const).
double evaluate_probe(const ProbeSpec& probe, const std::vector<int>& nodes, const TriMesh& mesh,
                      const StaticSolution& sol);

StaticRun run_static(Problem& problem);

/// summary.json of a run: counts, resolved deck, timings, probes, solver figures.
nlohmann::json run_summary(const Problem& problem, const StaticRun& run);

/// Writes DIR/summary.json and (if enabled) DIR/lattice.vtu, after everything succeeded.
void write_static_outputs(const std::string& dir, Problem& problem, const StaticRun& run);

}  // namespace lsma

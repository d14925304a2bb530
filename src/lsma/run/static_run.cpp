#include "lsma/run/static_run.hpp"


#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "lsma/core/error.hpp"
#include "lsma/io/atomic_file.hpp"
#include "lsma/io/vtu_writer.hpp"
#include "lsma/run/probes.hpp"

namespace lsma {

StaticRun run_static(Problem& p) {
  StaticRun run;
  const auto t0 = std::chrono::steady_clock::now();
  if (p.deck.analysis.kind == AnalysisSpec::Kind::relaxation) {
    run.relaxation = relax_to_equilibrium(p.lattice, p.bc, p.deck.analysis.tolerance, p.deck.analysis.max_iterations);
    if (!run.relaxation->converged)
      throw SolveError("dynamic relaxation did not converge: relative force residual " +
                       std::to_string(run.relaxation->relative_residual) + " after " +
                       std::to_string(run.relaxation->iterations) + " iterations (tolerance " +
                       std::to_string(p.deck.analysis.tolerance) + "); raise analysis.max_iterations");
    run.solution.u = p.lattice.nodes.u;
    run.solution.v = p.lattice.nodes.v;
    run.solution.phi = p.lattice.nodes.phi;
    run.solution.relative_residual = run.relaxation->relative_residual;
  } else {
    run.solution = solve_static(p.lattice, p.bc);
    p.lattice.nodes.u = run.solution.u;
    p.lattice.nodes.v = run.solution.v;
    p.lattice.nodes.phi = run.solution.phi;
  }
  p.times.solve = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.probes = evaluate_probes(p);
  return run;
}

nlohmann::json run_summary(const Problem& p, const StaticRun& run) {
  nlohmann::json j = summary_header(p);
  if (run.relaxation)
    j["solver"] = {{"kind", "dynamic relaxation"},
                   {"iterations", run.relaxation->iterations},
                   {"relative_residual", run.relaxation->relative_residual}};
  else
    j["solver"] = {{"kind", "sparse LDLT (Eigen SimplicialLDLT)"},
                   {"unknowns", run.solution.n_free},
                   {"relative_residual", run.solution.relative_residual},
                   {"backward_error", run.solution.backward_error}};
  j["timings_seconds"] = {{"mesh", p.times.mesh}, {"mapping", p.times.mapping},
                          {"solve", p.times.solve}, {"output", p.times.output}};
  j["probes"] = nlohmann::json::object();
  for (const auto& pr : run.probes) j["probes"][pr.name] = pr.value;
  return j;
}

void write_static_outputs(const std::string& dir, Problem& p, const StaticRun& run) {
  const auto t0 = std::chrono::steady_clock::now();
  OutputDir out(dir);
  if (p.deck.output.vtu)
    out.add("lattice.vtu", lattice_vtu(p.lattice, run.solution.u.data(), run.solution.v.data(),
                                       run.solution.phi.data()));
  p.times.output = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.add("summary.json", run_summary(p, run).dump(2) + "\n");
  out.commit();
}

}  // namespace lsma

#include "lsma/run/static_run.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "lsma/core/error.hpp"
#include "lsma/io/atomic_file.hpp"
#include "lsma/io/vtu_writer.hpp"

namespace lsma {

double evaluate_probe(const ProbeSpec& probe, const std::vector<int>& nodes, const TriMesh& mesh,
                      const StaticSolution& sol) {
  if (probe.quantity == ProbeSpec::Quantity::section_rotation) {
    // theta = -slope of u(y): fit u = c - theta y through the set's points.
    double ym = 0, um = 0;
    for (int a : nodes) {
      ym += mesh.y[a];
      um += sol.u[a];
    }
    ym /= nodes.size();
    um /= nodes.size();
    double syy = 0, syu = 0;
    for (int a : nodes) {
      syy += (mesh.y[a] - ym) * (mesh.y[a] - ym);
      syu += (mesh.y[a] - ym) * (sol.u[a] - um);
    }
    if (syy <= 0)
      throw InputError(probe.set.pos, "probe '" + probe.name + "': section_rotation needs points at "
                                      "two different y in set \"" + probe.set.name + "\"");
    return -syu / syy;
  }
  const std::vector<double>& f = probe.quantity == ProbeSpec::Quantity::u   ? sol.u
                                 : probe.quantity == ProbeSpec::Quantity::v ? sol.v
                                                                            : sol.phi;
  double acc = probe.stat == ProbeSpec::Stat::mean  ? 0.0
               : probe.stat == ProbeSpec::Stat::min ? std::numeric_limits<double>::infinity()
                                                    : -std::numeric_limits<double>::infinity();
  for (int a : nodes) {
    if (probe.stat == ProbeSpec::Stat::mean) acc += f[a];
    if (probe.stat == ProbeSpec::Stat::min) acc = std::min(acc, f[a]);
    if (probe.stat == ProbeSpec::Stat::max) acc = std::max(acc, f[a]);
  }
  return probe.stat == ProbeSpec::Stat::mean ? acc / nodes.size() : acc;
}

StaticRun run_static(Problem& p) {
  StaticRun run;
  const auto t0 = std::chrono::steady_clock::now();
  run.solution = solve_static(p.lattice, p.bc);
  p.times.solve = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  p.lattice.nodes.u = run.solution.u;
  p.lattice.nodes.v = run.solution.v;
  p.lattice.nodes.phi = run.solution.phi;
  for (const auto& probe : p.deck.probes)
    run.probes.push_back({probe.name, evaluate_probe(probe, p.sets.at(probe.set.name), p.mesh, run.solution)});
  return run;
}

nlohmann::json run_summary(const Problem& p, const StaticRun& run) {
  nlohmann::json j;
  j["lsma_version"] = LSMA_VERSION;
  j["deck"] = p.deck.path;
  j["threads"] = omp_get_max_threads();
  j["nodes"] = p.lattice.n_nodes();
  j["springs"] = p.lattice.n_springs();
  j["triangles"] = p.mesh.n_tris();
  j["model"] = to_string(p.fe.model);
  j["resolved_deck"] = p.deck.resolved();
  j["mapping"] = {{"max_block_row_sum", p.max_block_row_sum}};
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

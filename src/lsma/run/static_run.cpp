#include "lsma/run/static_run.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "lsma/core/error.hpp"
#include "lsma/forces/element_corotated_forces.hpp"
#include "lsma/forces/node_frame_forces.hpp"
#include "lsma/forces/reference_forces.hpp"
#include "lsma/io/atomic_file.hpp"
#include "lsma/mapping/element_blocks.hpp"
#include "lsma/output/vtu_writer.hpp"
#include "lsma/run/probes.hpp"
#include "lsma/run/vtu_frame.hpp"
#include "lsma/statics/load_stepping.hpp"
#include "lsma/statics/sequentially_linear.hpp"

namespace lsma {

namespace {

// The forces of an equilibrium reached, for the force probes: f_int of the analysis's own
// spring forces at the lattice's state, f_ext at load factor lambda (dead loads scaled, follower
// loads on the current boundary) and the reactions R = -(f_int + f_ext) at the prescribed DOFs
// (f_int + f_ext + R = 0; zero elsewhere). The linear analyses take the linear springs (the
// static solve's K and dynamic relaxation's forces), the nonlinear one the objective forces
// Newton balanced.
struct EquilibriumForces {
  std::array<std::vector<double>, 3> internal, reaction;
  ProbeForces view() const {
    return {{internal[0].data(), internal[1].data(), internal[2].data()},
            {reaction[0].data(), reaction[1].data(), reaction[2].data()}};
  }
};

EquilibriumForces equilibrium_forces(const Problem& p, double lambda) {
  const Lattice& lat = p.lattice;
  const auto& nd = lat.nodes;
  const int n = lat.n_nodes();
  EquilibriumForces f;
  for (auto* a : {&f.internal, &f.reaction})
    for (auto& x : *a) x.assign(n, 0.0);
  auto& fi = f.internal;
  const AnalysisSpec& a = p.deck.analysis;
  if (a.kind != AnalysisSpec::Kind::nonlinear)
    linear_spring_forces(lat, nd.u.data(), nd.v.data(), nd.phi.data(), fi[0].data(), fi[1].data(),
                         fi[2].data());
  else if (a.nonlinear.forces == AnalysisSpec::Forces::element)
    element_corotated_forces(lat.elements, nd, nd.u.data(), nd.v.data(), nd.phi.data(),
                             fi[0].data(), fi[1].data(), fi[2].data());
  else if (lat.has_rotation())
    NodeFrameForceKernel(NewtonOptions{}.frame)
        .compute(lat, nd.u.data(), nd.v.data(), nd.phi.data(), fi[0].data(), fi[1].data(),
                 fi[2].data());
  else
    linear_spring_forces(lat, nd.u.data(), nd.v.data(), nd.phi.data(), fi[0].data(), fi[1].data(),
                         fi[2].data());
  std::array<std::vector<double>, 3> fe;
  for (auto& x : fe) x.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    fe[0][i] = lambda * p.bc.fx[i];
    fe[1][i] = lambda * p.bc.fy[i];
    fe[2][i] = lambda * p.bc.moment[i];
  }
  for (const auto& l : p.follower_loads)
    add_follower_forces(l, nd, nd.u.data(), nd.v.data(), lambda, fe[0].data(), fe[1].data(),
                        fe[2].data());
  // cst: phi is no unknown of its solve (its prescriptions and moments are ignored).
  std::vector<char> held(3 * static_cast<std::size_t>(n), 0);
  for (const auto& pd : p.bc.prescribed) {
    if (pd.dof >= lat.dofs_per_node) continue;
    const std::size_t g = 3 * static_cast<std::size_t>(pd.node) + pd.dof;
    if (held[g]++) continue;
    f.reaction[pd.dof][pd.node] = -(fi[pd.dof][pd.node] + fe[pd.dof][pd.node]);
  }
  return f;
}

std::vector<ProbeValue> probes_at(const Problem& p, double lambda) {
  if (!probes_read_forces(p.deck)) return evaluate_probes(p);
  const EquilibriumForces f = equilibrium_forces(p, lambda);
  const ProbeForces view = f.view();
  return evaluate_probes(p, &view);
}

// Newton over the deck's load levels: dead loads and follower loads scaled by the load
// factor k / load_steps, each level from the previous equilibrium (step_load_factor halves a
// step that fails). Section rotations are unwrapped from level to level, past +-pi.
void run_nonlinear(Problem& p, StaticRun& run, const LevelCallback& on_level) {
  const AnalysisSpec& a = p.deck.analysis;
  check_supports(p.lattice, p.bc.prescribed);  // Newton's LU would not always see a free mode
  NewtonOptions options;
  options.tolerance = a.nonlinear.tolerance;
  options.max_iterations = static_cast<int>(a.nonlinear.max_iterations);
  if (a.nonlinear.forces == AnalysisSpec::Forces::element) {
    add_element_blocks(p.mesh, p.fe, p.lattice);
    options.element_forces = true;
  }
  const LoadsAtFactor loads_at = [&p](double lambda) -> ExternalForces {
    return [&p, lambda](const Lattice& L, const Complex* u, const Complex* v, Complex* fx,
                        Complex* fy, Complex* m) {
      for (int i = 0; i < L.n_nodes(); ++i) {
        fx[i] += lambda * p.bc.fx[i];
        fy[i] += lambda * p.bc.fy[i];
        m[i] += lambda * p.bc.moment[i];
      }
      for (const auto& f : p.follower_loads)
        add_follower_forces(f, L.nodes, u, v, lambda, fx, fy, m);
    };
  };
  double lambda_done = 0;
  for (long k = 1; k <= a.nonlinear.load_steps; ++k) {
    const double lambda = static_cast<double>(k) / static_cast<double>(a.nonlinear.load_steps);
    const LoadStepResult step =
        step_load_factor(p.lattice, p.bc.prescribed, loads_at, lambda_done, lambda, options, 1e-6);
    lambda_done = lambda;
    LoadLevel level;
    level.load_factor = lambda;
    level.newton_iterations = step.iterations;
    level.step_cuts = step.cuts;
    level.relative_residual = step.last.relative_residual;
    level.probes = probes_at(p, lambda);
    for (std::size_t r = 0; r < level.probes.size(); ++r) {  // continuous from the level before
      if (p.deck.probes[r].quantity != ProbeSpec::Quantity::section_rotation) continue;
      double& theta = level.probes[r].value;
      const double before = run.levels.empty() ? 0.0 : run.levels.back().probes[r].value;
      theta += 2 * M_PI * std::round((before - theta) / (2 * M_PI));
    }
    if (on_level) on_level(p, level);
    run.levels.push_back(std::move(level));
  }
  run.solution.u = p.lattice.nodes.u;
  run.solution.v = p.lattice.nodes.v;
  run.solution.phi = p.lattice.nodes.phi;
  run.solution.relative_residual = run.levels.back().relative_residual;
}

// The probe columns of a levels.csv row: the header's names, or a row's values (each ends
// the line).
void append_probe_names(std::string& csv, const std::vector<ProbeValue>& probes) {
  for (const auto& pr : probes) csv += "," + pr.name;
  csv += "\n";
}
void append_probe_values(std::string& csv, const std::vector<ProbeValue>& probes) {
  char buf[32];
  for (const auto& pr : probes) {
    std::snprintf(buf, sizeof buf, ",%.12g", pr.value);
    csv += buf;
  }
  csv += "\n";
}

// The sequentially linear analysis: the deck's loads and prescribed values are the pattern at
// load factor 1; every event is recorded with its probes, and the [[stop]] rules are checked
// at each (probe rules over the events so far, break_in on the springs broken or released).
void run_sequential(Problem& p, StaticRun& run, std::optional<Fracture>& fracture) {
  add_element_blocks(p.mesh, p.fe, p.lattice);
  fracture.emplace(p.lattice, p.mesh, fracture_options(p));
  std::vector<SofteningLaw> law_of_triangle;
  law_of_triangle.reserve(p.mesh.tri_region.size());
  for (int region : p.mesh.tri_region) {
    const Material& m = p.fe.region_material[region];
    law_of_triangle.push_back(softening_law(m, p.deck.plane));
  }
  SequentiallyLinearOptions options;
  options.saw_tooth_ratio = p.deck.analysis.sequentially_linear.saw_tooth_ratio;
  options.max_events = p.deck.analysis.sequentially_linear.max_events;
  const auto& stops = p.deck.stops;
  std::vector<double> peak(stops.size(), 0.0);
  std::vector<long> rows_below(stops.size(), 0);
  std::size_t logged = 0;
  long broken = 0;
  const EventObserver observer = [&](const SequentialEvent& ev) {
    EventLevel level{ev, probes_at(p, ev.load_factor)};
    run.events.push_back(level);
    for (const auto& log = fracture->log(); logged < log.size(); ++logged) {
      const BreakEvent& b = log[logged];
      if (b.mode != BreakMode::released) ++broken;
      for (std::size_t s = 0; s < stops.size() && run.stop_rule < 0; ++s) {
        const auto& box = p.stop_boxes[s];
        if (stops[s].criterion == StopCriterion::break_in && b.x >= box[0] && b.x <= box[2] &&
            b.y >= box[1] && b.y <= box[3])
          run.stop_rule = static_cast<int>(s);
      }
    }
    for (std::size_t s = 0; s < stops.size() && run.stop_rule < 0; ++s) {
      bool holds = false;
      if (stops[s].criterion == StopCriterion::broken_at_least)
        holds = broken >= stops[s].broken_at_least;
      if (stops[s].criterion == StopCriterion::probe_peak) {
        const double x = std::abs(level.probes[stops[s].probe_index].value);
        peak[s] = std::max(peak[s], x);
        rows_below[s] = x < stops[s].below_fraction_of_peak * peak[s] ? rows_below[s] + 1 : 0;
        holds = rows_below[s] >= stops[s].rows_below;
      }
      if (holds) run.stop_rule = static_cast<int>(s);
    }
    return run.stop_rule >= 0;
  };
  run.sequential =
      run_sequentially_linear(p.lattice, p.bc, *fracture, law_of_triangle, options, observer);
  run.stopped_by = run.stop_rule >= 0 ? stops[run.stop_rule].name : run.sequential->ended_by;
  run.triangle_weights = fracture->triangle_weights();
  run.solution.u = p.lattice.nodes.u;
  run.solution.v = p.lattice.nodes.v;
  run.solution.phi = p.lattice.nodes.phi;
  if (!run.events.empty())
    run.solution.relative_residual = run.events.back().event.relative_residual;
}

}  // namespace

StaticRun run_static(Problem& p, const LevelCallback& on_level,
                     const LinearStaticSolve& linear_solve) {
  StaticRun run;
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<Fracture> fracture;  // the sequentially linear analysis's
  if (p.deck.analysis.kind == AnalysisSpec::Kind::nonlinear) {
    run_nonlinear(p, run, on_level);
  } else if (p.deck.analysis.kind == AnalysisSpec::Kind::sequentially_linear) {
    run_sequential(p, run, fracture);
    if (run.events.empty())
      throw SolveError("sequentially linear analysis: no event (" + run.sequential->end_detail +
                       ")");
  } else if (p.deck.analysis.kind == AnalysisSpec::Kind::relaxation) {
    run.relaxation = relax_to_equilibrium(p.lattice, p.bc, p.deck.analysis.relaxation.tolerance,
                                          p.deck.analysis.relaxation.max_iterations);
    if (!run.relaxation->converged)
      throw SolveError("dynamic relaxation did not converge: relative force residual " +
                       std::to_string(run.relaxation->relative_residual) + " after " +
                       std::to_string(run.relaxation->iterations) + " iterations (tolerance " +
                       std::to_string(p.deck.analysis.relaxation.tolerance) +
                       "); raise analysis.max_iterations");
    run.solution.u = p.lattice.nodes.u;
    run.solution.v = p.lattice.nodes.v;
    run.solution.phi = p.lattice.nodes.phi;
    run.solution.relative_residual = run.relaxation->relative_residual;
  } else {
    run.solution = linear_solve ? linear_solve(p.lattice, p.bc) : solve_static(p.lattice, p.bc);
    p.lattice.nodes.u = run.solution.u;
    p.lattice.nodes.v = run.solution.v;
    p.lattice.nodes.phi = run.solution.phi;
  }
  p.times.solve = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.probes = !run.events.empty()  ? run.events.back().probes
               : run.levels.empty() ? probes_at(p, 1.0)
                                    : run.levels.back().probes;
  return run;
}

nlohmann::json run_summary(const Problem& p, const StaticRun& run) {
  nlohmann::json j = summary_header(p);
  j["status"] = "completed";  // a static run writes its files only when it has succeeded
  // MPI ranks (parallel/petsc_static_solve.hpp); 1: one process
  j["ranks"] = run.solution.distributed ? run.solution.distributed->ranks : 1;
  j["reason"] = "solved";
  if (run.sequential) {
    const SequentialResult& r = *run.sequential;
    const auto& spec = p.deck.analysis.sequentially_linear;
    double peak = 0;
    long peak_event = 0;
    for (const auto& e : run.events)
      if (e.event.load_factor > peak) peak = e.event.load_factor, peak_event = e.event.index;
    const double scale = std::max(r.external_work, 1e-300);
    j["solver"] = {
        {"kind", "sequentially linear (event by event; CHOLMOD LDL^T with rank updates)"},
        {"saw_tooth_ratio", spec.saw_tooth_ratio},
        {"max_events", spec.max_events},
        {"events", run.events.size()},
        {"stopped_by", run.stopped_by},
        {"stop_rule",
         run.stop_rule >= 0 ? stop_json(p.deck.stops[run.stop_rule]) : nlohmann::json()},
        {"end_detail", r.end_detail},
        {"peak_load_factor", peak},
        {"peak_event", peak_event},
        {"factorizations", r.factorizations},
        {"factor_updates", r.updates},
        {"factor_nonzeros", r.factor_nonzeros},
        {"max_relative_residual", 0.0},
        {"seconds",
         {{"solve", r.solve_seconds}, {"update", r.update_seconds}, {"search", r.search_seconds}}}};
    double worst = 0;
    for (const auto& e : run.events) worst = std::max(worst, e.event.relative_residual);
    j["solver"]["max_relative_residual"] = worst;
    j["energy"] = {{"external_work", r.external_work},
                   {"elastic", r.elastic_energy},
                   {"dissipation", r.dissipation},
                   {"material_dissipation", r.material_dissipation},
                   {"checks",
                    {{"ok", r.min_dissipation_increment >= -1e-9 * scale &&
                                r.min_snap_release >= -1e-9 * scale},
                     {"min_dissipation_increment", r.min_dissipation_increment},
                     {"min_snap_release", r.min_snap_release},
                     {"rule",
                      "each event's dissipation >= -1e-9 W, and >= its triangles' own (saw-tooth) "
                      "share -1e-9 W"}}}};
  } else if (!run.levels.empty()) {
    j["solver"] = {{"kind", "Newton over load levels (complex-step tangent, SparseLU)"},
                   {"forces", to_string(p.deck.analysis.nonlinear.forces)},
                   {"relative_residual", run.solution.relative_residual},
                   {"levels", nlohmann::json::array()}};
    for (const auto& l : run.levels)
      j["solver"]["levels"].push_back({{"load_factor", l.load_factor},
                                       {"newton_iterations", l.newton_iterations},
                                       {"step_cuts", l.step_cuts},
                                       {"relative_residual", l.relative_residual}});
  } else if (run.relaxation)
    j["solver"] = {{"kind", "dynamic relaxation"},
                   {"iterations", run.relaxation->iterations},
                   {"relative_residual", run.relaxation->relative_residual}};
  else if (const auto& d = run.solution.distributed) {
    nlohmann::json solves = nlohmann::json::array();
    for (std::size_t k = 0; k < d->iterations.size(); ++k)
      solves.push_back(
          {{"iterations", d->iterations[k]}, {"relative_residual", d->relative_residuals[k]}});
    j["solver"] = {{"kind", "PETSc on " + std::to_string(d->ranks) + " MPI ranks: " + d->method +
                                ", refined with double-double residuals"},
                   {"distributed_solver", d->solver},
                   {"unknowns", run.solution.n_free},
                   {"relative_residual", run.solution.relative_residual},
                   {"refinement_steps", run.solution.refinement_steps},
                   {"unrefined_relative_residual", run.solution.unrefined_relative_residual},
                   {"rounded_relative_residual", run.solution.rounded_relative_residual},
                   {"backward_error", run.solution.backward_error},
                   {"petsc_solves", solves},
                   {"setup_seconds", d->setup_seconds},
                   {"refinement_seconds", run.solution.refinement_seconds}};
  } else
    j["solver"] = {
        {"kind", "sparse LDLT (Eigen SimplicialLDLT), refined with double-double residuals"},
        {"unknowns", run.solution.n_free},
        {"relative_residual", run.solution.relative_residual},
        {"refinement_steps", run.solution.refinement_steps},
        {"unrefined_relative_residual", run.solution.unrefined_relative_residual},
        {"rounded_relative_residual", run.solution.rounded_relative_residual},
        {"backward_error", run.solution.backward_error},
        {"factor_seconds", run.solution.factor_seconds},
        {"refinement_seconds", run.solution.refinement_seconds}};
  j["timings_seconds"] = {{"mesh", p.times.mesh},
                          {"mapping", p.times.mapping},
                          {"solve", p.times.solve},
                          {"output", p.times.output}};
  j["probes"] = nlohmann::json::object();
  for (const auto& pr : run.probes) j["probes"][pr.name] = pr.value;
  return j;
}

void write_static_outputs(const std::string& dir, Problem& p, const StaticRun& run) {
  const auto t0 = std::chrono::steady_clock::now();
  OutputDir out(dir);
  if (p.deck.output.vtu) {
    // The strains in the triangles' co-rotated frames where the forces are objective
    // (nonlinear), in the global frame for the linear springs (output/triangle_fields.hpp).
    const FrameTriangles tris = frame_triangles(p);
    const StaticSolution& x = run.solution;
    LatticeFrame f{.lattice = &p.lattice,
                   .triangles = &tris,
                   .u = x.u.data(),
                   .v = x.v.data(),
                   .phi = x.phi.data()};
    f.corotated = p.deck.analysis.kind == AnalysisSpec::Kind::nonlinear;
    if (!run.triangle_weights.empty()) f.triangle_weight = &run.triangle_weights;
    const VtuFormat format = p.deck.output.vtu_format;
    const VtuPrecision precision = p.deck.output.vtu_precision;
    out.add("lattice.vtu", lattice_vtu(f, format, precision));
    out.add("springs.vtu",
            springs_vtu(p.lattice, x.u.data(), x.v.data(), x.phi.data(), format, precision));
  }
  if (!run.events.empty()) {
    std::string csv =
        "event,load_factor,kind,element,tooth,threshold,broken,damaged,released,external_work,"
        "elastic_energy,dissipation,material_dissipation,relative_residual";
    append_probe_names(csv, run.events.front().probes);
    char buf[256];
    for (const auto& l : run.events) {
      const SequentialEvent& e = l.event;
      std::snprintf(buf, sizeof buf,
                    "%ld,%.12g,%s,%d,%d,%.9g,%ld,%ld,%ld,%.12g,%.12g,%.12g,%.12g,%.3e", e.index,
                    e.load_factor, to_string(e.kind), e.element, e.tooth, e.threshold, e.broken,
                    e.damaged, e.released, e.external_work, e.elastic_energy, e.dissipation,
                    e.material_dissipation, e.relative_residual);
      csv += buf;
      append_probe_values(csv, l.probes);
    }
    out.add("levels.csv", std::move(csv));
  }
  if (!run.levels.empty()) {
    std::string csv = "load_factor,newton_iterations,step_cuts,relative_residual";
    append_probe_names(csv, run.levels.front().probes);
    char buf[64];
    for (const auto& l : run.levels) {
      std::snprintf(buf, sizeof buf, "%.9g,%d,%d,%.3e", l.load_factor, l.newton_iterations,
                    l.step_cuts, l.relative_residual);
      csv += buf;
      append_probe_values(csv, l.probes);
    }
    out.add("levels.csv", std::move(csv));
  }
  p.times.output = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.add("summary.json", run_summary(p, run).dump(2) + "\n");
  out.commit();
}

}  // namespace lsma

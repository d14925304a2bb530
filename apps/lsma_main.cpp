// lsma: the command-line program. Parses options, calls the library, and is the only place
// that catches: every error surfaces here as one message on stderr and a non-zero exit.
//   lsma run DECK --out DIR      the deck's analysis (static, relaxation or dynamic) -> DIR/
//   lsma audit DECK              does the spring network reproduce the FE stiffness?
//   lsma verify [STUDY...] --out DIR   the paper's verification studies -> DIR/report.md
//   lsma crack DIR [options]     the causal crack-tip tracker on a fracture run's output
#include <omp.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "lsma/core/error.hpp"
#include "lsma/io/deck.hpp"
#include "lsma/mapping/audit.hpp"
#include "lsma/run/crack_report.hpp"
#include "lsma/run/dynamic_run.hpp"
#include "lsma/run/interrupt.hpp"
#include "lsma/run/output_dir.hpp"
#include "lsma/run/problem.hpp"
#include "lsma/run/run_control.hpp"
#include "lsma/run/static_run.hpp"
#include "lsma/run/thread_tuner.hpp"
#include "lsma/verify/plot_script.hpp"
#include "lsma/verify/studies.hpp"
#ifdef LSMA_MPI
#include "lsma/io/atomic_file.hpp"
#include "lsma/parallel/distributed_run.hpp"
#include "lsma/parallel/mpi_session.hpp"
#include "lsma/parallel/partition_report.hpp"
#endif
#ifdef LSMA_PETSC
#include "lsma/parallel/petsc_static_solve.hpp"
#endif

namespace {

// Under mpirun with more than one rank, `lsma run` of a dynamic deck is the distributed run
// (parallel/distributed_run.hpp): rank 0 writes the folder and prints, the other ranks are
// silent. Everything else (and every run of a build without LSMA_MPI) is one process.
[[maybe_unused]] int mpi_rank = 0;  // used only with LSMA_MPI
int mpi_ranks = 1;
bool distributed() { return mpi_ranks > 1; }

// Progress of a dynamic run on stderr (stdout keeps the result): rewritten in place (`\r`)
// on a terminal; anywhere else (a file, a pipe, a captured log) whole lines, one when a tenth
// of the run has passed or 10 s since the last line, and the last, so that a log reads line by
// line and does not flood.
lsma::ProgressFn progress_printer() {
  struct State {
    long tenth = -1;
    std::chrono::steady_clock::time_point last{};
  };
  const bool tty = ::isatty(2);
  auto state = std::make_shared<State>();
  return [tty, state](const lsma::ProgressInfo& p) {
    const double pct = 100.0 * p.step / std::max(1L, p.total_steps);
    char line[200];
    int n = std::snprintf(line, sizeof line, "[%5.1f%%] step %ld/%ld  %.3g steps/s  %.0f s left",
                          pct, p.step, p.total_steps, p.steps_per_second, p.seconds_left);
    if (p.broken >= 0) n += std::snprintf(line + n, sizeof line - n, "  broken %ld", p.broken);
    std::snprintf(line + n, sizeof line - n, "  |balance|/work %.1e", p.balance_ratio);
    const bool last = p.last;  // a stop rule may end the run before total_steps
    if (tty) {
      std::fprintf(stderr, "\r%s\033[K%s", line, last ? "\n" : "");
      return;
    }
    const auto now = std::chrono::steady_clock::now();
    const long tenth = static_cast<long>(pct / 10.0);
    if (tenth > state->tenth || now - state->last >= std::chrono::seconds(10) || last) {
      state->tenth = tenth;
      state->last = now;
      std::fprintf(stderr, "%s\n", line);
    }
  };
}

int cmd_run_dynamic(lsma::Problem& p, const std::string& deck_path, const std::string& out_dir,
                    lsma::OutputMode mode, bool quiet) {
  const lsma::ProgressFn progress = quiet ? lsma::ProgressFn{} : progress_printer();
#ifdef LSMA_MPI
  if (distributed()) {
    // SIGINT and SIGTERM on any rank end the run at its next row, with a checkpoint
    // (docs/parallel.md, "Interrupts"); every rank then exits with 128 + the signal.
    lsma::install_interrupt_handlers();
    const auto r = lsma::run_dynamic_distributed(p, {out_dir, mode}, progress);
    if (r.status == "interrupted") {
      if (mpi_rank == 0) std::fprintf(stderr, "%s: %s\n", out_dir.c_str(), r.reason.c_str());
      return 128 + r.signal;
    }
    if (mpi_rank != 0) return 0;
    if (!r.ledger_check.ok())
      std::fprintf(stderr, "warning: %s", r.ledger_check.violations_text().c_str());
    if (!quiet) {
      std::printf(
          "%s: %d nodes, %d springs, %d ranks, %ld steps of %.4g s to t = %.4g s, stopped by "
          "%s, energy balance %.2e J\n",
          deck_path.c_str(), p.lattice.n_nodes(), p.lattice.n_springs(), mpi_ranks, r.steps, r.dt,
          r.end_time, r.stopped_by.c_str(), r.energy.balance());
      for (const auto& pr : r.probes) std::printf("  %-24s %.9g\n", pr.name.c_str(), pr.value);
      std::printf("wrote %s/summary.json, timeseries.csv\n", out_dir.c_str());
    }
    return 0;
  }
#endif
  // Ctrl-C and SIGTERM end the run after its step, with a checkpoint (run/interrupt.hpp).
  lsma::install_interrupt_handlers();
  const auto r = lsma::run_dynamic(p, {out_dir, mode}, progress);
  if (r.status == "interrupted") {
    std::fprintf(stderr, "%s: %s\n", out_dir.c_str(), r.reason.c_str());
    return 128 + r.signal;  // the shell's convention for a process ended by a signal
  }
  // A violated invariant is a warning, even with --quiet: the run's files are written, and
  // summary.json's energy.checks says which rule failed where.
  if (!r.ledger_check.ok())
    std::fprintf(stderr, "warning: %s", r.ledger_check.violations_text().c_str());
  if (!quiet) {
    std::printf(
        "%s: %d nodes, %d springs, %ld steps of %.4g s (limit %.4g s) to t = %.4g s, stopped by "
        "%s, energy balance %.2e J\n",
        deck_path.c_str(), p.lattice.n_nodes(), p.lattice.n_springs(), r.steps, r.dt, r.dt_limit,
        r.end_time, r.stopped_by.c_str(), r.energy.balance());
    const lsma::LedgerCheck& lc = r.ledger_check;
    if (lc.ok())
      std::printf("energy ledger: its %zu invariants hold at all %ld output steps\n",
                  lc.invariants().size(), lc.rows());
    for (const auto& pr : r.probes) std::printf("  %-24s %.9g\n", pr.name.c_str(), pr.value);
    std::printf("wrote %s/summary.json, timeseries.csv%s\n", out_dir.c_str(),
                r.frames > 0        ? ", lattice.pvd, springs.pvd and frames/"
                : p.deck.output.vtu ? ", lattice.vtu and springs.vtu"
                                    : "");
  }
  return 0;
}

int cmd_run(const std::string& deck_path, const std::string& out_dir, lsma::OutputMode mode,
            bool quiet, const std::vector<std::string>& overrides) {
  // The folder's rule first (run/output_dir.hpp): a refused --out costs no setup. Distributed:
  // rank 0 looks, and every rank hears its verdict.
#ifdef LSMA_MPI
  lsma::agree_on_root([&] {
    lsma::check_output_dir(out_dir, mode);
    return 0;
  });
#else
  lsma::check_output_dir(out_dir, mode);
#endif
  lsma::Problem p = lsma::build_problem(lsma::read_deck(deck_path, overrides));
  const lsma::AnalysisSpec::Kind kind = p.deck.analysis.kind;
  // Distributed: the dynamic run, and with PETSc the linear static solve.
#ifdef LSMA_PETSC
  const bool distributed_kind =
      kind == lsma::AnalysisSpec::Kind::dynamic || kind == lsma::AnalysisSpec::Kind::static_solve;
#else
  const bool distributed_kind = kind == lsma::AnalysisSpec::Kind::dynamic;
#endif
  if (distributed() && !distributed_kind)
    throw lsma::InputError(lsma::SourcePos{deck_path, 0, 0},
                           "a " + lsma::to_string(kind) +
                               " analysis does not run distributed yet (issue 17, work in "
                               "progress): run it in one process (without mpirun)");
  if (kind == lsma::AnalysisSpec::Kind::dynamic)
    return cmd_run_dynamic(p, deck_path, out_dir, mode, quiet);
  if (mode == lsma::OutputMode::resume)
    throw lsma::InputError(deck_path +
                           ": --resume continues dynamic runs; this deck's analysis "
                           "is static");
  lsma::LinearStaticSolve linear_solve;  // one process: the sparse LDLT
#ifdef LSMA_PETSC
  if (distributed()) {
    if (mpi_ranks > p.lattice.n_nodes())
      throw lsma::InputError(p.deck.mesh.pos,
                             "mpirun -np " + std::to_string(mpi_ranks) + ": more ranks than " +
                                 std::to_string(p.lattice.n_nodes()) + " lattice points");
    lsma::PetscStaticOptions options;
    options.solver = p.deck.analysis.static_solve.distributed_solver;
    linear_solve = [options](const lsma::Lattice& lat, const lsma::BoundaryConditions& bc) {
      return lsma::solve_static_petsc(lat, bc, options);
    };
  }
#endif
  const lsma::StaticRun run = lsma::run_static(p, {}, linear_solve);
  // Only now: a failed solve leaves DIR as it was. Distributed: rank 0 writes, every rank
  // hears how it went.
#ifdef LSMA_MPI
  lsma::agree_on_root([&] {
    lsma::prepare_output_dir(out_dir, mode);
    lsma::write_static_outputs(out_dir, p, run);
    return 0;
  });
  if (mpi_rank != 0) return 0;
#else
  lsma::prepare_output_dir(out_dir, mode);
  lsma::write_static_outputs(out_dir, p, run);
#endif
  if (!quiet) {
    if (run.sequential) {
      const lsma::SequentialResult& r = *run.sequential;
      double peak = 0;
      for (const auto& e : run.events) peak = std::max(peak, e.event.load_factor);
      std::printf(
          "%s: %d nodes, %d springs, sequentially linear: %zu events (%ld factorisations, %ld "
          "updates), peak load factor %.6g; stopped by %s%s%s\n",
          deck_path.c_str(), p.lattice.n_nodes(), p.lattice.n_springs(), run.events.size(),
          r.factorizations, r.updates, peak, run.stopped_by.c_str(),
          r.end_detail.empty() ? "" : ": ", r.end_detail.c_str());
      const double scale = std::max(r.external_work, 1e-300);
      const bool ok =
          r.min_dissipation_increment >= -1e-9 * scale && r.min_snap_release >= -1e-9 * scale;
      std::printf(
          "energy: work %.6g J, elastic %.6g J, dissipated %.6g J (saw-tooth share %.6g "
          "J); %s\n",
          r.external_work, r.elastic_energy, r.dissipation, r.material_dissipation,
          ok ? "dissipation never decreases" : "WARNING: the dissipation decreased");
    } else if (!run.levels.empty()) {
      int iterations = 0, cuts = 0;
      for (const auto& l : run.levels) iterations += l.newton_iterations, cuts += l.step_cuts;
      std::printf(
          "%s: %d nodes, %d springs, Newton over %zu load levels: %d iterations, %d step cuts, "
          "final residual %.1e\n",
          deck_path.c_str(), p.lattice.n_nodes(), p.lattice.n_springs(), run.levels.size(),
          iterations, cuts, run.solution.relative_residual);
    } else if (run.relaxation)
      std::printf("%s: %d nodes, %d springs, dynamic relaxation: %ld iterations, residual %.1e\n",
                  deck_path.c_str(), p.lattice.n_nodes(), p.lattice.n_springs(),
                  run.relaxation->iterations, run.relaxation->relative_residual);
    else if (const auto& d = run.solution.distributed) {
      int iterations = 0;
      for (int its : d->iterations) iterations += its;
      std::printf(
          "%s: %d nodes, %d springs, %d ranks, PETSc %s: %zu solves (%d iterations), relative "
          "residual %.1e after %d refinement steps (%.1e in the written doubles)\n",
          deck_path.c_str(), p.lattice.n_nodes(), p.lattice.n_springs(), d->ranks,
          d->solver.c_str(), d->iterations.size(), iterations, run.solution.relative_residual,
          run.solution.refinement_steps, run.solution.rounded_relative_residual);
    } else
      std::printf(
          "%s: %d nodes, %d springs, relative residual %.1e after %d refinement steps "
          "(%.1e in the written doubles)\n",
          deck_path.c_str(), p.lattice.n_nodes(), p.lattice.n_springs(),
          run.solution.relative_residual, run.solution.refinement_steps,
          run.solution.rounded_relative_residual);
    for (const auto& pr : run.probes) std::printf("  %-24s %.9g\n", pr.name.c_str(), pr.value);
    std::printf("wrote %s/summary.json%s%s\n", out_dir.c_str(),
                run.levels.empty() && run.events.empty() ? "" : ", levels.csv",
                p.deck.output.vtu ? ", lattice.vtu and springs.vtu" : "");
  }
  return 0;
}

int cmd_audit(const std::string& deck_path, unsigned seed) {
  const lsma::Deck deck = lsma::read_deck(deck_path);
  lsma::Problem p = lsma::build_problem(deck);
  const auto a = lsma::audit_mapping(p.mesh, p.fe, p.lattice, p.max_block_row_sum, seed);
  std::printf("deck                %s\n%s", deck_path.c_str(),
              lsma::to_text(a, p.fe.model).c_str());
  return 0;
}

#ifdef LSMA_MPI
// lsma partition: the deck's lattice cut for each rank count, one line each (and JSON).
int cmd_partition(const std::string& deck_path, const std::vector<int>& ranks,
                  const std::vector<std::string>& overrides, const std::string& json_path) {
  const lsma::Problem p = lsma::build_problem(lsma::read_deck(deck_path, overrides));
  nlohmann::json all = nlohmann::json::array();
  for (int r : ranks) all.push_back(lsma::partition_report(p, r));  // all refusals first
  std::printf("%s: %d points, %d springs\n", deck_path.c_str(), p.lattice.n_nodes(),
              p.lattice.n_springs());
  std::printf("%8s %12s %10s %10s %10s %14s %14s\n", "ranks", "owned_max", "ghosts_mean",
              "ghosts_max", "neighb_max", "halo_B/step", "max_rank_B");
  for (const auto& j : all)
    std::printf("%8d %12ld %10.1f %10ld %10ld %14ld %14ld\n", j["ranks"].get<int>(),
                j["owned"]["max"].get<long>(), j["ghosts"]["mean"].get<double>(),
                j["ghosts"]["max"].get<long>(), j["neighbour_ranks"]["max"].get<long>(),
                j["halo_bytes_per_step"].get<long>(), j["max_rank_bytes_per_step"].get<long>());
  if (!json_path.empty()) lsma::write_file_atomically(json_path, all.dump(2) + "\n");
  return 0;
}
#endif

/// `n` comma-separated finite numbers of option `name`, or an InputError naming the option.
std::vector<double> numbers(const std::string& name, const std::string& text, std::size_t n,
                            const char* form) {
  std::vector<double> v;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string f = text.substr(start, comma - start);
    char* stop = nullptr;
    const double x = std::strtod(f.c_str(), &stop);
    if (f.empty() || *stop != '\0' || !std::isfinite(x)) {
      v.clear();
      break;
    }
    v.push_back(x);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (v.size() != n)
    throw lsma::InputError(name + ": `" + text + "` is not " + std::to_string(n) + " numbers " +
                           form);
  return v;
}

struct CrackArgs {
  std::string dir, notch_tip, direction;
  std::vector<std::string> gauges;
  // NaN: not given (the tracker's default).
  double depth = std::nan(""), rayleigh_speed = std::nan(""), window = std::nan(""),
         min_advance = std::nan(""), max_step = std::nan(""), root_tolerance = std::nan("");
  bool no_figure = false, quiet = false;
};

int cmd_crack(const CrackArgs& a) {
  lsma::TrackerOptions o;
  if (!a.notch_tip.empty()) {
    const auto v = numbers("--notch-tip", a.notch_tip, 2, "X,Y");
    o.notch_tip = std::array<double, 2>{v[0], v[1]};
  }
  if (!a.direction.empty()) {
    const auto v = numbers("--direction", a.direction, 2, "DX,DY");
    if (!(std::hypot(v[0], v[1]) > 0))
      throw lsma::InputError("--direction: `" + a.direction + "` is the zero vector");
    o.direction = std::array<double, 2>{v[0], v[1]};
  }
  for (const auto& g : a.gauges) {
    const auto v = numbers("--gauge", g, 4, "X0,Y0,X1,Y1");
    if (!(std::hypot(v[2] - v[0], v[3] - v[1]) > 0))
      throw lsma::InputError("--gauge: `" + g + "` has zero length");
    o.gauges.push_back({v[0], v[1], v[2], v[3]});
  }
  // A length, speed or time given must be > 0; not given, the tracker's default.
  const auto positive = [](const char* name, double v) {
    if (std::isnan(v)) return v;
    if (!(v > 0) || !std::isfinite(v)) {
      char text[64];
      std::snprintf(text, sizeof text, "%g", v);
      throw lsma::InputError(std::string(name) + ": " + text + " must be a finite number > 0");
    }
    return v;
  };
  const auto or_zero = [](double v) { return std::isnan(v) ? 0.0 : v; };
  o.depth = or_zero(positive("--depth", a.depth));
  o.rayleigh_speed = positive("--rayleigh-speed", a.rayleigh_speed);
  o.window = or_zero(positive("--window", a.window));
  o.min_advance = or_zero(positive("--min-advance", a.min_advance));
  o.max_step = or_zero(positive("--max-step", a.max_step));
  o.root_tolerance = or_zero(positive("--root-tolerance", a.root_tolerance));
  const lsma::CrackReport r = lsma::crack_report(a.dir, o);
  const lsma::CrackTrack& t = r.track;
  std::string figure;
  if (!a.no_figure) figure = lsma::run_plot_script("plot_crack.py", a.dir, "crack.png");
  if (!a.quiet) {
    std::printf(
        "%s: %d breaks, %d nucleations, %zu link-ups; main crack: cluster %d, length %.4g m, %zu "
        "tip moves\n",
        a.dir.c_str(), t.events, t.nucleations, t.link_ups.size(), t.main_cluster,
        t.tip_history.empty() ? 0.0 : t.tip_history.back().a, t.tip_history.size());
    std::printf(
        "tip speed (least squares, window %.3g s, advance >= %.3g m, steps <= %.3g m): max %.4g "
        "m/s, mean %.4g m/s, fit %.4g m/s over %zu windows; Rayleigh speed %.4g m/s (%s): "
        "max/c_R = %.3f\n",
        t.window, t.min_advance, t.max_step, t.max_speed, t.mean_speed, t.fit_speed,
        t.windows.size(), t.rayleigh_speed,
        r.json["rayleigh_speed_from"].get<std::string>().c_str(), t.max_speed / t.rayleigh_speed);
    if (t.deviation_reached)
      std::printf("deviation at depth %.4g m: %.2f deg (lateral %.4g m, t = %.6g s)\n", t.depth,
                  t.deviation_deg, t.deviation_lateral, t.deviation_time);
    else if (t.main_cluster >= 0)
      std::printf("deviation at depth %.4g m: not reached\n", t.depth);
    for (const auto& g : t.gauges) {
      if (g.crossed)
        std::printf("  gauge at depth %.4g m: t = %.6g s (any crack %.6g s), speed %.4g m/s\n",
                    g.depth, g.time, g.time_any, g.gauge_speed);
      else
        std::printf("  gauge at depth %.4g m: not crossed by the main crack\n", g.depth);
    }
    std::printf("wrote %s/crack.json%s\n", a.dir.c_str(),
                a.no_figure || !figure.empty() ? "" : " and crack.png");
  }
  if (!figure.empty()) std::fprintf(stderr, "note: %s\n", figure.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // First, before any OpenMP call: the runtime reads its wait policy when it starts.
  lsma::passive_wait_by_default(argv);
#ifdef LSMA_MPI
  // MPI only when an MPI launcher started the program (parallel/mpi_session.hpp).
  lsma::MpiSession mpi(&argc, &argv);
  mpi_rank = mpi.rank();
  mpi_ranks = mpi.size();
#endif
  CLI::App app{"lsma: lattice spring model with angle springs (Wang et al., TAFM 2020)"};
  app.set_version_flag("--version", std::string("lsma ") + LSMA_VERSION);
  app.require_subcommand(1);

  std::string deck, out_dir;
  bool quiet = false;
  unsigned seed = 1;
  auto* run = app.add_subcommand(
      "run",
      "run a deck's analysis; writes DIR/summary.json, DIR/lattice.vtu, DIR/springs.vtu "
      "(and, dynamic, DIR/timeseries.csv, DIR/lattice.pvd)");
  run->add_option("deck", deck, "TOML input deck (see docs/deck.md)")->required();
  std::string resume_dir;
  bool overwrite = false;
  auto* run_out = run->add_option(
      "--out", out_dir,
      "output directory: created, or empty (see --overwrite); written as the run goes, "
      "summary.json's status says whether it is complete");
  auto* run_resume =
      run->add_option("--resume", resume_dir,
                      "continue the dynamic run whose output directory is DIR from its checkpoint "
                      "(DIR/checkpoint.lsma, docs/checkpoint.md), writing on into DIR");
  run->add_flag("--overwrite", overwrite, "clear a non-empty --out first");
  run_out->excludes(run_resume);
  run_resume->excludes("--overwrite");
  run->add_flag("--quiet,-q", quiet, "print nothing on success");
  std::string threads;
  const std::string threads_help =
      "OpenMP threads (default: OMP_NUM_THREADS, else one per core); idle threads wait "
      "passively unless OMP_WAIT_POLICY or GOMP_SPINCOUNT is set";
  auto* run_threads = run->add_option("--threads", threads, threads_help);
  bool fixed_threads = false;
  const std::string fixed_help =
      "step on all the threads always; by default a dynamic run measures, as it goes, whether "
      "one thread steps faster than all and uses the faster (the same results either way: "
      "docs/deck.md, \"Running\")";
  run->add_flag("--fixed-threads", fixed_threads, fixed_help);
  std::vector<std::string> overrides;
  run->add_option("--set", overrides,
                  "section.key=VALUE (repeatable): a deck value as if written in the deck, VALUE "
                  "in TOML (strings quoted); [[material]] etc. by number from 1: material.2.E=3e10")
      ->allow_extra_args(false);

  auto* audit =
      app.add_subcommand("audit", "check that the springs reproduce K*delta of the FE model");
  audit->add_option("deck", deck, "TOML input deck")->required();
  audit->add_option("--seed", seed, "seed of the random delta")->capture_default_str();

  std::vector<std::string> names;
  std::string verify_out = "verify-out";
  auto* verify =
      app.add_subcommand("verify", "run the paper's verification studies (all when none is named)");
  std::string study_list;
  for (const auto& s : lsma::studies()) study_list += "\n  " + s.name + ": " + s.summary;
  verify->add_option("studies", names, "studies to run:" + study_list);
  verify->add_option("--out", verify_out, "output directory")->capture_default_str();
  verify->add_flag("--quiet,-q", quiet, "no progress lines");
  auto* verify_threads = verify->add_option("--threads", threads, threads_help);
  verify->add_flag("--fixed-threads", fixed_threads, fixed_help);

#ifdef LSMA_MPI
  std::vector<int> partition_ranks;
  std::string partition_json;
  auto* partition = app.add_subcommand(
      "partition",
      "the deck's lattice cut for N ranks as `mpirun -np N lsma run` cuts it: per rank the "
      "points, ghosts and halo bytes per step (docs/parallel.md)");
  partition->add_option("deck", deck, "TOML input deck")->required();
  partition->add_option("--ranks", partition_ranks, "rank counts, comma separated: 2,4,8")
      ->required()
      ->delimiter(',');
  partition->add_option("--json", partition_json, "also write the counts to this JSON file");
  partition->add_option("--set", overrides, "section.key=VALUE (repeatable), as for run")
      ->allow_extra_args(false);
#endif

  CrackArgs crack_args;
  auto* crack = app.add_subcommand(
      "crack",
      "causal crack-tip tracker on a fracture run's output DIR (its breaks.csv, and its deck "
      "for the lattice); writes DIR/crack.json and DIR/crack.png (docs/fracture.md)");
  crack->add_option("dir", crack_args.dir, "output folder of `lsma run` with breaks.csv")
      ->required();
  crack->add_option("--notch-tip", crack_args.notch_tip,
                    "X,Y of the notch tip [m] (default: the first break is the root)");
  crack->add_option("--direction", crack_args.direction,
                    "DX,DY of the centre line (default: origin to the final tip)");
  crack->add_option("--depth", crack_args.depth,
                    "depth of the deviation along the centre line [m] (default: half the "
                    "ligament)");
  crack->add_option("--gauge", crack_args.gauges,
                    "X0,Y0,X1,Y1 of a virtual gauge line [m], repeatable (default: three lines "
                    "across the ligament at its quarters)");
  crack->add_option("--rayleigh-speed", crack_args.rayleigh_speed,
                    "Rayleigh wave speed [m/s] (default: of the first break's material)");
  crack->add_option("--window", crack_args.window,
                    "time window of the tip speed [s] (default: 10 spring lengths / c_R)");
  crack->add_option("--min-advance", crack_args.min_advance,
                    "least tip advance of a speed window [m] (default: 3 spring lengths)");
  crack->add_option("--max-step", crack_args.max_step,
                    "largest single-time tip advance inside a speed window [m] (default: 2 "
                    "spring lengths)");
  crack->add_option("--root-tolerance", crack_args.root_tolerance,
                    "largest distance of the root from the notch tip [m] (default: 3 spring "
                    "lengths)");
  crack->add_flag("--no-figure", crack_args.no_figure, "write crack.json only");
  crack->add_flag("--quiet,-q", crack_args.quiet, "print nothing on success");

  // A bad option is bad input: exit 2, as for a bad deck (CLI11 prints the message).
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (run_threads->count() + verify_threads->count() > 0)
      omp_set_num_threads(lsma::parse_threads(threads));
    lsma::set_thread_tuning(!fixed_threads);
    if (distributed() && !*run)
      throw lsma::InputError(std::string("lsma ") +
                             (*crack   ? "crack"
                              : *audit ? "audit"
                                       : "verify or partition") +
                             " runs in one process: start it without mpirun");
#ifdef LSMA_MPI
    if (*partition) return cmd_partition(deck, partition_ranks, overrides, partition_json);
#endif
    if (*crack) return cmd_crack(crack_args);
    if (*run) {
      if (run_out->count() + run_resume->count() == 0)
        throw lsma::InputError("lsma run: give --out DIR (or --resume DIR to continue a run)");
      if ((run_out->count() > 0 && out_dir.empty()) ||
          (run_resume->count() > 0 && resume_dir.empty()))
        throw lsma::InputError(std::string("lsma run: ") +
                               (run_out->count() > 0 ? "--out" : "--resume") +
                               " names no folder (an empty name)");
      const auto mode = run_resume->count() > 0 ? lsma::OutputMode::resume
                        : overwrite             ? lsma::OutputMode::overwrite
                                                : lsma::OutputMode::fresh;
      return cmd_run(deck, run_resume->count() > 0 ? resume_dir : out_dir, mode, quiet, overrides);
    }
    if (*audit) return cmd_audit(deck, seed);
    if (*verify) {
      lsma::run_studies(names, verify_out, [&](const std::string& line) {
        if (!quiet) std::cerr << line << std::endl;
      });
      if (!quiet) std::cerr << "wrote " << verify_out << "/report.md" << std::endl;
      return 0;
    }
  } catch (...) {
    // 2 input, 3 unsolvable, 4 internal (InternalError or anything else): core/error.hpp.
    const lsma::ErrorReport r = lsma::report_error(std::current_exception());
#ifdef LSMA_MPI
    // Distributed: rank 0 reports what it shares with the others (an input error, which every
    // rank meets alike, or a failure it told them of); an error of one rank alone is reported
    // by that rank and ends the job, which the other ranks would otherwise wait for.
    if (distributed()) {
      try {
        throw;
      } catch (const lsma::RankZeroFailed& e) {
        return e.exit_code;
      } catch (const lsma::InputError&) {
        if (mpi_rank != 0) return r.exit_code;
      } catch (const lsma::RunFailure&) {
        if (mpi_rank != 0) return r.exit_code;
      } catch (const lsma::SolveError&) {
        // Thrown only by what every rank computes alike (the distributed static solve's
        // supports and refinement, parallel/petsc_static_solve.hpp).
        if (mpi_rank != 0) return r.exit_code;
      } catch (...) {
        std::cerr << "rank " << mpi_rank << ": " << r.message << std::endl;
        lsma::MpiSession::abort_all(r.exit_code);
      }
    }
#endif
    std::cerr << r.message << std::endl;
    return r.exit_code;
  }
  return 0;
}

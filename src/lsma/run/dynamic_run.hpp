// A dynamic analysis of a problem (analysis type "dynamic"): Beeman time stepping to
// end_time with the deck's loads, supports and motions, and its outputs:
//   DIR/timeseries.csv   energies, balance and probes every csv_interval steps
//   DIR/frames/*.vtu     lattice states every vtu_interval steps: the triangles
//                        (lattice_*.vtu, indexed by DIR/lattice.pvd) and the springs
//                        (springs_*.vtu, by DIR/springs.pvd); vtu_interval = 0: only the
//                        final state, as DIR/lattice.vtu and DIR/springs.vtu
//   DIR/breaks.csv       with [fracture]: every broken spring
//   DIR/checkpoint.lsma  every checkpoint_interval steps and when interrupted: the state a
//                        continuation (--resume) needs (run/checkpoint.hpp)
//   DIR/summary.json     status ("running", "completed", "failed", "interrupted") and why,
//                        counts, resolved deck, time step and its limit, why the run stopped
//                        (end_time or a [[stop]] rule), final energies, the ledger's checks
//                        (dynamics/ledger_check.hpp), probes, timings
// The folder is written as the run goes: timeseries.csv and breaks.csv are flushed at every
// row of the time series (run/streamed_file.hpp), so that they end at a whole row whenever
// the run is stopped, even by SIGKILL; frames, PVD indexes, checkpoints and summary.json are
// written to a temporary name and renamed, so none ever looks whole when it is not.
// summary.json says "running" from the first step until the run ends. The folder is set up
// (run/output_dir.hpp) only after the run could be: an input error writes nothing.
// An empty DIR writes nothing: studies run decks through the same loop and read the result.
#pragma once

#include <functional>
#include <string>

#include "lsma/dynamics/explicit_dynamics.hpp"
#include "lsma/dynamics/ledger_check.hpp"
#include "lsma/fracture/break_event.hpp"
#include "lsma/run/output_dir.hpp"
#include "lsma/run/probes.hpp"
#include "lsma/run/problem.hpp"

namespace lsma {

struct ProgressInfo {
  long step = 0, total_steps = 0;
  double steps_per_second = 0, seconds_left = 0;
  long broken = -1;  // springs broken by their strain so far (-1: no [fracture])
  // |energy balance| / W at the last row of timeseries.csv, W the ledger's energy scale
  // (the largest |external work| so far, or the initial energy): the ratio its 1 % rule bounds.
  double balance_ratio = 0;
  bool last = false;  // the run has ended (at end_time or by a stop rule): the final call
};
/// Called about twice a second of wall time, and once at the end (with last set).
using ProgressFn = std::function<void(const ProgressInfo&)>;

/// Called after every step with the integrator (its time, step count, energies, forces); for
/// studies that sample the run, as the verification of the compact tension test does.
using StepObserver = std::function<void(const ExplicitDynamics&)>;

/// A study's own stop rule on the break log, for a region no [[stop]] box can describe (the
/// compact tension specimen turned by 37 degrees: its bottom edge is not axis-aligned). After
/// every step each new break log entry's reference midpoint (x, y) is tested, after the deck's
/// rules; when `hit` holds for one, the run ends after the step with stopped_by = `name`
/// (stop_rule stays -1: it is not a rule of the deck).
struct BreakStop {
  std::string name;
  std::function<bool(double x, double y)> hit;  // empty: no such rule
};

/// Where a run writes and how it treats what is there (run/output_dir.hpp).
struct RunOutput {
  RunOutput() = default;
  RunOutput(std::string d) : dir(std::move(d)) {}  // NOLINT: a folder name is a RunOutput
  RunOutput(const char* d) : dir(d) {}             // NOLINT
  RunOutput(std::string d, OutputMode m) : dir(std::move(d)), mode(m) {}
  std::string dir;  // empty: no files (a study's run)
  OutputMode mode = OutputMode::fresh;
};

struct DynamicRunResult {
  // "completed" (end_time or a stop rule), "failed" (a guard or an error stopped it) or
  // "interrupted" (SIGINT/SIGTERM: a checkpoint was written); reason says why in words.
  std::string status = "completed", reason;
  int signal = 0;          // interrupted: the signal received
  long resumed_from = -1;  // the checkpoint's step when the run continued one (-1: none)
  long steps = 0;
  double dt = 0, dt_limit = 0, end_time = 0;
  std::string stopped_by = "end_time";  // or the name of the [[stop]] rule that ended the run
  int stop_rule = -1;                   // its index in deck.stops (-1: end_time)
  EnergyLedger energy;
  LedgerCheck ledger_check;  // the ledger's invariants at every output step
  std::vector<ProbeValue> probes;
  std::vector<BreakEvent> breaks;  // with [fracture]: the break log, as breaks.csv holds it
  long frames = 0;
  double seconds = 0;
};

/// Runs the problem's dynamic analysis. With out.mode resume, continues the run in out.dir
/// from its checkpoint (refused, InputError, if the checkpoint is missing, corrupt or of
/// another deck); the continuation's files and results are those of the uninterrupted run.
DynamicRunResult run_dynamic(Problem& problem, const RunOutput& out, const ProgressFn& progress,
                             const StepObserver& observer = {}, const BreakStop& break_stop = {});

}  // namespace lsma

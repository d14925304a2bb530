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
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "lsma/dynamics/explicit_dynamics.hpp"
#include "lsma/dynamics/ledger_check.hpp"
#include "lsma/fracture/break_event.hpp"
#include "lsma/run/output_dir.hpp"
#include "lsma/run/probes.hpp"
#include "lsma/run/problem.hpp"

namespace lsma {

class Fracture;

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
  // The thread count chosen as the run went (run/thread_tuner.hpp): whether it was, and the
  // wall-clock seconds of the steps on one thread and on all (0 and 0 when it was not).
  int threads = 0;  // N, the OpenMP threads the run started with
  bool thread_tuning = false;
  double seconds_one_thread = 0, seconds_all_threads = 0;
};

/// A dynamic analysis that advances by as many steps as it is asked, for a caller that looks
/// at the state between (the Python module's Simulation.step). The constructor sets the run
/// up (the integrator, the fracture, the folder; a continuation's checkpoint restored);
/// advance() steps it, writing the folder's files as run_dynamic does, and ends the run at
/// end_time, a stop rule or an interrupt, writing the final files. Advancing in pieces gives
/// the files and results of one run_dynamic call, bit for bit.
class DynamicRun {
 public:
  /// Throws InputError for what run_dynamic refuses; nothing is written then.
  DynamicRun(Problem& problem, const RunOutput& out, const StepObserver& observer = {},
             const BreakStop& break_stop = {});
  ~DynamicRun();
  DynamicRun(const DynamicRun&) = delete;
  DynamicRun& operator=(const DynamicRun&) = delete;

  /// Runs up to `steps` more steps, fewer when the run ends first; returns ended(). An error
  /// (a guard's RunFailure, a failed write) ends the run as "failed" and is rethrown.
  bool advance(long steps, const ProgressFn& progress = {});
  bool ended() const;
  /// The result: complete once ended(); before, the status "running" with the counts so far.
  const DynamicRunResult& result() const;
  /// What summary.json says of the run now: at its end the summary a run with files writes,
  /// also for a run without them (only the "frames" count and the timings tell them apart).
  nlohmann::json summary() const;

  long step() const;         // steps taken (a continuation: counted from the start)
  long total_steps() const;  // the step at end_time
  /// The rows of timeseries.csv are written every this many steps (and at the end).
  long output_interval() const;
  const ExplicitDynamics& integrator() const;
  const Fracture* fracture() const;  // nullptr without [fracture]
  /// The energy ledger and the probes now.
  EnergyLedger energy() const;
  std::vector<ProbeValue> probes() const;
  /// With record_series: every row of timeseries.csv, also without files: the header's
  /// columns (time_series_columns) then the probes, one row after another.
  void record_series(bool on);
  const std::vector<double>& series() const;
  std::vector<std::string> series_columns() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The pieces of the run's files that a distributed run (parallel/distributed_run.hpp) writes
// alike: timeseries.csv's header and rows, a PVD index, a frame's file name, summary.json.
std::string time_series_header(const std::vector<ProbeSpec>& probes);
std::string time_series_row(long step, const EnergyLedger& e,
                            const std::vector<ProbeValue>& probes);
std::string pvd_index(const std::vector<std::pair<double, std::string>>& frames);
std::string frame_name(const char* kind, long step);
/// summary.json of a dynamic run (at its end, or while it runs: status "running"), with the
/// number of MPI ranks that ran it under "ranks".
nlohmann::json run_summary(const Problem& p, const DynamicRunResult& r, const ExplicitDynamics& sim,
                           const Fracture* fracture, const RigidWalls& walls, int ranks = 1);

/// Runs the problem's dynamic analysis. With out.mode resume, continues the run in out.dir
/// from its checkpoint (refused, InputError, if the checkpoint is missing, corrupt or of
/// another deck); the continuation's files and results are those of the uninterrupted run.
DynamicRunResult run_dynamic(Problem& problem, const RunOutput& out, const ProgressFn& progress,
                             const StepObserver& observer = {}, const BreakStop& break_stop = {});

}  // namespace lsma

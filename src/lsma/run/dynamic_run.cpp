#include "lsma/run/dynamic_run.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>

#include "lsma/core/error.hpp"
#include "lsma/dynamics/ledger_check.hpp"
#include "lsma/fracture/break_log.hpp"
#include "lsma/fracture/fracture.hpp"
#include "lsma/io/atomic_file.hpp"
#include "lsma/mapping/element_blocks.hpp"
#include "lsma/output/vtu_writer.hpp"
#include "lsma/run/checkpoint.hpp"
#include "lsma/run/interrupt.hpp"
#include "lsma/run/run_guard.hpp"
#include "lsma/run/streamed_file.hpp"
#include "lsma/run/thread_tuner.hpp"
#include "lsma/run/vtu_frame.hpp"

namespace lsma {

namespace {

namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// What the run loop carries from step to step besides the integrator and the fracture: the
// stop rules' memory, the frames written, how far the break log has been streamed.
struct LoopState {
  long step = 0;
  long logged = 0;          // break log entries the stop rules have seen
  long broken = 0;          // springs broken by their strain
  long breaks_written = 0;  // break log entries in breaks.csv
  double balance_ratio = 0;
  std::vector<double> peak;       // probe rules: max |value| over the rows
  std::vector<long> rows_below;   // probe rules: consecutive rows below
  std::vector<long> frame_steps;  // the frames written
  std::vector<double> frame_times;
};

}  // namespace

std::string time_series_header(const std::vector<ProbeSpec>& probes) {
  std::string h =
      "time,step,kinetic_translational,kinetic_rotational,elastic,external_work,"
      "damping_dissipation,fracture_dissipation,softening_dissipation,contact_energy,"
      "friction_dissipation,wall_kinetic,wall_spring,wall_work,energy_balance";
  for (const auto& p : probes) h += ',' + p.name;
  return h + '\n';
}

std::string time_series_row(long step, const EnergyLedger& e,
                            const std::vector<ProbeValue>& probes) {
  char buf[512];
  std::snprintf(
      buf, sizeof buf, "%.9e,%ld,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.3e",
      e.time, step, e.kinetic_translational, e.kinetic_rotational, e.elastic, e.external_work,
      e.damping_dissipation, e.fracture_dissipation, e.softening_dissipation, e.contact_energy,
      e.friction_dissipation, e.wall_kinetic, e.wall_spring, e.wall_work, e.balance());
  std::string row = buf;
  for (const auto& p : probes) {
    std::snprintf(buf, sizeof buf, ",%.9e", p.value);
    row += buf;
  }
  return row + '\n';
}

std::string pvd_index(const std::vector<std::pair<double, std::string>>& frames) {
  std::string s =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, file] : frames) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9e", t);
    s += "<DataSet timestep=\"" + std::string(buf) + "\" part=\"0\" file=\"" + file + "\"/>\n";
  }
  return s + "</Collection>\n</VTKFile>\n";
}

std::string frame_name(const char* kind, long step) {
  char name[64];
  std::snprintf(name, sizeof name, "frames/%s_%07ld.vtu", kind, step);
  return name;
}

nlohmann::json run_summary(const Problem& p, const DynamicRunResult& r, const ExplicitDynamics& sim,
                           const Fracture* fracture, const RigidWalls& walls, int ranks) {
  const auto& stops = p.deck.stops;
  nlohmann::json j = summary_header(p);
  j["status"] = r.status;
  j["reason"] = r.reason;
  j["ranks"] = ranks;  // MPI ranks (parallel/distributed_run.hpp); 1: one process
  j["resumed_from_step"] = r.resumed_from >= 0 ? nlohmann::json(r.resumed_from) : nlohmann::json();
  j["dynamics"] = {{"integrator", "Beeman"},
                   {"dt", r.dt},
                   {"dt_limit", r.dt_limit},
                   {"steps", r.steps},
                   {"end_time", sim.time()},
                   {"frames", r.frames},
                   {"steps_per_second", r.steps / std::max(1e-9, p.times.solve)}};
  j["dynamics"]["stopped_by"] = r.stopped_by;  // "end_time" or a [[stop]] rule
  j["dynamics"]["stop_rule"] =
      r.stop_rule >= 0 ? stop_json(stops[r.stop_rule]) : nlohmann::json();  // its criterion
  const EnergyLedger& e = r.energy;
  j["energy"] = {{"kinetic_translational", e.kinetic_translational},
                 {"kinetic_rotational", e.kinetic_rotational},
                 {"elastic", e.elastic},
                 {"external_work", e.external_work},
                 {"damping_dissipation", e.damping_dissipation},
                 {"fracture_dissipation", e.fracture_dissipation},
                 {"softening_dissipation", e.softening_dissipation},
                 {"contact_energy", e.contact_energy},
                 {"friction_dissipation", e.friction_dissipation},
                 {"wall_kinetic", e.wall_kinetic},
                 {"wall_spring", e.wall_spring},
                 {"wall_work", e.wall_work},
                 {"initial_total", e.initial_total},
                 {"balance", e.balance()}};
  const LedgerCheck& lc = r.ledger_check;
  j["energy"]["checks"] = {{"ok", lc.ok()},
                           {"output_steps", lc.rows()},
                           {"scale", lc.scale()},
                           {"invariants", nlohmann::json::array()}};
  for (const LedgerInvariant& inv : lc.invariants())
    j["energy"]["checks"]["invariants"].push_back(
        {{"name", inv.name},
         {"rule", inv.rule},
         {"limit", inv.limit},
         {"holds", inv.violations == 0},
         {"worst", inv.worst},
         {"worst_time", inv.worst_time},
         {"violations", inv.violations},
         {"first_violation_time",
          inv.violations > 0 ? nlohmann::json(inv.first_violation_time) : nlohmann::json()}});
  if (fracture) {
    int by_strain = 0, released = 0;
    for (const auto& ev : fracture->log())
      (ev.mode == BreakMode::released ? released : by_strain) += 1;
    j["fracture"] = {{"broken", by_strain},
                     {"released", released},
                     {"log", "breaks.csv"},
                     {"breakable_springs", fracture->pass().breakable().size()}};
    if (const TriangleSoftening* soft = fracture->softening()) {
      // The softening triangles' state at the end: how many took damage, and the largest
      // dynamic increase of the strength frozen at an onset (1 without a rate law).
      long damaged = 0;
      double largest = 1.0;
      for (int e = 0; e < p.mesh.n_tris(); ++e) {
        damaged += soft->damage(e) > 0 ? 1 : 0;
        largest = std::max(largest, soft->strength_factor(e));
      }
      j["fracture"]["softening"] = {{"damaged_triangles", damaged},
                                    {"largest_strength_factor", largest},
                                    {"capped_strength_factors", soft->capped()}};
    }
  }
  if (!walls.empty()) {
    j["walls"] = nlohmann::json::array();
    for (int w = 0; w < walls.size(); ++w)
      j["walls"].push_back({{"name", walls.wall(w).name},
                            {"stiffness", walls.wall(w).stiffness},
                            {"candidate_points", walls.wall(w).nodes.size()},
                            {"points_in_contact", walls.in_contact(w)},
                            {"reaction", walls.force_on_body(w)},
                            {"displacement", walls.displacement(w)},
                            {"velocity", walls.velocity(w)}});
  }
  // N, not the count of the step the summary is written after (run/thread_tuner.hpp).
  if (r.threads > 0) j["threads"] = r.threads;
  j["thread_tuning"] = r.thread_tuning;
  j["timings_seconds"] = {{"mesh", p.times.mesh},
                          {"mapping", p.times.mapping},
                          {"steps", p.times.solve},
                          {"total_run", r.seconds}};
  if (r.thread_tuning) {
    j["timings_seconds"]["steps_on_one_thread"] = r.seconds_one_thread;
    j["timings_seconds"]["steps_on_all_threads"] = r.seconds_all_threads;
  }
  j["probes"] = nlohmann::json::object();
  for (const auto& pr : r.probes) j["probes"][pr.name] = pr.value;
  return j;
}

struct DynamicRun::Impl {
  Impl(Problem& problem, const RunOutput& output, const StepObserver& step_observer,
       const BreakStop& study_break_stop);

  // The steps of the run, each documented where it is defined.
  void start();
  bool step_rules(long k);
  void probe_rules(const std::vector<ProbeValue>& values);
  void output_row(long step);
  void flush_files();
  nlohmann::json summary_json(bool refresh);
  void note_threads() {
    r.threads = tuner.max_threads();
    r.thread_tuning = tuner.active();
    r.seconds_one_thread = tuner.seconds_one();
    r.seconds_all_threads = tuner.seconds_max();
  }
  void write_summary();
  void write_checkpoint();
  void write_state(const std::string& triangles, const std::string& springs);
  void write_indexes();
  void write_frame(long step);
  std::vector<ProbeValue> probes_now() const;
  void finish();

  Problem& p;
  const AnalysisSpec& an;
  const OutputSpec& out;
  const std::vector<StopSpec>& stops;
  const RunOutput output;
  const StepObserver observer;
  const BreakStop break_stop;
  const std::chrono::steady_clock::time_point t_start;
  const bool files, resume, series;
  const fs::path dir;

  std::optional<Fracture> fracture;
  RigidWalls walls;
  std::optional<ExplicitDynamics> made;
  ExplicitDynamics* sim = nullptr;
  DynamicRunResult r;
  long total = 0;
  LoopState ls;
  RunGuard guard;
  std::optional<StreamedFile> csv, breaks_csv;
  FrameTriangles frame_tris;
  bool read_forces = false;
  mutable std::array<std::vector<double>, 3> reactions;
  std::vector<char> holds;
  bool probe_stops = false;
  bool study_stop = false;  // break_stop hit
  bool keep_series = false;
  std::vector<double> series_rows;

  ThreadTuner tuner{omp_get_max_threads(), tuner_clock()};  // the thread count, step by step

  bool started = false, ended = false;
  long first = 0;
  std::chrono::steady_clock::time_point t_report, t_loop;
};

DynamicRun::Impl::Impl(Problem& problem, const RunOutput& run_output,
                       const StepObserver& step_observer, const BreakStop& study_break_stop)
    : p(problem),
      an(problem.deck.analysis),
      out(problem.deck.output),
      stops(problem.deck.stops),
      output(run_output),
      observer(step_observer),
      break_stop(study_break_stop),
      t_start(std::chrono::steady_clock::now()),
      files(!run_output.dir.empty()),
      resume(files && run_output.mode == OutputMode::resume),
      series(files && out.vtu && out.vtu_interval > 0),
      dir(run_output.dir),
      walls(problem.walls),
      guard(problem.lattice) {
  if (files) check_output_dir(output.dir, output.mode);  // before the work of the setup
  // A continuation reads its checkpoint before anything is built: a missing or corrupt one
  // is refused at once.
  std::optional<StateReader> checkpoint;
  if (resume) checkpoint.emplace(read_checkpoint(output.dir));

  DynamicsOptions options;
  options.dt = an.dynamic.dt;
  options.mass_damping = an.dynamic.mass_damping;
  // Fracture: the break pass, and spring forces measured in node frames turned by phi, which
  // stay free of spurious forces under rotations after springs break (docs/fracture.md).
  if (p.deck.fracture) {
    add_element_blocks(p.mesh, p.fe, p.lattice);
    fracture.emplace(p.lattice, p.mesh, fracture_options(p));
    options.fracture = &*fracture;
    options.forces = SpringForceModel::node_frame;
    options.frame = NodeFrame::chords;
  }
  // The integrator refuses a dt above the stable limit and nodes without mass: both are
  // deck errors, reported at the deck's [analysis] (or its dt).
  if (!walls.empty()) options.walls = &walls;
  try {
    options.dt_safety = an.dynamic.dt_safety;  // the integrator forms dt from its own bound
    made.emplace(p.lattice, p.timed_loads, p.motions, options);
  } catch (const InputError& e) {
    throw InputError(an.pos, std::string(an.dynamic.dt > 0          ? "key 'analysis.dt': "
                                         : an.dynamic.dt_safety > 0 ? "key 'analysis.dt_safety': "
                                                                    : "analysis: ") +
                                 e.what());
  }
  sim = &*made;

  r.dt = sim->dt();
  r.dt_limit = sim->bound().dt_limit;
  r.status = "running";
  // The step count, refused beyond max_steps (also where dt came from the stable limit).
  total = dynamic_step_count(an, r.dt);

  // The run loop's state, and for a continuation everything restored from the checkpoint
  // (the integrator and the fracture were built as the first run built them, from the intact
  // lattice at rest: their constant parts are the same, their state is overwritten).
  // Non-finite or runaway values end the run (run/run_guard.hpp).
  ls.peak.assign(stops.size(), 0.0);
  ls.rows_below.assign(stops.size(), 0);
  if (checkpoint) {
    const StateReader& in = *checkpoint;
    restore_lattice(in, p.deck, p.lattice);
    sim->restore_state(in);
    if (fracture) fracture->restore_state(in);
    if (!walls.empty()) walls.restore_state(in);
    r.ledger_check.restore_state(in);
    const RunRecords run = restore_run_records(in, stops.size());
    guard.restore_max_work(run.guard_max_work);
    ls.step = run.step;
    ls.logged = run.logged;
    ls.broken = run.broken;
    ls.breaks_written = run.breaks_written;
    ls.balance_ratio = run.balance_ratio;
    ls.peak = run.peak;
    ls.rows_below = run.rows_below;
    ls.frame_steps = run.frame_steps;
    ls.frame_times = run.frame_times;
    if (ls.step != sim->step_count())
      throw InputError(in.source() + ": the checkpoint's run step and integrator step differ");
    r.resumed_from = ls.step;
    if (total < ls.step)
      throw InputError(an.pos, "key 'analysis.end_time': " + std::to_string(an.dynamic.end_time) +
                                   " s is before the checkpoint's time " +
                                   std::to_string(sim->time()) + " s (step " +
                                   std::to_string(ls.step) + "): nothing to continue");
    // The folder back to the checkpoint: the files cut back to what they held then, the
    // frames written after it removed.
    rewind_output_dir(output.dir, ls.step);
    csv.emplace((dir / "timeseries.csv").string(), static_cast<std::uint64_t>(run.timeseries_bytes),
                static_cast<std::uint32_t>(run.timeseries_crc));
    if (fracture)
      breaks_csv.emplace((dir / "breaks.csv").string(),
                         static_cast<std::uint64_t>(run.breaks_bytes),
                         static_cast<std::uint32_t>(run.breaks_crc));
  } else if (files) {
    prepare_output_dir(output.dir, output.mode);
    csv.emplace((dir / "timeseries.csv").string());
    csv->add(time_series_header(p.deck.probes));
    if (fracture) {
      breaks_csv.emplace((dir / "breaks.csv").string());
      breaks_csv->add(break_log_csv({}));
    }
  }
  if (series) fs::create_directories(dir / "frames");

  // A state's two VTU files (output/vtu_writer.hpp): the triangles with their fields and the
  // nodes' velocities, strains measured in the triangles' co-rotated frames where the forces
  // are objective (fracture: node frames); and the springs.
  if (files && out.vtu) frame_tris = frame_triangles(p);
  // Force probes read the integrator's forces: f_int and the driven DOFs' reactions.
  read_forces = probes_read_forces(p.deck);
  holds.assign(stops.size(), 0);
  probe_stops = std::any_of(stops.begin(), stops.end(), [](const StopSpec& s) {
    return s.criterion == StopCriterion::probe_peak;
  });
}

void DynamicRun::Impl::write_state(const std::string& triangles, const std::string& springs) {
  const auto& nd = p.lattice.nodes;
  const LatticeFrame f{.lattice = &p.lattice,
                       .triangles = &frame_tris,
                       .u = nd.u.data(),
                       .v = nd.v.data(),
                       .phi = nd.phi.data(),
                       .vu = sim->velocity(0).data(),
                       .vv = sim->velocity(1).data(),
                       .vphi = sim->velocity(2).data(),
                       .corotated = fracture.has_value(),
                       .triangle_weight = fracture ? &fracture->triangle_weights() : nullptr};
  write_file_atomically((dir / triangles).string(),
                        lattice_vtu(f, out.vtu_format, out.vtu_precision));
  write_file_atomically((dir / springs).string(),
                        springs_vtu(p.lattice, nd.u.data(), nd.v.data(), nd.phi.data(),
                                    out.vtu_format, out.vtu_precision));
}

void DynamicRun::Impl::write_indexes() {
  std::vector<std::pair<double, std::string>> lattice_frames, spring_frames;
  for (std::size_t f = 0; f < ls.frame_steps.size(); ++f) {
    lattice_frames.emplace_back(ls.frame_times[f],
                                frame_in_dir(dir, frame_name("lattice", ls.frame_steps[f])));
    spring_frames.emplace_back(ls.frame_times[f],
                               frame_in_dir(dir, frame_name("springs", ls.frame_steps[f])));
  }
  write_file_atomically((dir / "lattice.pvd").string(), pvd_index(lattice_frames));
  write_file_atomically((dir / "springs.pvd").string(), pvd_index(spring_frames));
}

void DynamicRun::Impl::write_frame(long step) {
  write_state(frame_name("lattice", step), frame_name("springs", step));
  ls.frame_steps.push_back(step);
  ls.frame_times.push_back(sim->time());
  write_indexes();
}

std::vector<ProbeValue> DynamicRun::Impl::probes_now() const {
  if (!read_forces) return evaluate_probes(p);
  sim->reactions(reactions);
  const ProbeForces f{
      {sim->internal_force(0).data(), sim->internal_force(1).data(), sim->internal_force(2).data()},
      {reactions[0].data(), reactions[1].data(), reactions[2].data()},
      sim->walls()};
  return evaluate_probes(p, &f);
}

// [[stop]] (docs/deck.md): after every step each rule is checked, in deck order; a probe
// rule reads its probe at the rows of timeseries.csv (every csv_interval steps, the row of
// step 0 included). The first rule that holds ends the run after the step.
// The rules that hold after step k, except the probe rules; true if any does.
bool DynamicRun::Impl::step_rules(long k) {
  std::fill(holds.begin(), holds.end(), 0);
  if (fracture)
    for (const auto& log = fracture->log(); ls.logged < static_cast<long>(log.size());
         ++ls.logged) {
      const BreakEvent& ev = log[ls.logged];
      if (ev.mode != BreakMode::released) ++ls.broken;
      for (std::size_t s = 0; s < stops.size(); ++s) {
        const auto& b = p.stop_boxes[s];
        if (stops[s].criterion == StopCriterion::break_in && ev.x >= b[0] && ev.x <= b[2] &&
            ev.y >= b[1] && ev.y <= b[3])
          holds[s] = 1;
      }
      if (break_stop.hit && break_stop.hit(ev.x, ev.y)) study_stop = true;
    }
  bool any = false;
  for (std::size_t s = 0; s < stops.size(); ++s) {
    if (stops[s].criterion == StopCriterion::broken_at_least)
      holds[s] = ls.broken >= stops[s].broken_at_least;
    // The step at_time falls in, counted as end_time's: ceil(at_time / dt).
    if (stops[s].criterion == StopCriterion::at_time)
      holds[s] = k >= static_cast<long>(std::ceil(stops[s].at_time / r.dt - 1e-9));
    any = any || holds[s];
  }
  return any || study_stop;
}

// The probe rules at a row.
void DynamicRun::Impl::probe_rules(const std::vector<ProbeValue>& values) {
  for (std::size_t s = 0; s < stops.size(); ++s) {
    if (stops[s].criterion != StopCriterion::probe_peak) continue;
    const double x = std::abs(values[stops[s].probe_index].value);
    ls.peak[s] = std::max(ls.peak[s], x);
    ls.rows_below[s] = x < stops[s].below_fraction_of_peak * ls.peak[s] ? ls.rows_below[s] + 1 : 0;
    holds[s] = ls.rows_below[s] >= stops[s].rows_below;
  }
}

// The streamed files, up to date: the rows gathered and the break log's new entries.
void DynamicRun::Impl::flush_files() {
  if (breaks_csv) {
    const auto& log = fracture->log();
    const std::vector<BreakEvent> fresh(log.begin() + ls.breaks_written, log.end());
    if (!fresh.empty()) {
      const std::string text = break_log_csv(fresh);
      breaks_csv->add(std::string_view(text).substr(text.find('\n') + 1));  // no header
    }
    ls.breaks_written = static_cast<long>(log.size());
    breaks_csv->flush();
  }
  if (csv) csv->flush();
}

// The summary, its counts, energies and probes brought up to date first when `refresh`
// (always for summary.json; the figures of an ended run are final).
nlohmann::json DynamicRun::Impl::summary_json(bool refresh) {
  if (refresh) {
    r.steps = sim->step_count();
    r.end_time = sim->time();
    r.energy = sim->energy();
    r.probes = probes_now();
    r.frames = static_cast<long>(ls.frame_steps.size());
    r.seconds = seconds_since(t_start);
    note_threads();
  }
  return run_summary(p, r, *sim, fracture ? &*fracture : nullptr, walls);
}

void DynamicRun::Impl::write_summary() {
  write_file_atomically((dir / "summary.json").string(), summary_json(true).dump(2) + "\n");
}

// The checkpoint after step ls.step (run/checkpoint.hpp): the files flushed first, so that
// the sizes it records are theirs.
void DynamicRun::Impl::write_checkpoint() {
  flush_files();
  StateWriter w;
  save_run_identity(w, p.deck, p.lattice);
  sim->save_state(w);
  if (fracture) fracture->save_state(w);
  if (!walls.empty()) walls.save_state(w);
  r.ledger_check.save_state(w);
  save_run_records(w, {.step = ls.step,
                       .logged = ls.logged,
                       .broken = ls.broken,
                       .breaks_written = ls.breaks_written,
                       .balance_ratio = ls.balance_ratio,
                       .guard_max_work = guard.max_work(),
                       .peak = ls.peak,
                       .rows_below = ls.rows_below,
                       .frame_steps = ls.frame_steps,
                       .frame_times = ls.frame_times,
                       .timeseries_bytes = static_cast<long>(csv->bytes()),
                       .timeseries_crc = static_cast<long>(csv->crc()),
                       .breaks_bytes = breaks_csv ? static_cast<long>(breaks_csv->bytes()) : 0L,
                       .breaks_crc = breaks_csv ? static_cast<long>(breaks_csv->crc()) : 0L});
  write_file_atomically((dir / checkpoint_file_name).string(), w.bytes());
}

// The ledger's invariants at every output step (the rows of timeseries.csv), also for a
// study's run that writes no files.
// A guard's trip stops the run before the step's frame is written: the frames kept are the
// last good ones, and timeseries.csv ends at the last good row.
void DynamicRun::Impl::output_row(long step) {
  const auto& nd = p.lattice.nodes;
  const EnergyLedger e = sim->energy();
  if (auto trip = guard.check(step, e, nd.u.data(), nd.v.data(),
                              p.lattice.has_rotation() ? nd.phi.data() : nullptr,
                              sim->velocity(0).data(), sim->velocity(1).data(),
                              p.lattice.has_rotation() ? sim->velocity(2).data() : nullptr))
    throw RunFailure(trip->message());
  r.ledger_check.observe(e);
  if (r.ledger_check.scale() > 0) ls.balance_ratio = std::abs(e.balance()) / r.ledger_check.scale();
  if (!csv && !probe_stops && !keep_series) return;
  const std::vector<ProbeValue> values = probes_now();
  if (csv) {
    csv->add(time_series_row(step, e, values));
    flush_files();
  }
  if (keep_series) {
    for (double x :
         {e.time, static_cast<double>(step), e.kinetic_translational, e.kinetic_rotational,
          e.elastic, e.external_work, e.damping_dissipation, e.fracture_dissipation,
          e.softening_dissipation, e.contact_energy, e.friction_dissipation, e.wall_kinetic,
          e.wall_spring, e.wall_work, e.balance()})
      series_rows.push_back(x);
    for (const ProbeValue& v : values) series_rows.push_back(v.value);
  }
  probe_rules(values);
}

// The first row and frame (not for a continuation: its folder has them), and summary.json
// "running".
void DynamicRun::Impl::start() {
  started = true;
  t_report = t_loop = std::chrono::steady_clock::now();
  first = ls.step;
  if (!resume) {
    output_row(0);
    if (series) write_frame(0);
  }
  if (files) write_summary();
}

// The run has ended: an interrupted one leaves a checkpoint, a completed one its final
// files.
void DynamicRun::Impl::finish() {
  ended = true;
  p.times.solve = seconds_since(t_loop);
  note_threads();
  const long k = ls.step;
  if (r.status == "interrupted") {
    if (files) {
      write_checkpoint();
      write_summary();
    }
    r.steps = k;
    r.end_time = sim->time();
    r.energy = sim->energy();
    r.probes = probes_now();
    if (fracture) r.breaks = fracture->log();
    return;
  }
  r.status = "completed";
  r.reason = r.stopped_by == "end_time" ? "reached end_time" : "stop rule " + r.stopped_by;
  r.steps = k;
  r.end_time = sim->time();
  r.energy = sim->energy();
  r.probes = probes_now();
  r.frames = static_cast<long>(ls.frame_steps.size());
  if (fracture) r.breaks = fracture->log();
  r.seconds = seconds_since(t_start);
  if (!files) return;  // a study's run: the caller reads the result
  if (out.vtu && !series) write_state("lattice.vtu", "springs.vtu");
  flush_files();
  write_summary();
}

DynamicRun::DynamicRun(Problem& problem, const RunOutput& out, const StepObserver& observer,
                       const BreakStop& break_stop)
    : impl_(std::make_unique<Impl>(problem, out, observer, break_stop)) {}

DynamicRun::~DynamicRun() = default;

bool DynamicRun::advance(long steps, const ProgressFn& progress) {
  Impl& m = *impl_;
  if (m.ended) return true;
  DynamicRunResult& r = m.r;
  try {
    if (!m.started) m.start();
    long& k = m.ls.step;
    const long until = steps >= m.total - k ? m.total : k + std::max(0L, steps);
    if (k >= m.total) {  // nothing to step: a run that ends where it starts
      m.finish();
      return true;
    }
    for (bool last = false; !last && k < until;) {
      m.tuner.before_step();
      m.sim->step();
      m.tuner.after_step();
      ++k;
      if (m.observer) m.observer(*m.sim);
      const bool stop_now = m.step_rules(k);
      if (k % m.out.csv_interval == 0 || stop_now || k == m.total) m.output_row(k);
      const auto rule = std::find(m.holds.begin(), m.holds.end(), 1);
      if (rule != m.holds.end()) {
        r.stop_rule = static_cast<int>(rule - m.holds.begin());
        r.stopped_by = m.stops[r.stop_rule].name;
      } else if (m.study_stop) {
        r.stopped_by = m.break_stop.name;
      }
      last = r.stop_rule >= 0 || m.study_stop || k == m.total;
      if (m.series && (k % m.out.vtu_interval == 0 || last)) m.write_frame(k);
      // SIGINT / SIGTERM (run/interrupt.hpp): the run ends here, resumable.
      if (!last && interrupt_signal() != 0) {
        r.signal = interrupt_signal();
        r.status = "interrupted";
        r.reason = std::string(r.signal == SIGINT ? "SIGINT" : "SIGTERM") + " received; stopped " +
                   "after step " + std::to_string(k) + " with a checkpoint (lsma run --resume)";
        r.stopped_by = "interrupt";
        last = true;
      } else if (m.files && m.out.checkpoint_interval > 0 && k % m.out.checkpoint_interval == 0 &&
                 !last) {
        m.write_checkpoint();
        m.write_summary();  // still "running": it names the checkpoint's step
      }
      if (progress && (seconds_since(m.t_report) > 0.5 || last)) {
        m.t_report = std::chrono::steady_clock::now();
        const double rate = (k - m.first) / std::max(1e-9, seconds_since(m.t_loop));
        progress({k, m.total, rate, (m.total - k) / std::max(rate, 1e-9),
                  m.fracture ? m.ls.broken : -1, m.ls.balance_ratio, last});
      }
      if (last) m.finish();
    }
  } catch (const std::exception& e) {
    m.tuner.pause();
    // The folder says what happened: the files up to the last step, summary.json "failed".
    m.ended = true;
    r.status = "failed";
    r.reason = e.what();
    if (m.files) {
      try {
        m.flush_files();
        m.write_summary();
      } catch (...) {  // the first error is the one to report
      }
    }
    throw;
  }
  m.tuner.pause();
  return m.ended;
}

bool DynamicRun::ended() const { return impl_->ended; }
const DynamicRunResult& DynamicRun::result() const { return impl_->r; }
nlohmann::json DynamicRun::summary() const { return impl_->summary_json(!impl_->ended); }
long DynamicRun::step() const { return impl_->ls.step; }
long DynamicRun::total_steps() const { return impl_->total; }
long DynamicRun::output_interval() const { return impl_->out.csv_interval; }
const ExplicitDynamics& DynamicRun::integrator() const { return *impl_->sim; }
const Fracture* DynamicRun::fracture() const {
  return impl_->fracture ? &*impl_->fracture : nullptr;
}
EnergyLedger DynamicRun::energy() const { return impl_->sim->energy(); }
std::vector<ProbeValue> DynamicRun::probes() const { return impl_->probes_now(); }
void DynamicRun::record_series(bool on) { impl_->keep_series = on; }
const std::vector<double>& DynamicRun::series() const { return impl_->series_rows; }
std::vector<std::string> DynamicRun::series_columns() const {
  std::vector<std::string> names;
  std::string header = time_series_header(impl_->p.deck.probes);
  header.pop_back();  // the newline
  for (std::size_t a = 0, b; a <= header.size(); a = b + 1) {
    b = std::min(header.find(',', a), header.size());
    names.push_back(header.substr(a, b - a));
  }
  return names;
}

DynamicRunResult run_dynamic(Problem& p, const RunOutput& output, const ProgressFn& progress,
                             const StepObserver& observer, const BreakStop& break_stop) {
  DynamicRun run(p, output, observer, break_stop);
  run.advance(std::numeric_limits<long>::max(), progress);
  return run.result();
}

}  // namespace lsma

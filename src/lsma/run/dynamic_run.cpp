#include "lsma/run/dynamic_run.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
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
#include "lsma/run/vtu_frame.hpp"

namespace lsma {

namespace {

namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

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

// The frames a continuation does not keep: those written after the checkpoint's step.
void remove_frames_after(const std::string& dir, long step) {
  std::error_code ec;
  const fs::path frames = fs::path(dir) / "frames";
  if (!fs::is_directory(frames, ec)) return;
  for (const auto& entry : fs::directory_iterator(frames, ec)) {
    const std::string name = entry.path().filename().string();
    long k = -1;
    if (std::sscanf(name.c_str(), "lattice_%ld.vtu", &k) == 1 ||
        std::sscanf(name.c_str(), "springs_%ld.vtu", &k) == 1)
      if (k > step) fs::remove(entry.path(), ec);
  }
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

// The summary of a run: at its end, and while it runs (status "running").
nlohmann::json run_summary(const Problem& p, const DynamicRunResult& r, const ExplicitDynamics& sim,
                           const Fracture* fracture, const RigidWalls& walls) {
  const auto& stops = p.deck.stops;
  nlohmann::json j = summary_header(p);
  j["status"] = r.status;
  j["reason"] = r.reason;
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
  j["timings_seconds"] = {{"mesh", p.times.mesh},
                          {"mapping", p.times.mapping},
                          {"steps", p.times.solve},
                          {"total_run", r.seconds}};
  j["probes"] = nlohmann::json::object();
  for (const auto& pr : r.probes) j["probes"][pr.name] = pr.value;
  return j;
}

DynamicRunResult run_dynamic(Problem& p, const RunOutput& output, const ProgressFn& progress,
                             const StepObserver& observer, const BreakStop& break_stop) {
  const auto t_start = std::chrono::steady_clock::now();
  const AnalysisSpec& an = p.deck.analysis;
  const std::string& out_dir = output.dir;
  const bool files = !out_dir.empty();
  const bool resume = files && output.mode == OutputMode::resume;
  if (files) check_output_dir(out_dir, output.mode);  // before the work of the setup
  // A continuation reads its checkpoint before anything is built: a missing or corrupt one
  // is refused at once.
  std::optional<StateReader> checkpoint;
  if (resume) checkpoint.emplace(read_checkpoint(out_dir));

  DynamicsOptions options;
  options.dt = an.dynamic.dt;
  options.mass_damping = an.dynamic.mass_damping;
  // Fracture: the break pass, and spring forces measured in node frames turned by phi, which
  // stay free of spurious forces under rotations after springs break (docs/fracture.md).
  std::optional<Fracture> fracture;
  if (p.deck.fracture) {
    add_element_blocks(p.mesh, p.fe, p.lattice);
    fracture.emplace(p.lattice, p.mesh, fracture_options(p));
    options.fracture = &*fracture;
    options.forces = SpringForceModel::node_frame;
    options.frame = NodeFrame::chords;
  }
  // The integrator refuses a dt above the stable limit and nodes without mass: both are
  // deck errors, reported at the deck's [analysis] (or its dt).
  RigidWalls walls(p.walls);
  if (!walls.empty()) options.walls = &walls;
  std::optional<ExplicitDynamics> made;
  try {
    options.dt_safety = an.dynamic.dt_safety;  // the integrator forms dt from its own bound
    made.emplace(p.lattice, p.timed_loads, p.motions, options);
  } catch (const InputError& e) {
    throw InputError(an.pos, std::string(an.dynamic.dt > 0          ? "key 'analysis.dt': "
                                         : an.dynamic.dt_safety > 0 ? "key 'analysis.dt_safety': "
                                                                    : "analysis: ") +
                                 e.what());
  }
  ExplicitDynamics& sim = *made;

  DynamicRunResult r;
  r.dt = sim.dt();
  r.dt_limit = sim.bound().dt_limit;
  // The step count, refused beyond max_steps (also where dt came from the stable limit).
  const long total = dynamic_step_count(an, r.dt);
  const OutputSpec& out = p.deck.output;
  const bool series = files && out.vtu && out.vtu_interval > 0;
  const auto& stops = p.deck.stops;
  const fs::path dir(out_dir);

  // The run loop's state, and for a continuation everything restored from the checkpoint
  // (the integrator and the fracture were built as the first run built them, from the intact
  // lattice at rest: their constant parts are the same, their state is overwritten).
  LoopState ls;
  RunGuard guard(p.lattice);  // non-finite or runaway values end the run (run/run_guard.hpp)
  ls.peak.assign(stops.size(), 0.0);
  ls.rows_below.assign(stops.size(), 0);
  std::optional<StreamedFile> csv, breaks_csv;
  if (checkpoint) {
    const StateReader& in = *checkpoint;
    restore_lattice(in, p.deck, p.lattice);
    sim.restore_state(in);
    if (fracture) fracture->restore_state(in);
    if (!walls.empty()) walls.restore_state(in);
    r.ledger_check.restore_state(in);
    guard.restore_max_work(in.get_double("run.guard_max_work"));
    ls.step = in.get_long("run.step");
    ls.logged = in.get_long("run.logged");
    ls.broken = in.get_long("run.broken");
    ls.breaks_written = in.get_long("run.breaks_written");
    ls.balance_ratio = in.get_double("run.balance_ratio");
    in.get("run.peak", ls.peak, static_cast<long>(stops.size()));
    in.get("run.rows_below", ls.rows_below, static_cast<long>(stops.size()));
    in.get("run.frame_steps", ls.frame_steps);
    in.get("run.frame_times", ls.frame_times, static_cast<long>(ls.frame_steps.size()));
    if (ls.step != sim.step_count())
      throw InputError(in.source() + ": the checkpoint's run step and integrator step differ");
    r.resumed_from = ls.step;
    if (total < ls.step)
      throw InputError(an.pos, "key 'analysis.end_time': " + std::to_string(an.dynamic.end_time) +
                                   " s is before the checkpoint's time " +
                                   std::to_string(sim.time()) + " s (step " +
                                   std::to_string(ls.step) + "): nothing to continue");
    // The folder back to the checkpoint: the files cut back to what they held then, the
    // frames written after it removed.
    remove_stale_temporaries(out_dir);
    remove_frames_after(out_dir, ls.step);
    for (const char* f : {"lattice.vtu", "springs.vtu"}) fs::remove(dir / f);
    csv.emplace((dir / "timeseries.csv").string(),
                static_cast<std::uint64_t>(in.get_long("run.timeseries_bytes")),
                static_cast<std::uint32_t>(in.get_long("run.timeseries_crc")));
    if (fracture)
      breaks_csv.emplace((dir / "breaks.csv").string(),
                         static_cast<std::uint64_t>(in.get_long("run.breaks_bytes")),
                         static_cast<std::uint32_t>(in.get_long("run.breaks_crc")));
  } else if (files) {
    prepare_output_dir(out_dir, output.mode);
    csv.emplace((dir / "timeseries.csv").string());
    csv->add(time_series_header(p.deck.probes));
    if (fracture) {
      breaks_csv.emplace((dir / "breaks.csv").string());
      breaks_csv->add(break_log_csv({}));
    }
  }
  if (series) fs::create_directories(dir / "frames");

  const auto& nd = p.lattice.nodes;
  // A state's two VTU files (output/vtu_writer.hpp): the triangles with their fields and the
  // nodes' velocities, strains measured in the triangles' co-rotated frames where the forces
  // are objective (fracture: node frames); and the springs.
  const FrameTriangles frame_tris = files && out.vtu ? frame_triangles(p) : FrameTriangles{};
  auto write_state = [&](const std::string& triangles, const std::string& springs) {
    const LatticeFrame f{.lattice = &p.lattice,
                         .triangles = &frame_tris,
                         .u = nd.u.data(),
                         .v = nd.v.data(),
                         .phi = nd.phi.data(),
                         .vu = sim.velocity(0).data(),
                         .vv = sim.velocity(1).data(),
                         .vphi = sim.velocity(2).data(),
                         .corotated = fracture.has_value(),
                         .triangle_weight = fracture ? &fracture->triangle_weights() : nullptr};
    write_file_atomically((dir / triangles).string(),
                          lattice_vtu(f, out.vtu_format, out.vtu_precision));
    write_file_atomically((dir / springs).string(),
                          springs_vtu(p.lattice, nd.u.data(), nd.v.data(), nd.phi.data(),
                                      out.vtu_format, out.vtu_precision));
  };
  auto write_indexes = [&] {
    std::vector<std::pair<double, std::string>> lattice_frames, spring_frames;
    for (std::size_t f = 0; f < ls.frame_steps.size(); ++f) {
      lattice_frames.emplace_back(ls.frame_times[f], frame_name("lattice", ls.frame_steps[f]));
      spring_frames.emplace_back(ls.frame_times[f], frame_name("springs", ls.frame_steps[f]));
    }
    write_file_atomically((dir / "lattice.pvd").string(), pvd_index(lattice_frames));
    write_file_atomically((dir / "springs.pvd").string(), pvd_index(spring_frames));
  };
  auto write_frame = [&](long step) {
    write_state(frame_name("lattice", step), frame_name("springs", step));
    ls.frame_steps.push_back(step);
    ls.frame_times.push_back(sim.time());
    write_indexes();
  };

  // Force probes read the integrator's forces: f_int and the driven DOFs' reactions.
  const bool read_forces = probes_read_forces(p.deck);
  std::array<std::vector<double>, 3> reactions;
  auto probes_now = [&]() {
    if (!read_forces) return evaluate_probes(p);
    sim.reactions(reactions);
    const ProbeForces f{
        {sim.internal_force(0).data(), sim.internal_force(1).data(), sim.internal_force(2).data()},
        {reactions[0].data(), reactions[1].data(), reactions[2].data()},
        sim.walls()};
    return evaluate_probes(p, &f);
  };

  // [[stop]] (docs/deck.md): after every step each rule is checked, in deck order; a probe
  // rule reads its probe at the rows of timeseries.csv (every csv_interval steps, the row of
  // step 0 included). The first rule that holds ends the run after the step.
  std::vector<char> holds(stops.size(), 0);
  const bool probe_stops = std::any_of(stops.begin(), stops.end(), [](const StopSpec& s) {
    return s.criterion == StopCriterion::probe_peak;
  });
  bool study_stop = false;  // break_stop hit
  // The rules that hold after step k, except the probe rules; true if any does.
  auto step_rules = [&](long k) {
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
  };
  // The probe rules at a row.
  auto probe_rules = [&](const std::vector<ProbeValue>& values) {
    for (std::size_t s = 0; s < stops.size(); ++s) {
      if (stops[s].criterion != StopCriterion::probe_peak) continue;
      const double x = std::abs(values[stops[s].probe_index].value);
      ls.peak[s] = std::max(ls.peak[s], x);
      ls.rows_below[s] =
          x < stops[s].below_fraction_of_peak * ls.peak[s] ? ls.rows_below[s] + 1 : 0;
      holds[s] = ls.rows_below[s] >= stops[s].rows_below;
    }
  };

  // The streamed files, up to date: the rows gathered and the break log's new entries.
  auto flush_files = [&] {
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
  };
  auto write_summary = [&] {
    r.steps = sim.step_count();
    r.end_time = sim.time();
    r.energy = sim.energy();
    r.probes = probes_now();
    r.frames = static_cast<long>(ls.frame_steps.size());
    r.seconds = seconds_since(t_start);
    write_file_atomically(
        (dir / "summary.json").string(),
        run_summary(p, r, sim, fracture ? &*fracture : nullptr, walls).dump(2) + "\n");
  };
  // The checkpoint after step ls.step (run/checkpoint.hpp): the files flushed first, so that
  // the sizes it records are theirs.
  auto write_checkpoint = [&] {
    flush_files();
    StateWriter w;
    save_run_identity(w, p.deck, p.lattice);
    sim.save_state(w);
    if (fracture) fracture->save_state(w);
    if (!walls.empty()) walls.save_state(w);
    r.ledger_check.save_state(w);
    w.put("run.step", ls.step);
    w.put("run.logged", ls.logged);
    w.put("run.broken", ls.broken);
    w.put("run.breaks_written", ls.breaks_written);
    w.put("run.balance_ratio", ls.balance_ratio);
    w.put("run.guard_max_work", guard.max_work());
    w.put("run.peak", ls.peak);
    w.put("run.rows_below", ls.rows_below);
    w.put("run.frame_steps", ls.frame_steps);
    w.put("run.frame_times", ls.frame_times);
    w.put("run.timeseries_bytes", static_cast<long>(csv->bytes()));
    w.put("run.timeseries_crc", static_cast<long>(csv->crc()));
    w.put("run.breaks_bytes", breaks_csv ? static_cast<long>(breaks_csv->bytes()) : 0L);
    w.put("run.breaks_crc", breaks_csv ? static_cast<long>(breaks_csv->crc()) : 0L);
    write_file_atomically((dir / checkpoint_file_name).string(), w.bytes());
  };

  // The ledger's invariants at every output step (the rows of timeseries.csv), also for a
  // study's run that writes no files.
  // A guard's trip stops the run before the step's frame is written: the frames kept are the
  // last good ones, and timeseries.csv ends at the last good row.
  auto output_row = [&](long step) {
    const EnergyLedger e = sim.energy();
    if (auto trip = guard.check(step, e, nd.u.data(), nd.v.data(),
                                p.lattice.has_rotation() ? nd.phi.data() : nullptr,
                                sim.velocity(0).data(), sim.velocity(1).data(),
                                p.lattice.has_rotation() ? sim.velocity(2).data() : nullptr))
      throw RunFailure(trip->message());
    r.ledger_check.observe(e);
    if (r.ledger_check.scale() > 0)
      ls.balance_ratio = std::abs(e.balance()) / r.ledger_check.scale();
    if (!csv && !probe_stops) return;
    const std::vector<ProbeValue> values = probes_now();
    if (csv) {
      csv->add(time_series_row(step, e, values));
      flush_files();
    }
    probe_rules(values);
  };

  long k = ls.step;
  auto t_report = std::chrono::steady_clock::now();
  const auto t_loop = t_report;
  const long first = k;
  try {
    if (!resume) {
      output_row(0);
      if (series) write_frame(0);
    }
    if (files) {
      r.status = "running";
      write_summary();
    }
    for (bool last = k >= total; !last;) {
      sim.step();
      ++k;
      ls.step = k;
      if (observer) observer(sim);
      const bool stop_now = step_rules(k);
      if (k % out.csv_interval == 0 || stop_now || k == total) output_row(k);
      const auto rule = std::find(holds.begin(), holds.end(), 1);
      if (rule != holds.end()) {
        r.stop_rule = static_cast<int>(rule - holds.begin());
        r.stopped_by = stops[r.stop_rule].name;
      } else if (study_stop) {
        r.stopped_by = break_stop.name;
      }
      last = r.stop_rule >= 0 || study_stop || k == total;
      if (series && (k % out.vtu_interval == 0 || last)) write_frame(k);
      // SIGINT / SIGTERM (run/interrupt.hpp): the run ends here, resumable.
      if (!last && interrupt_signal() != 0) {
        r.signal = interrupt_signal();
        r.status = "interrupted";
        r.reason = std::string(r.signal == SIGINT ? "SIGINT" : "SIGTERM") + " received; stopped " +
                   "after step " + std::to_string(k) + " with a checkpoint (lsma run --resume)";
        r.stopped_by = "interrupt";
        last = true;
      } else if (files && out.checkpoint_interval > 0 && k % out.checkpoint_interval == 0 &&
                 !last) {
        write_checkpoint();
        write_summary();  // still "running": it names the checkpoint's step
      }
      if (progress && (seconds_since(t_report) > 0.5 || last)) {
        t_report = std::chrono::steady_clock::now();
        const double rate = (k - first) / std::max(1e-9, seconds_since(t_loop));
        progress({k, total, rate, (total - k) / std::max(rate, 1e-9), fracture ? ls.broken : -1,
                  ls.balance_ratio, last});
      }
    }
  } catch (const std::exception& e) {
    // The folder says what happened: the files up to the last step, summary.json "failed".
    if (files) {
      r.status = "failed";
      r.reason = e.what();
      try {
        flush_files();
        write_summary();
      } catch (...) {  // the first error is the one to report
      }
    }
    throw;
  }
  p.times.solve = seconds_since(t_loop);
  if (r.status == "interrupted") {
    if (files) {
      write_checkpoint();
      write_summary();
    }
    r.steps = k;
    r.end_time = sim.time();
    r.energy = sim.energy();
    r.probes = probes_now();
    if (fracture) r.breaks = fracture->log();
    return r;
  }
  r.status = "completed";
  r.reason = r.stopped_by == "end_time" ? "reached end_time" : "stop rule " + r.stopped_by;
  r.steps = k;
  r.end_time = sim.time();
  r.energy = sim.energy();
  r.probes = probes_now();
  r.frames = static_cast<long>(ls.frame_steps.size());
  if (fracture) r.breaks = fracture->log();
  r.seconds = seconds_since(t_start);
  if (!files) return r;  // a study's run: the caller reads the result
  if (out.vtu && !series) write_state("lattice.vtu", "springs.vtu");
  flush_files();
  write_summary();
  return r;
}

}  // namespace lsma

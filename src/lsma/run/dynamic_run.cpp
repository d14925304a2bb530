#include "lsma/run/dynamic_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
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
#include "lsma/run/vtu_frame.hpp"

namespace lsma {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The time series, streamed to a temporary file and renamed into place by close().
class TimeSeriesCsv {
 public:
  TimeSeriesCsv(const std::string& path, const std::vector<ProbeSpec>& probes)
      : path_(path), tmp_(path + ".tmp-" + std::to_string(::getpid())), out_(tmp_) {
    if (!out_) throw InputError(path + ": cannot write output file");
    out_ << "time,step,kinetic_translational,kinetic_rotational,elastic,external_work,"
            "damping_dissipation,fracture_dissipation,softening_dissipation,contact_energy,"
            "friction_dissipation,wall_kinetic,wall_spring,wall_work,energy_balance";
    for (const auto& p : probes) out_ << ',' << p.name;
    out_ << '\n';
  }
  void row(long step, const EnergyLedger& e, const std::vector<ProbeValue>& probes) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "%.9e,%ld,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.3e",
                  e.time, step, e.kinetic_translational, e.kinetic_rotational, e.elastic,
                  e.external_work, e.damping_dissipation, e.fracture_dissipation,
                  e.softening_dissipation, e.contact_energy, e.friction_dissipation, e.wall_kinetic,
                  e.wall_spring, e.wall_work, e.balance());
    out_ << buf;
    for (const auto& p : probes) {
      std::snprintf(buf, sizeof buf, ",%.9e", p.value);
      out_ << buf;
    }
    out_ << '\n';
  }
  void close() {
    out_.close();
    if (!out_) throw InputError(path_ + ": write failed");
    std::filesystem::rename(tmp_, path_);
  }

 private:
  std::string path_, tmp_;
  std::ofstream out_;
};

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

}  // namespace

DynamicRunResult run_dynamic(Problem& p, const std::string& out_dir, const ProgressFn& progress,
                             const StepObserver& observer, const BreakStop& break_stop) {
  const auto t_start = std::chrono::steady_clock::now();
  const AnalysisSpec& an = p.deck.analysis;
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
  const long total = static_cast<long>(std::ceil(an.dynamic.end_time / r.dt - 1e-9));
  const OutputSpec& out = p.deck.output;
  const bool files = !out_dir.empty();
  const bool series = files && out.vtu && out.vtu_interval > 0;

  std::optional<TimeSeriesCsv> csv;
  if (files) {
    std::error_code ec;
    std::filesystem::create_directories(
        series ? std::filesystem::path(out_dir) / "frames" : std::filesystem::path(out_dir), ec);
    if (ec) throw InputError(out_dir + ": cannot create output directory: " + ec.message());
    csv.emplace((std::filesystem::path(out_dir) / "timeseries.csv").string(), p.deck.probes);
  }
  std::vector<std::pair<double, std::string>> frames, spring_frames;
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
    write_file_atomically((std::filesystem::path(out_dir) / triangles).string(),
                          lattice_vtu(f, out.vtu_format, out.vtu_precision));
    write_file_atomically((std::filesystem::path(out_dir) / springs).string(),
                          springs_vtu(p.lattice, nd.u.data(), nd.v.data(), nd.phi.data(),
                                      out.vtu_format, out.vtu_precision));
  };
  auto write_frame = [&](long step) {
    char name[64], springs[64];
    std::snprintf(name, sizeof name, "frames/lattice_%07ld.vtu", step);
    std::snprintf(springs, sizeof springs, "frames/springs_%07ld.vtu", step);
    write_state(name, springs);
    frames.emplace_back(sim.time(), name);
    spring_frames.emplace_back(sim.time(), springs);
    write_file_atomically((std::filesystem::path(out_dir) / "lattice.pvd").string(),
                          pvd_index(frames));
    write_file_atomically((std::filesystem::path(out_dir) / "springs.pvd").string(),
                          pvd_index(spring_frames));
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
  const auto& stops = p.deck.stops;
  std::vector<char> holds(stops.size(), 0);
  std::vector<double> peak(stops.size(), 0.0);    // probe rules: max |value| over the rows
  std::vector<long> rows_below(stops.size(), 0);  // probe rules: consecutive rows below
  const bool probe_stops = std::any_of(stops.begin(), stops.end(), [](const StopSpec& s) {
    return s.criterion == StopCriterion::probe_peak;
  });
  std::size_t logged = 0;   // break log entries seen
  long broken = 0;          // springs broken by their strain
  bool study_stop = false;  // break_stop hit
  // The rules that hold after step k, except the probe rules; true if any does.
  auto step_rules = [&](long k) {
    std::fill(holds.begin(), holds.end(), 0);
    if (fracture)
      for (const auto& log = fracture->log(); logged < log.size(); ++logged) {
        const BreakEvent& ev = log[logged];
        if (ev.mode != BreakMode::released) ++broken;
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
        holds[s] = broken >= stops[s].broken_at_least;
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
      peak[s] = std::max(peak[s], x);
      rows_below[s] = x < stops[s].below_fraction_of_peak * peak[s] ? rows_below[s] + 1 : 0;
      holds[s] = rows_below[s] >= stops[s].rows_below;
    }
  };

  // The ledger's invariants at every output step (the rows of timeseries.csv), also for a
  // study's run that writes no files.
  double balance_ratio = 0;  // of the last row, for the progress line
  auto output_row = [&](long step) {
    const EnergyLedger e = sim.energy();
    r.ledger_check.observe(e);
    if (r.ledger_check.scale() > 0) balance_ratio = std::abs(e.balance()) / r.ledger_check.scale();
    if (!csv && !probe_stops) return;
    const std::vector<ProbeValue> values = probes_now();
    if (csv) csv->row(step, e, values);
    probe_rules(values);
  };
  output_row(0);
  if (series) write_frame(0);
  auto t_report = std::chrono::steady_clock::now();
  const auto t_loop = t_report;
  long k = 0;
  for (bool last = total == 0; !last;) {
    sim.step();
    ++k;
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
    if (progress && (seconds_since(t_report) > 0.5 || last)) {
      t_report = std::chrono::steady_clock::now();
      const double rate = k / std::max(1e-9, seconds_since(t_loop));
      progress({k, total, rate, (total - k) / rate, fracture ? broken : -1, balance_ratio, last});
    }
  }
  if (csv) csv->close();
  r.steps = k;
  r.end_time = sim.time();
  r.energy = sim.energy();
  r.probes = probes_now();
  r.frames = static_cast<long>(frames.size());
  p.times.solve = seconds_since(t_loop);
  if (fracture) r.breaks = fracture->log();
  r.seconds = seconds_since(t_start);
  if (!files) return r;  // a study's run: the caller reads the result
  if (out.vtu && !series) write_state("lattice.vtu", "springs.vtu");
  if (fracture)
    write_file_atomically((std::filesystem::path(out_dir) / "breaks.csv").string(),
                          break_log_csv(fracture->log()));
  r.seconds = seconds_since(t_start);

  nlohmann::json j = summary_header(p);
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
  write_file_atomically((std::filesystem::path(out_dir) / "summary.json").string(),
                        j.dump(2) + "\n");
  return r;
}

}  // namespace lsma

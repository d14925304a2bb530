#include "lsma/verify/ct_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "lsma/core/error.hpp"
#include "lsma/fracture/break_log.hpp"
#include "lsma/mesh/boundary_edges.hpp"
#include "lsma/mesh/gmsh_reader.hpp"
#include "lsma/run/dynamic_run.hpp"
#include "lsma/run/problem.hpp"
#include "lsma/verify/data_dir.hpp"
#include "lsma/verify/format.hpp"
#include "lsma/verify/paper_tables.hpp"
#include "lsma/verify/plot_script.hpp"

namespace lsma {

namespace {

// The notch tip (examples/compact_tension/ct.geo) and the centre line of the specimen.
constexpr double ct_centre_x = 0.1;
constexpr double notch_tip_y = 0.136;

std::string ct_mesh_path(const std::string& source_dir, const std::string& lattice) {
  return source_dir + "/examples/compact_tension/ct_" + lattice + ".msh";
}

const MaterialSpec& ct_material(const Deck& deck, const std::string& region) {
  for (const auto& m : deck.materials)
    if (m.region == region) return m;
  throw InputError(deck.path + ": the compact tension deck has no [[material]] for region \"" +
                   region + "\"");
}

Material ct_concrete(const Deck& deck) {
  const MaterialSpec& m = ct_material(deck, "concrete");
  return Material{m.name, m.E, m.nu, m.density, m.critical_strain};
}

}  // namespace

// The root xi = c / c_s in (0, 1) of (2 - xi^2)^2 = 4 sqrt(1 - xi^2 k^2) sqrt(1 - xi^2),
// k = c_s / c_p with the plane-stress c_p = sqrt(E / (rho (1 - nu^2))).
double rayleigh_speed_plane_stress(const Material& m) {
  const double cs = std::sqrt(m.E / (2 * m.density * (1 + m.nu)));
  const double cp = std::sqrt(m.E / (m.density * (1 - m.nu * m.nu)));
  const double k2 = cs * cs / (cp * cp);
  auto g = [&](double xi) {
    const double x2 = xi * xi;
    return (2 - x2) * (2 - x2) - 4 * std::sqrt(1 - x2 * k2) * std::sqrt(1 - x2);
  };
  double lo = 0.5,
         hi = 1.0;  // g(lo) < 0 < g(hi) = 1 for 0 <= nu <= 0.5 (g ~ -xi^2 near the trivial root 0)
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) * cs;
}

std::string to_string(CtDirection d) {
  switch (d) {
    case CtDirection::none:
      return "no crack";
    case CtDirection::straight:
      return "straight";
    case CtDirection::toward_loaded_side:
      return "turned toward the loaded side";
    case CtDirection::away_from_loaded_side:
      return "turned away from the loaded side";
  }
  return "?";
}

CtDirection crack_direction(const CrackAnalysis& a) {
  if (a.branches == 0) return CtDirection::none;
  if (std::abs(a.deviation_deg) <= 10.0) return CtDirection::straight;
  return a.deviation_deg > 0 ? CtDirection::toward_loaded_side : CtDirection::away_from_loaded_side;
}

std::string describe_crack(const CrackAnalysis& a) {
  std::string d = to_string(crack_direction(a));
  if (a.branches >= 2) d += ", " + std::to_string(a.branches) + " branches";
  return d;
}

bool shows_paper_finding(double v, const CrackAnalysis& a, std::string* finding) {
  if (v < 1.0) {
    if (finding) *finding = "straight, no branch";
    return crack_direction(a) == CtDirection::straight && a.branches == 1;
  }
  if (v < 2.0) {
    if (finding) *finding = "turned toward the loaded side";
    return crack_direction(a) == CtDirection::toward_loaded_side;
  }
  if (finding) *finding = "branched (>= 2 branches)";
  return a.branches >= 2;
}

Deck ct_deck(const CtCase& c, const std::string& source_dir) {
  Deck deck = read_deck(source_dir + "/examples/compact_tension/ct.toml");
  // The overrides below rely on the deck's shape: say so if it changes.
  if (deck.mesh.kind != MeshKind::gmsh || deck.motions.size() != 1 ||
      deck.motions[0].time.kind != TimeFunctionKind::ramp || !deck.fracture || deck.stops.empty())
    throw InputError(deck.path +
                     ": the compact tension study needs a Gmsh [mesh], one ramped [[motion]] (the "
                     "loaded sleeve), [fracture] and a [[stop]] rule");
  deck.model = c.model;
  deck.mesh.file =
      (std::filesystem::path(deck.mesh.file).parent_path() / ("ct_" + c.lattice + ".msh")).string();
  deck.mesh.rotate = c.rotated ? 90.0 : 0.0;
  deck.fracture->measure = c.measure;
  MotionSpec& sleeve = deck.motions[0];
  sleeve.value = c.v;
  // The sleeve has moved v (t - rise / 2) once its speed has ramped up.
  const double rise = sleeve.time.t1 - sleeve.time.t0;
  deck.analysis.dynamic.end_time = c.max_opening / c.v + 0.5 * rise;
  return deck;
}

CtResult run_ct(const CtCase& c, const std::string& source_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  const Deck deck = ct_deck(c, source_dir);
  Problem p = build_problem(deck);
  const Lattice& lat = p.lattice;
  const TriMesh& mesh = p.mesh;

  CtResult r;
  r.c = c;
  r.deck = deck;
  r.nodes = lat.n_nodes();
  r.springs = lat.n_springs();
  r.rayleigh_speed = rayleigh_speed_plane_stress(ct_concrete(deck));
  // The peak sleeve force and the worst energy balance, sampled every 20 steps: the loaded
  // sleeve is the deck's motion, the last of the problem's (after the supports' holds).
  const PrescribedMotion& drive = p.motions.back();
  const double sign = drive.amplitude < 0 ? -1.0 : 1.0;  // the force along the loading direction
  double max_external = 0, worst = 0;
  auto sample = [&](const ExplicitDynamics& sim) {
    if (sim.step_count() % 20 != 0) return;
    const EnergyLedger e = sim.energy();
    max_external = std::max(max_external, std::abs(e.external_work));
    if (max_external > 0) worst = std::max(worst, std::abs(e.balance()) / max_external);
    const std::vector<double>& fdrive = sim.internal_force(drive.dof);
    double f = 0;
    for (int a : drive.nodes) f -= fdrive[a];
    r.peak_sleeve_force = std::max(r.peak_sleeve_force, sign * f);
  };
  const DynamicRunResult run = run_dynamic(p, "", {}, sample);

  const double rise = deck.motions[0].time.t1 - deck.motions[0].time.t0;
  auto travel = [&](double t) {
    return t < rise ? 0.5 * c.v * t * t / rise : c.v * (t - 0.5 * rise);
  };
  r.dt = run.dt;
  r.steps = run.steps;
  r.end_time = run.end_time;
  r.stopped_by = run.stopped_by;
  r.ledger_ok = run.ledger_check.ok();
  r.ledger_violations = run.ledger_check.violations_text();
  r.sleeve_travel = travel(run.end_time);
  r.energy = run.energy;
  max_external = std::max(max_external, std::abs(r.energy.external_work));
  r.worst_balance =
      std::max(worst, max_external > 0 ? std::abs(r.energy.balance()) / max_external : 0.0);
  const std::vector<BreakEvent>& log = run.breaks;
  if (!log.empty()) r.first_break_time = log.front().time;
  for (const auto& ev : log) r.broken += ev.mode != BreakMode::released;

  // The crack is measured in the frame of the run and drawn back in the unrotated one.
  const SceneTurn turn = scene_turn(deck.mesh);
  MeshSpec turned_back = deck.mesh;
  turned_back.rotate = -deck.mesh.rotate;
  const SceneTurn unturn = scene_turn(turned_back);
  auto fwd = [&](std::array<double, 2> q) { return c.rotated ? turn.point(q[0], q[1]) : q; };
  auto back = [&](std::array<double, 2> q) { return c.rotated ? unturn.point(q[0], q[1]) : q; };
  CrackFrame frame;
  const auto tip = fwd({ct_centre_x, notch_tip_y});
  frame.tip_x = tip[0];
  frame.tip_y = tip[1];
  const auto dir = c.rotated ? turn.vector(0, -1) : std::array<double, 2>{0, -1};
  const auto loaded = c.rotated ? turn.vector(1, 0) : std::array<double, 2>{1, 0};
  frame.dir_x = dir[0];
  frame.dir_y = dir[1];
  frame.loaded_x = loaded[0];
  frame.loaded_y = loaded[1];
  frame.min_branch_length = 0.015;
  frame.tip_tolerance = 0.012;
  frame.speed_window = 10e-6;
  r.crack = analyse_crack(mesh, lat, log, frame);
  r.shows_finding = shows_paper_finding(c.v, r.crack);
  for (auto& q : r.crack.main_path) q = back(q);
  for (auto& step : r.crack.tip_history) {
    const auto q = back({step.x, step.y});
    step.x = q[0];
    step.y = q[1];
  }
  for (auto& path : r.crack.branch_paths)
    for (auto& q : path) q = back(q);
  for (const auto& ev : log) {
    const int i = lat.springs.i[ev.spring], j = lat.springs.j[ev.spring];
    const auto a = back({lat.nodes.x0[i], lat.nodes.y0[i]}),
               b = back({lat.nodes.x0[j], lat.nodes.y0[j]});
    r.broken_segments.push_back({a[0], a[1], b[0], b[1]});
  }
  r.break_log_csv = break_log_csv(log);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace lsma

namespace lsma {

namespace {

std::string ct_run_name(const CtCase& c) {
  char v[32];
  std::snprintf(v, sizeof v, "%.3f", c.v);
  return "ct_" + c.lattice + "_" + to_string(c.model) + "_v" + v + (c.rotated ? "_rotated" : "") +
         (c.measure == StrainMeasure::principal ? "_principal" : "");
}

// The specimen's outline (mesh boundary edges), unrotated.
nlohmann::json outline(const std::string& path) {
  const TriMesh mesh = read_gmsh(path);
  nlohmann::json segs = nlohmann::json::array();
  for (const auto& e : boundary_edges(mesh))
    segs.push_back({mesh.x[e[0]], mesh.y[e[0]], mesh.x[e[1]], mesh.y[e[1]]});
  return segs;
}

}  // namespace

std::vector<CtCase> ct_cases() {
  std::vector<CtCase> cases;
  for (bool rotated : {false, true})
    for (const char* lattice : {"coarse", "fine"})
      for (ElementModel model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt})
        for (double v : {0.304, 1.375, 3.318}) {
          CtCase c;
          c.lattice = lattice;
          c.model = model;
          c.v = v;
          c.rotated = rotated;
          cases.push_back(c);
        }
  // The principal-strain measure beside the normal one (docs/model.md §6 leaves the choice open).
  for (double v : {0.304, 1.375, 3.318}) {
    CtCase c;
    c.v = v;
    c.measure = StrainMeasure::principal;
    cases.push_back(c);
  }
  return cases;
}

StudyReport ct_study() {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<CtCase> cases = ct_cases();
  const std::string data = data_dir();  // the meshes, found at run time
  std::vector<CtResult> results(cases.size());
  std::vector<std::exception_ptr> errors(cases.size());  // kept whole: its kind is the exit code
  // One case per thread (each run is too small to gain from two); nested regions run serially,
  // and no result depends on the thread count.
#pragma omp parallel for schedule(dynamic)
  for (int k = 0; k < static_cast<int>(cases.size()); ++k) {
    try {
      results[k] = run_ct(cases[k], data);
    } catch (...) {
      errors[k] = std::current_exception();
    }
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  StudyReport rep;
  rep.name = "ct";
  nlohmann::json j;
  j["case"] = "dynamic compact tension (paper 6.4)";
  // The setup as the deck states it (every run shares it but for the overrides of ct_deck).
  const Deck& deck = results.front().deck;
  const MaterialSpec& concrete = ct_material(deck, "concrete");
  const MaterialSpec& steel = ct_material(deck, "steel");
  const double rise_time = deck.motions[0].time.t1 - deck.motions[0].time.t0;
  const double dt_safety = deck.analysis.dynamic.dt_safety;
  const auto& stop_box = deck.stops.front().box;
  j["setup"] = {
      {"deck", "examples/compact_tension/ct.toml"},
      {"geometry", "examples/compact_tension/ct.geo"},
      {"concrete",
       {{"E", concrete.E},
        {"nu", concrete.nu},
        {"density", concrete.density},
        {"eps_t", concrete.critical_strain}}},
      {"steel", {{"E", steel.E}, {"nu", steel.nu}, {"density", steel.density}, {"breaks", false}}},
      {"plane", "stress"},
      {"thickness", deck.thickness},
      {"spring_forces", "node frames turned by phi (objective after breakage)"},
      {"breaking",
       "normal strain of the current chord > eps_t; the broken spring's triangles are released"},
      {"interfaces", "bonded (never break)"},
      {"rise_time", rise_time},
      {"dt_factor", dt_safety},
      {"max_opening", cases.front().max_opening},
      {"stop_distance", stop_box[3]},  // from the bottom edge, y = 0
      {"stop_box", stop_box},
      {"rayleigh_speed", results.front().rayleigh_speed},
      {"seconds", seconds}};
  j["meshes"] = nlohmann::json::object();
  for (const char* lattice : {"coarse", "fine"})
    j["meshes"][lattice] = {
        {"file", "examples/compact_tension/ct_" + std::string(lattice) + ".msh"},
        {"boundary", outline(ct_mesh_path(data, lattice))}};
  j["runs"] = nlohmann::json::array();
  double worst_balance = 0;
  bool ledger_ok = true;
  bool tip_below_rayleigh = true;
  for (const auto& r : results) {
    const std::string name = ct_run_name(r.c);
    nlohmann::json row = r.crack.to_json();
    row["model"] = to_string(r.c.model);
    row["v"] = r.c.v;
    row["lattice"] = r.c.lattice;
    row["rotated"] = r.c.rotated;
    row["measure"] = r.c.measure == StrainMeasure::normal ? "normal" : "principal";
    row["springs"] = r.springs;
    row["nodes"] = r.nodes;
    row["broken"] = r.broken;
    std::string finding;
    row["shows_paper_finding"] = shows_paper_finding(r.c.v, r.crack, &finding);
    row["direction"] = to_string(crack_direction(r.crack));
    row["description"] = describe_crack(r.crack);
    row["paper_finding"] = finding;
    row["rayleigh_speed"] = r.rayleigh_speed;
    row["below_rayleigh"] = r.crack.max_tip_speed < r.rayleigh_speed;
    row["steps"] = r.steps;
    row["dt"] = r.dt;
    row["end_time"] = r.end_time;
    row["sleeve_travel"] = r.sleeve_travel;
    row["first_break_time"] = r.first_break_time;
    row["peak_sleeve_force"] = r.peak_sleeve_force;
    row["energy"] = {{"external_work", r.energy.external_work},
                     {"kinetic", r.energy.kinetic_translational + r.energy.kinetic_rotational},
                     {"elastic", r.energy.elastic},
                     {"fracture_dissipation", r.energy.fracture_dissipation},
                     {"balance", r.energy.balance()},
                     {"worst_balance_over_external", r.worst_balance},
                     {"ledger_checks_hold", r.ledger_ok},
                     {"ledger_violations", r.ledger_violations}};
    row["broken_segments"] = r.broken_segments;
    row["break_log"] = name + "_breaks.csv";
    row["seconds"] = r.seconds;
    j["runs"].push_back(row);
    rep.files.emplace_back(name + "_breaks.csv", r.break_log_csv);
    worst_balance = std::max(worst_balance, r.worst_balance);
    ledger_ok = ledger_ok && r.ledger_ok;
    tip_below_rayleigh = tip_below_rayleigh && r.crack.max_tip_speed < r.rayleigh_speed;
  }
  j["worst_balance_over_external"] = worst_balance;
  j["ledger_checks_hold_everywhere"] = ledger_ok;
  j["tip_below_rayleigh_everywhere"] = tip_below_rayleigh;
  rep.json = j.dump(1);

  std::string md = "## Dynamic compact tension (paper §6.4, Fig. 10)\n\n";
  md +=
      "Concrete E = 36 GPa, nu = 0.18, rho = 2400 kg/m^3, eps_t = 0.116e-3; steel plates E = 200 "
      "GPa, nu = 0.3, "
      "bonded, unbreakable; plane stress. Geometry `examples/compact_tension/ct.geo` (notch from "
      "the top edge, "
      "sleeves on the plates' inner faces; assumptions in docs/fracture.md). Sleeve speed ramped "
      "over " +
      fmt("%.0f", rise_time * 1e6) + " us, dt = " + fmt("%.2f", dt_safety) +
      " x the stable limit, node-frame spring forces (frames turned by the chords), contact of "
      "broken "
      "springs, normal-strain breaking. A run stops when the "
      "crack is " +
      fmt("%.0f", stop_box[3] * 1e3) + " mm from the bottom edge or the sleeve has moved " +
      fmt("%.1f", cases.front().max_opening * 1e3) +
      " mm. Classification: branched = at least 2 branches longer "
      "than 15 mm; straight = main crack within 10 degrees of the centre line; otherwise turned "
      "(positive = toward "
      "the loaded side). Rayleigh speed of the concrete (plane stress) " +
      fmt("%.0f", results.front().rayleigh_speed) + " m/s; tip speed over 10 us windows.\n\n";
  md +=
      "| lattice | rotated | model | measure | v [m/s] | springs | broken | deviation [deg] | "
      "branches | max tip speed [m/s] | "
      "crack | paper's finding (LSMA) | shown | balance / W_ext | ledger |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  int lsma_runs = 0, lsma_shown = 0, below = 0;
  for (const auto& r : results) {
    std::string finding;
    const bool shown = shows_paper_finding(r.c.v, r.crack, &finding);
    md += "| " + r.c.lattice + " | " + (r.c.rotated ? "yes" : "no") + " | " + to_string(r.c.model) +
          " | " + (r.c.measure == StrainMeasure::normal ? "normal" : "principal") + " | " +
          fmt("%.3f", r.c.v) + " | " + std::to_string(r.springs) + " | " +
          std::to_string(r.broken) + " | " + fmt("%.1f", r.crack.deviation_deg) + " | " +
          std::to_string(r.crack.branches) + " | " + fmt("%.0f", r.crack.max_tip_speed) + " | " +
          describe_crack(r.crack) + " | " + finding + " | " + (shown ? "yes" : "no") + " | " +
          fmt("%.1e", r.worst_balance) + " | " + (r.ledger_ok ? "holds" : "**fails**") + " |\n";
    below += r.crack.max_tip_speed < r.rayleigh_speed;
    if (r.c.model == ElementModel::lsma && r.c.measure == StrainMeasure::normal) {
      ++lsma_runs;
      lsma_shown += shown;
    }
  }
  md += "\nLSMA runs that show the paper's finding for their speed: " + std::to_string(lsma_shown) +
        " of " + std::to_string(lsma_runs) +
        ". Worst energy balance over the runs: " + fmt("%.2e", worst_balance) +
        " of the external work; the ledger's four invariants (docs/fracture.md §3) " +
        (ledger_ok ? "hold in every run" : "**fail in some runs** (ct.json: ledger_violations)") +
        ". Running crack tip below the Rayleigh speed in " + std::to_string(below) + " of " +
        std::to_string(results.size()) + " runs. " + std::to_string(results.size()) + " runs in " +
        fmt("%.0f", seconds) +
        " s (the three principal-strain runs are not counted among the LSMA findings). Figures: "
        "ct_cracks.png (coarse), ct_cracks_fine.png, ct_cracks_rotated.png.\n";
  rep.markdown = md;
  return rep;
}

std::string ct_after_write(const std::string& dir) {
  return run_plot_script("plot_ct.py", dir, "ct_cracks.png");
}

}  // namespace lsma

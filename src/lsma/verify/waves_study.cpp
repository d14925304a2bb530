#include "lsma/verify/waves_study.hpp"

#include <omp.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>

#include "lsma/core/error.hpp"
#include "lsma/dynamics/stable_time_step.hpp"
#include "lsma/forces/stiffness_entries.hpp"
#include "lsma/io/deck.hpp"
#include "lsma/run/dynamic_run.hpp"
#include "lsma/run/problem.hpp"
#include "lsma/verify/arrival_picking.hpp"
#include "lsma/verify/data_dir.hpp"
#include "lsma/verify/paper_tables.hpp"
#include "lsma/verify/plot_script.hpp"

namespace lsma {

std::string to_string(WaveType w) { return w == WaveType::p ? "P" : "S"; }

double theory_speed(const WaveMaterial& m, WaveType w) {
  if (w == WaveType::p) return std::sqrt(m.E * (1 - m.nu) / (m.rho * (1 + m.nu) * (1 - 2 * m.nu)));
  return std::sqrt(m.E / (2 * m.rho * (1 + m.nu)));
}

namespace {

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

// The committed scene of one wave (examples/waves/wave_p.toml, wave_s.toml): the strip, its
// symmetry rows, the driven left column and the receiver sets x1, x2.
Deck wave_deck(WaveType w) {
  Deck d =
      read_deck(data_dir() + "/examples/waves/wave_" + (w == WaveType::p ? "p" : "s") + ".toml");
  // The overrides below and the study's report rely on the deck's shape: say so if it changes.
  auto box_set = [&](const char* name) {
    for (const auto& s : d.sets)
      if (s.name == name) return s.kind == NodeSetSpec::Kind::box;
    return false;
  };
  const Dof wave_dof = w == WaveType::p ? Dof::u : Dof::v;
  if (d.mesh.kind != MeshKind::rectangle ||
      d.mesh.rectangle.diagonal != DiagonalPattern::alternating || d.mesh.rectangle.x0 != 0 ||
      d.mesh.rectangle.y0 != 0 || d.mesh.rotate != 0 || d.plane != PlaneState::strain ||
      d.thickness != 1.0 || d.materials.size() != 1 || !d.materials[0].region.empty() ||
      d.motions.size() != 1 || d.motions[0].set.name != "left" || d.motions[0].dof != wave_dof ||
      d.motions[0].kind != MotionKind::displacement || d.motions[0].value != 1.0 ||
      d.motions[0].time.kind != TimeFunctionKind::table || !d.loads.empty() || !box_set("x1") ||
      !box_set("x2") || d.analysis.kind != AnalysisType::dynamic ||
      d.analysis.dynamic.mass_damping != 0 || d.fracture)
    throw InputError(d.path +
                     ": the waves study needs a rectangle [mesh] from (0, 0) with "
                     "alternating diagonals, plane strain, thickness 1, one material, "
                     "one displacement [[motion]] of the left column in " +
                     std::string(w == WaveType::p ? "u" : "v") +
                     " with value = 1 and a table, box sets x1 and x2, no load, and an "
                     "undamped dynamic analysis");
  return d;
}

// The scene with this model and material on nx x ny square cells of side h.
Deck strip_deck(ElementModel model, const WaveMaterial& m, WaveType w, double h, int nx, int ny) {
  Deck d = wave_deck(w);
  d.model = model;
  d.materials[0].E = m.E;
  d.materials[0].nu = m.nu;
  d.materials[0].density = m.rho;
  d.mesh.rectangle.lx = nx * h;
  d.mesh.rectangle.ly = ny * h;
  d.mesh.rectangle.nx = nx;
  d.mesh.rectangle.ny = ny;
  d.mesh.count_reading = "cells";
  return d;
}

struct Recording {
  std::vector<double> s1, s2;  // receiver signals at t = k dt, k = 0..steps
  double dt = 0;
  int steps = 0, nodes = 0, springs = 0;
};

/// Runs the enclosing scope's parallel regions on one thread, and restores the thread count
/// after. The strips here are small (a few thousand springs): the step kernel's per-step
/// parallel loops cost more than they save, and far more when the cores are shared
/// (measured: 0.07 s on one thread against 14 s on two for the reduced test runs on a busy
/// machine). The study runs two strips at a time instead.
class SerialScope {
 public:
  SerialScope() : saved_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~SerialScope() { omp_set_num_threads(saved_); }
  SerialScope(const SerialScope&) = delete;
  SerialScope& operator=(const SerialScope&) = delete;

 private:
  int saved_;
};

/// Runs the strip deck as `lsma run` does (build_problem, run_dynamic) with the receivers at
/// columns x1 and x2, the left column following drive(t) (zero from drive_end on), to t_end;
/// records the mean wave DOF of each receiver column every step.
Recording simulate(Deck d, int x1, int x2, double dt_safety,
                   const std::function<double(double)>& drive, double drive_end, double t_end) {
  const SerialScope serial;
  const double h = d.mesh.rectangle.lx / d.mesh.rectangle.nx, ly = d.mesh.rectangle.ly;
  for (auto& s : d.sets)
    if (s.name == "x1" || s.name == "x2") {
      const double x = (s.name == "x1" ? x1 : x2) * h;
      s.box = {x, 0.0, x, ly};
    }
  d.analysis.dynamic.dt = 0;
  d.analysis.dynamic.dt_safety = dt_safety;
  d.analysis.dynamic.end_time = t_end;
  Problem p = build_problem(d);
  Recording rec;
  rec.nodes = p.lattice.n_nodes();
  rec.springs = p.lattice.n_springs();
  // The drive sampled at the step times, exact where the integrator reads it. The step is
  // dt_safety x the lattice's stable limit, formed as the integrator forms it, so it is known
  // once the lattice is built; the deck's motion (the last of the problem's, after the
  // supports' holds) gets the samples.
  rec.dt = dt_safety * stable_time_step(p.lattice).dt_limit;
  TimeFunctionSpec& f = p.deck.motions[0].time;
  f.times.clear();
  f.values.clear();
  const int nk = static_cast<int>(std::ceil(drive_end / rec.dt)) + 2;
  for (int k = 0; k <= nk; ++k) {
    const double t = k * rec.dt;
    f.times.push_back(t);
    f.values.push_back(t < drive_end ? drive(t) : 0.0);
  }
  PrescribedMotion& motion = p.motions.back();
  motion.fn = time_function(f);
  // The mean over the set in node order (a column, bottom to top).
  const std::vector<double>& x = motion.dof == 0 ? p.lattice.nodes.u : p.lattice.nodes.v;
  const std::vector<int>&r1 = p.sets.at("x1"), &r2 = p.sets.at("x2");
  auto mean_of = [&](const std::vector<int>& set) {
    double sum = 0;
    for (int a : set) sum += x[a];
    return sum / static_cast<double>(set.size());
  };
  rec.s1.push_back(mean_of(r1));
  rec.s2.push_back(mean_of(r2));
  const DynamicRunResult run = run_dynamic(p, "", {}, [&](const ExplicitDynamics&) {
    rec.s1.push_back(mean_of(r1));
    rec.s2.push_back(mean_of(r2));
  });
  LSMA_REQUIRE(run.dt == rec.dt, "waves: the run's time step is not the one the drive samples");
  rec.steps = static_cast<int>(run.steps);
  return rec;
}

double picked_delay(const Recording& r) {
  return r.dt * cross_correlation_delay(r.s1, r.s2, 1, static_cast<int>(r.s2.size()) - 2);
}

constexpr double pulse_amplitude = 1e-6;  // [m]; the springs are linear, the value only scales

}  // namespace

WaveRun run_wave_pulse(ElementModel model, const WaveMaterial& m, WaveType w,
                       const WaveGeometry& g) {
  WaveRun r;
  r.model = model;
  r.material = m;
  r.type = w;
  r.geometry = g;
  r.theory = theory_speed(m, w);
  const double h = g.spacing, lambda = g.pulse_cells;  // in cells
  r.x1_cells = static_cast<int>(std::lround(g.x1_pulses * lambda));
  r.x2_cells = r.x1_cells + static_cast<int>(std::lround(g.separation_pulses * lambda));
  // Right end: the echo reaches x2 at (2 nx - x2) h / c, one pulse length after t_end.
  r.nx = r.x2_cells + static_cast<int>(std::lround(1.25 * lambda));
  const double t_end = (r.x2_cells + 1.5 * lambda) * h / r.theory;
  const double tau = lambda * h / r.theory;
  const Deck deck = strip_deck(model, m, w, h, r.nx, g.ny);
  auto pulse = [tau](double t) {
    const double q = std::sin(M_PI * t / tau);
    return pulse_amplitude * q * q * q * q;
  };
  const Recording rec = simulate(deck, r.x1_cells, r.x2_cells, g.dt_safety, pulse, tau, t_end);
  r.nodes = rec.nodes;
  r.springs = rec.springs;
  r.dt = rec.dt;
  r.steps = rec.steps;
  r.courant = r.theory * r.dt / h;
  r.delay = picked_delay(rec);
  r.measured = (r.x2_cells - r.x1_cells) * h / r.delay;
  r.error_percent = 100.0 * (r.measured - r.theory) / r.theory;
  return r;
}

std::vector<DispersionPoint> bloch_dispersion(ElementModel model, const WaveMaterial& m, WaveType w,
                                              double spacing, int ny,
                                              const std::vector<double>& wavelengths_cells,
                                              double dt, double inertia_scale) {
  // A strip of 4 cells of the pulse runs' scene (no drive, no receivers): the springs of cells
  // 1 and 2 and of the vertical edges at columns 1 and 2 are complete (both neighbouring cells
  // exist); columns 1, 2 hold the unit cell's lattice points (period 2 cells, the period of
  // the alternating diagonals), column 3 is column 1 one period on.
  const int nx = 4;
  Deck d = strip_deck(model, m, w, spacing, nx, ny);
  d.sets.clear();
  d.probes.clear();
  d.motions.clear();
  const Problem p = build_problem(d);
  const double period = 2 * spacing;
  const int nd = p.lattice.dofs_per_node;
  const int wave_dof = w == WaveType::p ? 0 : 1;
  // rectangle_mesh numbers the points row by row.
  auto col = [&](int n) { return n % (nx + 1); };
  auto row = [&](int n) { return n / (nx + 1); };
  auto unit = [&](int n) { return 2 * row(n) + (col(n) == 3 ? 0 : col(n) - 1); };
  // The unit cell's springs: the others are marked broken on a copy, so that
  // for_each_stiffness_entry skips them (node_frame_phi_columns reads only its own spring).
  Lattice cell = p.lattice;
  for (int sp = 0; sp < cell.n_springs(); ++sp) {
    const int ca = col(cell.springs.i[sp]), cb = col(cell.springs.j[sp]);
    if (ca < 1 || ca > 3 || cb < 1 || cb > 3 || (ca == 3 && cb == 3))
      cell.springs.state[sp] = SpringState::broken;
  }
  // Active DOFs of the unit cell: the deck's supports hold the symmetry rows (v, phi for P,
  // u for S).
  std::vector<char> held(3 * static_cast<std::size_t>(p.lattice.n_nodes()), 0);
  for (const auto& pd : p.bc.prescribed) held[3 * static_cast<std::size_t>(pd.node) + pd.dof] = 1;
  std::vector<int> index(3 * 2 * (ny + 1), -1);
  std::vector<double> mass, xpos;
  std::vector<int> dof_of;
  for (int j = 0; j <= ny; ++j)
    for (int c = 1; c <= 2; ++c) {
      const int n = j * (nx + 1) + c, r = 2 * j + c - 1;
      for (int k = 0; k < nd; ++k) {
        if (held[3 * static_cast<std::size_t>(n) + k]) continue;
        index[3 * r + k] = static_cast<int>(mass.size());
        mass.push_back(k < 2 ? p.lattice.nodes.mass[n]
                             : inertia_scale * p.lattice.nodes.inertia[n]);
        xpos.push_back(p.mesh.x[n]);
        dof_of.push_back(k);
      }
    }
  const int N = static_cast<int>(mass.size());
  const double c_theory = theory_speed(m, w);
  std::vector<DispersionPoint> out;
  for (double lc : wavelengths_cells) {
    const double k = 2 * M_PI / (lc * spacing);
    // K(k): the lattice stiffness with column 3 folded onto column 1, each entry K(a, b)
    // times the Bloch phase e^{i k P ((col b == 3) - (col a == 3))}.
    const std::complex<double> ph = std::polar(1.0, k * period);
    Eigen::MatrixXcd D = Eigen::MatrixXcd::Zero(N, N);
    for_each_stiffness_entry(cell, nd, [&](int a, int pa, int b, int qb, double value) {
      const int r = index[3 * unit(a) + pa], c = index[3 * unit(b) + qb];
      if (r < 0 || c < 0) return;
      const int e = (col(b) == 3) - (col(a) == 3);
      if (e == 0)
        D(r, c) += value;
      else
        D(r, c) += value * (e > 0 ? ph : std::conj(ph));
    });
    Eigen::VectorXd minv_sqrt(N);
    for (int r = 0; r < N; ++r) minv_sqrt[r] = 1.0 / std::sqrt(mass[r]);
    const Eigen::MatrixXcd A =
        minv_sqrt.asDiagonal() * (0.5 * (D + D.adjoint())) * minv_sqrt.asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> es(A);
    // The plane wave e^{ikx} in the wave DOF, in the M^{1/2}-scaled coordinates y = M^{1/2} x.
    Eigen::VectorXcd pw = Eigen::VectorXcd::Zero(N);
    for (int r = 0; r < N; ++r)
      if (dof_of[r] == wave_dof) pw[r] = std::sqrt(mass[r]) * std::polar(1.0, k * xpos[r]);
    pw.normalize();
    int best = 0;
    double best_p = -1;
    for (int e = 0; e < N; ++e) {
      const double p = std::norm(pw.dot(es.eigenvectors().col(e)));
      if (p > best_p) {
        best_p = p;
        best = e;
      }
    }
    double omega = std::sqrt(std::max(0.0, es.eigenvalues()[best]));
    if (dt > 0) omega = 2.0 / dt * std::asin(std::min(1.0, omega * dt / 2.0));
    DispersionPoint d;
    d.wavelength_cells = lc;
    d.phase_velocity = omega / k;
    d.ratio = d.phase_velocity / c_theory;
    out.push_back(d);
  }
  return out;
}

DispersionPoint tone_burst_point(ElementModel model, const WaveMaterial& m, WaveType w,
                                 double wavelength_cells, int n_cycles, double spacing, int ny) {
  const double c = theory_speed(m, w), h = spacing;
  const double omega = 2 * M_PI * c / (wavelength_cells * h);
  const double burst = n_cycles * wavelength_cells;  // burst length [cells]
  const double tau = burst * h / c;
  const int x1 = static_cast<int>(std::lround(0.75 * burst));
  const int x2 = x1 + static_cast<int>(std::lround(2.0 * burst));
  const int nx = x2 + static_cast<int>(std::lround(1.5 * burst));
  const double t_end = (x2 + 2.0 * burst) * h / c;
  const Deck deck = strip_deck(model, m, w, h, nx, ny);
  auto drive = [omega, tau](double t) {
    const double wnd = std::sin(M_PI * t / tau);
    return pulse_amplitude * wnd * wnd * std::sin(omega * t);
  };
  const Recording rec = simulate(deck, x1, x2, 0.9, drive, tau, t_end);
  // The whole number of periods: the one nearest the continuum delay (x2 - x1) / c, right
  // while |c_phase / c - 1| < lambda / (2 (x2 - x1)) = 1 / (4 n_cycles) (6 % for 4 cycles).
  // The cross-correlation delay is no reference here: it follows the group velocity.
  const double delay = phase_delay(rec.s1, rec.s2, rec.dt, omega, (x2 - x1) * h / c);
  DispersionPoint d;
  d.phase_velocity = (x2 - x1) * h / delay;
  d.wavelength_cells = 2 * M_PI * d.phase_velocity / omega / h;
  d.ratio = d.phase_velocity / c;
  d.dt = rec.dt;
  return d;
}

StudyReport waves_study() {
  const auto& paper = paper_tables()["table2_waves"]["rows"];
  const WaveGeometry g;
  // The paper's model, its baseline, and Felippa's OPT in the same lattice (issue 6).
  constexpr int n_models = 3;
  const ElementModel models[n_models] = {ElementModel::lsma, ElementModel::cst, ElementModel::opt};
  std::vector<WaveMaterial> mats;
  for (const auto& p : paper)
    mats.push_back({p["E"].get<double>(), p["nu"].get<double>(), p["rho"].get<double>()});

  const std::vector<double> burst_l = {8, 12, 16, 24, 32, 48};
  // runs[material][model][type], type 0 = S, 1 = P; bursts[same][wavelength]. The runs are
  // independent: two at a time (the step kernel inside runs serially then, since nested
  // parallel regions are inactive); each result is the same whatever the thread count.
  std::vector<std::array<std::array<WaveRun, 2>, n_models>> runs(mats.size());
  std::vector<std::array<std::array<std::vector<DispersionPoint>, 2>, n_models>> bursts(
      mats.size());
  for (auto& b : bursts)
    for (auto& bm : b)
      for (auto& bw : bm) bw.resize(burst_l.size());
  const int n_mat = static_cast<int>(mats.size()), n_burst = static_cast<int>(burst_l.size());
  // Pulse-length convergence: the first material, every model and wave.
  const std::vector<int> conv_l = {10, 20, 40, 80, 160};
  const int n_conv = static_cast<int>(conv_l.size());
  std::vector<std::array<std::array<WaveRun, 2>, n_models>> conv(conv_l.size());
  const int per_combo = 1 + n_burst, n_main = n_mat * 2 * n_models * per_combo,
            n_jobs = n_main + 2 * n_models * n_conv;
  std::vector<std::exception_ptr> failed(n_jobs);
#pragma omp parallel for schedule(dynamic)
  for (int job = 0; job < n_jobs; ++job) try {
      if (job >= n_main) {
        const int c = (job - n_main) / (2 * n_models), mo = (job - n_main) / 2 % n_models,
                  ty = (job - n_main) % 2;
        WaveGeometry q = g;
        q.pulse_cells = conv_l[c];
        conv[c][mo][ty] =
            run_wave_pulse(models[mo], mats[0], ty == 1 ? WaveType::p : WaveType::s, q);
        continue;
      }
      const int combo = job / per_combo, which = job % per_combo;
      const int i = combo / (2 * n_models), mo = (combo / 2) % n_models, ty = combo % 2;
      const WaveType w = ty == 1 ? WaveType::p : WaveType::s;
      if (which == 0)
        runs[i][mo][ty] = run_wave_pulse(models[mo], mats[i], w, g);
      else
        bursts[i][mo][ty][which - 1] =
            tone_burst_point(models[mo], mats[i], w, burst_l[which - 1], 4, g.spacing, g.ny);
    } catch (...) {
      failed[job] = std::current_exception();
    }
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);

  // Dispersion: Bloch curves (semi-discrete and with each run's dt), tone-burst points.
  std::vector<double> curve_l;
  for (int k = 0; k <= 60; ++k)
    curve_l.push_back(4.0 * std::pow(100.0, k / 60.0));  // 4 .. 400 spacings
  nlohmann::json curves = nlohmann::json::array(), points = nlohmann::json::array(),
                 at_pulse = nlohmann::json::array();
  for (std::size_t i = 0; i < mats.size(); ++i)
    for (int mo = 0; mo < n_models; ++mo)
      for (WaveType w : {WaveType::s, WaveType::p}) {
        const WaveRun& r = runs[i][mo][w == WaveType::p];
        const auto semi = bloch_dispersion(models[mo], mats[i], w, g.spacing, g.ny, curve_l);
        const auto full = bloch_dispersion(models[mo], mats[i], w, g.spacing, g.ny, curve_l, r.dt);
        nlohmann::json c{{"model", to_string(models[mo])}, {"material", i}, {"nu", mats[i].nu},
                         {"wave", to_string(w)},           {"dt", r.dt},    {"courant", r.courant}};
        for (std::size_t k = 0; k < semi.size(); ++k) {
          c["wavelength_cells"].push_back(semi[k].wavelength_cells);
          c["ratio"].push_back(semi[k].ratio);
          c["ratio_discrete"].push_back(full[k].ratio);
        }
        curves.push_back(c);
        const double lp = g.pulse_cells;
        at_pulse.push_back(
            {{"model", to_string(models[mo])},
             {"material", i},
             {"wave", to_string(w)},
             {"wavelength_cells", lp},
             {"bloch_ratio",
              bloch_dispersion(models[mo], mats[i], w, g.spacing, g.ny, {lp})[0].ratio},
             {"bloch_ratio_discrete",
              bloch_dispersion(models[mo], mats[i], w, g.spacing, g.ny, {lp}, r.dt)[0].ratio},
             {"measured_ratio", r.measured / r.theory}});
        for (int b = 0; b < n_burst; ++b) {
          const double l = burst_l[b];
          const DispersionPoint& d = bursts[i][mo][w == WaveType::p][b];
          points.push_back(
              {{"model", to_string(models[mo])},
               {"material", i},
               {"wave", to_string(w)},
               {"target_wavelength_cells", l},
               {"wavelength_cells", d.wavelength_cells},
               {"phase_velocity", d.phase_velocity},
               {"ratio", d.ratio},
               {"bloch_ratio_discrete", bloch_dispersion(models[mo], mats[i], w, g.spacing, g.ny,
                                                         {d.wavelength_cells}, d.dt)[0]
                                            .ratio}});
        }
      }

  nlohmann::json j;
  j["case"] = "wave speeds (paper 6.3, Table 2)";
  j["plane"] = "strain";
  j["setup"] = {
      {"spacing", g.spacing},
      {"cells_across", g.ny},
      {"diagonal", "alternating"},
      {"thickness", 1.0},
      {"pulse",
       "left column driven by d(t) = A sin^4(pi t / tau), 0 <= t <= tau; u for P, v for S"},
      {"pulse_amplitude", pulse_amplitude},
      {"pulse_cells", g.pulse_cells},
      {"x1_cells", runs[0][0][0].x1_cells},
      {"x2_cells", runs[0][0][0].x2_cells},
      {"nx", runs[0][0][0].nx},
      {"rows", "top and bottom rows are symmetry planes: v = phi = 0 (P), u = 0 (S)"},
      {"receivers", "mean u (P) or v (S) of the lattice points of columns x1 and x2, every step"},
      {"window",
       "0 to (x2 + 1.5 pulse lengths) / c_theory; the echo from the free right end (nx = x2 + 1.25 "
       "pulse lengths) reaches x2 one pulse length later"},
      {"picking",
       "delay = argmax of the discrete cross-correlation of the two receiver signals, refined by a "
       "parabola through the three samples around the maximum; speed = (x2 - x1) / delay"},
      {"dt", "0.9 x the Gershgorin stable limit"}};
  double max_err[n_models] = {};
  for (std::size_t i = 0; i < mats.size(); ++i)
    for (int mo = 0; mo < n_models; ++mo) {
      const WaveRun& s = runs[i][mo][0];
      const WaveRun& p = runs[i][mo][1];
      max_err[mo] = std::max({max_err[mo], std::abs(s.error_percent), std::abs(p.error_percent)});
      const auto& pr = paper[i];
      const bool l = models[mo] == ElementModel::lsma;
      // The paper has numbers for its two models only.
      auto paper_value = [&](const char* lsma_key, const char* cst_key) {
        return models[mo] == ElementModel::opt ? nlohmann::json(nullptr)
                                               : pr[l ? lsma_key : cst_key];
      };
      j["rows"].push_back({{"model", to_string(models[mo])},
                           {"E", mats[i].E},
                           {"nu", mats[i].nu},
                           {"rho", mats[i].rho},
                           {"cs_theory", s.theory},
                           {"cs_measured", s.measured},
                           {"cs_error_percent", s.error_percent},
                           {"cp_theory", p.theory},
                           {"cp_measured", p.measured},
                           {"cp_error_percent", p.error_percent},
                           {"cs_paper", paper_value("cs_lsma", "cs_no_angle")},
                           {"cs_paper_error_percent",
                            paper_value("cs_lsma_error_percent", "cs_no_angle_error_percent")},
                           {"cp_paper", paper_value("cp_lsma", "cp_no_angle")},
                           {"cp_paper_error_percent",
                            paper_value("cp_lsma_error_percent", "cp_no_angle_error_percent")},
                           {"spacing", g.spacing},
                           {"pulse_cells", g.pulse_cells},
                           {"cs_pulse_wavelength", g.pulse_cells * g.spacing},
                           {"cp_pulse_wavelength", g.pulse_cells * g.spacing},
                           {"cs_pulse_duration", g.pulse_cells * g.spacing / s.theory},
                           {"cp_pulse_duration", g.pulse_cells * g.spacing / p.theory},
                           {"nx", p.nx},
                           {"nodes", p.nodes},
                           {"springs", p.springs},
                           {"cs_dt", s.dt},
                           {"cp_dt", p.dt},
                           {"cs_courant", s.courant},
                           {"cp_courant", p.courant},
                           {"cs_steps", s.steps},
                           {"cp_steps", p.steps}});
    }
  j["max_error_percent"] = {{"lsma", max_err[0]}, {"cst", max_err[1]}, {"opt", max_err[2]}};
  for (int c = 0; c < n_conv; ++c)
    for (int mo = 0; mo < n_models; ++mo)
      for (int ty = 0; ty < 2; ++ty) {
        const WaveRun& r = conv[c][mo][ty];
        j["convergence"].push_back({{"model", to_string(models[mo])},
                                    {"wave", to_string(r.type)},
                                    {"E", mats[0].E},
                                    {"nu", mats[0].nu},
                                    {"rho", mats[0].rho},
                                    {"pulse_cells", conv_l[c]},
                                    {"nx", r.nx},
                                    {"x1_cells", r.x1_cells},
                                    {"x2_cells", r.x2_cells},
                                    {"theory", r.theory},
                                    {"measured", r.measured},
                                    {"error_percent", r.error_percent}});
      }
  j["dispersion"] = {
      {"method",
       "Bloch analysis of the periodic strip (period 2 cells, lattice springs and lumped "
       "masses; ratio: semi-discrete, ratio_discrete: with the run's Beeman dt); points: "
       "4-cycle Hann tone bursts, phase of the carrier frequency at the two receivers"},
      {"pulse_cells", g.pulse_cells},
      {"curves", curves},
      {"points", points},
      {"at_pulse", at_pulse}};

  // waves.md
  std::string md = "## Wave speeds, plane strain (paper §6.3, Table 2)\n\n";
  md += "Time-domain simulation of a pulse in a strip of " + std::to_string(runs[0][0][0].nx) +
        " x " + std::to_string(g.ny) + " square cells (h = " + fmt("%g", g.spacing * 1e3) +
        " mm, alternating diagonals, thickness 1 m); top and bottom rows are symmetry planes (v = "
        "phi = 0 for P, "
        "u = 0 for S), so the lattice's plane wave is the exact solution. The left column follows "
        "d(t) = A sin^4(pi t/tau), u for P and v for S, with tau = " +
        std::to_string(g.pulse_cells) + " h / c (pulse length " + std::to_string(g.pulse_cells) +
        " spacings). Receivers: the mean u (P) or v (S) "
        "of the columns x1 = " +
        std::to_string(runs[0][0][0].x1_cells) +
        " h and x2 = " + std::to_string(runs[0][0][0].x2_cells) +
        " h. Arrival: the delay maximising the cross-correlation of the two "
        "signals (parabolic refinement); speed = (x2 - x1) / delay. dt = 0.9 x the stable limit. "
        "Details: "
        "docs/waves.md.\n\n";
  for (int ty : {0, 1}) {
    const char* name = ty == 0 ? "C_S" : "C_P";
    const char* key = ty == 0 ? "cs" : "cp";
    md += std::string(name) + " [m/s] (error %):\n\n";
    md +=
        "| E [GPa] | nu | rho [kg/m^3] | theory | paper LSMA | lsma | paper without angle spring | "
        "cst | opt |\n";
    md += "|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < mats.size(); ++i) {
      const auto& pr = paper[i];
      const WaveRun& a = runs[i][0][ty];
      const WaveRun& b = runs[i][1][ty];
      const WaveRun& o = runs[i][2][ty];
      const std::string k(key);
      md += "| " + fmt("%g", mats[i].E / 1e9) + " | " + fmt("%g", mats[i].nu) + " | " +
            fmt("%g", mats[i].rho) + " | " + fmt("%.2f", a.theory) + " | " +
            fmt("%.2f", pr[k + "_lsma"].get<double>()) + " (" +
            fmt("%.2f", pr[k + "_lsma_error_percent"].get<double>()) + ") | " +
            fmt("%.2f", a.measured) + " (" + fmt("%+.3f", a.error_percent) + ") | " +
            fmt("%.2f", pr[k + "_no_angle"].get<double>()) + " (" +
            fmt("%.2f", pr[k + "_no_angle_error_percent"].get<double>()) + ") | " +
            fmt("%.2f", b.measured) + " (" + fmt("%+.3f", b.error_percent) + ") | " +
            fmt("%.2f", o.measured) + " (" + fmt("%+.3f", o.error_percent) + ") |\n";
    }
    md += "\n";
  }
  md += "Largest |error|: lsma " + fmt("%.3f", max_err[0]) + " %, cst " + fmt("%.3f", max_err[1]) +
        " %, opt " + fmt("%.3f", max_err[2]) +
        " % (paper: 2.87 % LSMA, 4.16 % without angle spring). The paper's errors are unsigned; "
        "ours are "
        "signed (measured - theory).\n\n";
  md +=
      "The measured speeds against the lattice's own dispersion at the pulse length (Bloch "
      "analysis, phase "
      "velocity / theory, with the run's dt):\n\n";
  md +=
      "| model | E [GPa] | wave | Courant c dt/h | Bloch, semi-discrete | Bloch, with dt | "
      "measured |\n";
  md += "|---|---|---|---|---|---|---|\n";
  for (const auto& a : at_pulse) {
    const std::size_t i = a["material"].get<std::size_t>();
    int mo = 0;
    while (to_string(models[mo]) != a["model"].get<std::string>()) ++mo;
    const WaveRun& r = runs[i][mo][a["wave"] == "P"];
    md += "| " + a["model"].get<std::string>() + " | " + fmt("%g", mats[i].E / 1e9) + " | " +
          a["wave"].get<std::string>() + " | " + fmt("%.3f", r.courant) + " | " +
          fmt("%.5f", a["bloch_ratio"].get<double>()) + " | " +
          fmt("%.5f", a["bloch_ratio_discrete"].get<double>()) + " | " +
          fmt("%.5f", a["measured_ratio"].get<double>()) + " |\n";
  }
  md += "\nPulse length and error (E = " + fmt("%g", mats[0].E / 1e9) +
        " GPa, nu = " + fmt("%g", mats[0].nu) +
        "; the strip, receivers and window scale with the pulse length), error % of the measured "
        "speed:\n\n";
  md +=
      "| pulse length / h | lsma C_S | lsma C_P | cst C_S | cst C_P | opt C_S | opt C_P |\n"
      "|---|---|---|---|---|---|---|\n";
  for (int c = 0; c < n_conv; ++c) {
    md += "| " + std::to_string(conv_l[c]) + " |";
    for (int mo = 0; mo < n_models; ++mo)
      for (int ty = 0; ty < 2; ++ty)
        md.append(" ").append(fmt("%+.3f", conv[c][mo][ty].error_percent)).append(" |");
    md += "\n";
  }
  md +=
      "\nDispersion (phase velocity / theory against wavelength / spacing, every model, P and S): "
      "waves_dispersion.png, drawn by scripts/plot_waves.py from the \"dispersion\" section of "
      "waves.json.\n";
  return {"waves", j.dump(2) + "\n", md, {}};
}

std::string waves_after_write(const std::string& dir) {
  return run_plot_script("plot_waves.py", dir, "waves_dispersion.png");
}

}  // namespace lsma

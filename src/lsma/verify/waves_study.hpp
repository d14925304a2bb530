// The paper's wave case (§6.3, Table 2, docs/model.md §9): P- and S-wave speeds of the lattice,
// plane strain, measured by time-domain simulation of a pulse in a long strip and compared
// with the continuum speeds; plus the lattice's dispersion (Bloch analysis of the periodic
// strip and time-domain tone bursts). Geometry, pulse, receivers and picking: docs/waves.md.
// Every strip is the committed deck of its wave (examples/waves/wave_p.toml, wave_s.toml: the
// mesh, the symmetry rows, the driven column, the receiver sets) with the model, material,
// size, receivers, drive samples and end time of the run set on the parsed deck, and runs
// through build_problem and run_dynamic as `lsma run` does.
#pragma once

#include <string>
#include <vector>

#include "lsma/fem/element_model.hpp"
#include "lsma/verify/cantilever_study.hpp"

namespace lsma {

enum class WaveType { p, s };
std::string to_string(WaveType w);

struct WaveMaterial {
  double E = 0, nu = 0, rho = 0;  // [Pa], [-], [kg/m^3]
};

/// Plane-strain continuum speeds: C_P = sqrt(E(1-nu)/(rho(1+nu)(1-2nu))), C_S = sqrt(E/(2 rho
/// (1+nu))).
double theory_speed(const WaveMaterial& m, WaveType w);

/// The strip and the pulse, in lattice spacings h (all positions are whole cells).
/// The strip is nx x ny square cells with alternating diagonals; its top and bottom rows are
/// symmetry planes ("rollers": v = phi = 0 for P, u = 0 for S), so that the plane wave of
/// the unbounded lattice is the exact solution. The left column follows the pulse
/// d(t) = amplitude sin^4(pi t / tau) (u for P, v for S), tau = pulse_cells h / c_theory;
/// the right end is free. Receivers: the mean u (P) or v (S) of the lattice points of the
/// columns x1 and x2 = x1 + separation, recorded every step until the pulse has passed x2
/// (and before the echo from the right end arrives there).
struct WaveGeometry {
  double spacing = 1e-3;           // h [m]
  int ny = 2;                      // cells across the strip
  int pulse_cells = 80;            // pulse length c tau in spacings (its "wavelength")
  double x1_pulses = 1.0;          // first receiver, in pulse lengths from the driven end
  double separation_pulses = 4.0;  // x2 - x1, in pulse lengths
  double dt_safety = 0.9;          // dt = dt_safety * the Gershgorin stable limit
};

struct WaveRun {
  ElementModel model = ElementModel::lsma;
  WaveMaterial material;
  WaveType type = WaveType::p;
  WaveGeometry geometry;
  int nx = 0, nodes = 0, springs = 0, steps = 0;
  int x1_cells = 0, x2_cells = 0;
  double dt = 0, courant = 0;  // courant = c_theory dt / h
  double theory = 0, measured = 0,
         error_percent = 0;  // [m/s], [m/s], 100 (measured - theory) / theory
  double delay = 0;          // picked delay between the receivers [s]
};

/// One pulse run: the speed is (x2 - x1) / delay, the delay from the cross-correlation of
/// the two receiver signals (maximum refined by a parabola).
WaveRun run_wave_pulse(ElementModel model, const WaveMaterial& m, WaveType w,
                       const WaveGeometry& g = {});

struct DispersionPoint {
  double wavelength_cells = 0;  // lambda / h
  double phase_velocity = 0;    // [m/s]
  double ratio = 0;             // phase velocity / theory speed
  double dt = 0;                // time step of the run [s] (tone bursts; 0 for Bloch)
};

/// Bloch analysis of the periodic strip (period 2 cells along x, the lattice's own springs
/// and lumped masses of a 4-cell strip of the same deck, the same symmetry rows as the pulse
/// runs, K(k) from for_each_stiffness_entry with a Bloch phase per entry): for each wavelength the
/// generalized Hermitian eigenproblem K(k) d = omega^2 M d, the branch that projects best
/// on the plane wave u (P) or v (S), phase velocity omega / k. With dt > 0 the frequency of
/// the Verlet/Beeman time stepping, 2/dt asin(omega dt / 2), is used instead (fully discrete).
/// inertia_scale multiplies the lattice's rotational inertia (1: the model's own; other
/// values only to show how much the phi inertia matters, docs/waves.md).
std::vector<DispersionPoint> bloch_dispersion(ElementModel model, const WaveMaterial& m, WaveType w,
                                              double spacing, int ny,
                                              const std::vector<double>& wavelengths_cells,
                                              double dt = 0.0, double inertia_scale = 1.0);

/// A time-domain point of the dispersion: a Hann-windowed tone burst of n_cycles at the
/// frequency whose continuum wavelength is wavelength_cells h; the phase velocity from the
/// phase of that frequency at two receivers 2 burst lengths apart (the whole number of
/// periods: the one nearest the continuum delay, right while the phase velocity is within
/// 1 / (4 n_cycles) of the continuum speed). Returns the measured wavelength, phase velocity
/// and ratio, and the run's dt.
DispersionPoint tone_burst_point(ElementModel model, const WaveMaterial& m, WaveType w,
                                 double wavelength_cells, int n_cycles = 4, double spacing = 1e-3,
                                 int ny = 2);

/// The four materials of Table 2, both models, P and S; dispersion curves and points;
/// waves.json, waves.md, and (after writing) waves_dispersion.png via scripts/plot_waves.py.
StudyReport waves_study();

/// Draws DIR/waves_dispersion.png from DIR/waves.json with scripts/plot_waves.py (python3 +
/// matplotlib); returns "" or the one line saying why the figure was not made.
std::string waves_after_write(const std::string& dir);

}  // namespace lsma

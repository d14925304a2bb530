// The input deck: a TOML file turned into plain structs, with every default resolved and
// the position of every value kept, so that checks that need the mesh (an unknown group
// name, an empty node set) can still point at the line of the deck. The full key reference
// is docs/deck.md. The deck reader knows no solver: io/ includes only core/ (errors and the
// vocabulary of names, core/vocabulary.hpp) and itself (scripts/check_io_includes.sh).
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lsma/core/error.hpp"
#include "lsma/core/vocabulary.hpp"
#include "lsma/io/deck_section.hpp"

namespace lsma {

// Each struct is one section of the deck and owns its defaults (the member initialisers);
// its keys, ranges and docs are the section's key table in deck.cpp. The structs are the
// deck's own: run/problem.cpp turns them into the mesh, material and history types.

/// [[material]]. name defaults to the region name or "material<k>".
struct MaterialSpec {
  std::string name;
  std::string region;  // mesh region it applies to; "" = every region not named
  double E = 0.0;      // [Pa]
  double nu = 0.0;
  double density = 0.0;              // [kg/m^3]
  double critical_strain = 0.0;      // tensile strain at which its springs break; 0 = never
  double tensile_strength = 0.0;     // [Pa] softening onset of its triangles; 0 = no softening
  double fracture_energy = 0.0;      // [J/m^2] dissipated per unit crack area when softening
  RateLaw rate_law = RateLaw::none;  // dynamic increase of tensile_strength (dynamics only)
  SofteningMeasure equivalent_strain = SofteningMeasure::principal_strain;  // drives softening
  SourcePos pos;           // the [[material]] table
  SourcePos rate_law_pos;  // its rate_law key, when given
};

/// [mesh] kind = "rectangle": nx x ny cells from (x0, y0), lx x ly.
struct RectangleMeshSpec {
  double x0 = 0.0, y0 = 0.0;  // lower-left corner [m]
  double lx = 1.0, ly = 1.0;  // side lengths [m]
  int nx = 1, ny = 1;         // cells along x and y
  DiagonalPattern diagonal = DiagonalPattern::alternating;
};

struct MeshSpec {
  using Kind = MeshKind;
  Kind kind = Kind::rectangle;
  RectangleMeshSpec rectangle;          // kind == rectangle
  std::string count_reading = "cells";  // how the counts were given: "points" or "cells"
  std::string file;                     // kind == gmsh: path as resolved against the deck's folder
  // The whole scene turned by `rotate` degrees (a multiple of 90, so that boxes stay boxes and
  // the turn is exact) about rotate_about: the mesh, the box and point selectors, the stop
  // boxes and the directions of supports, loads and motions (run/problem.cpp). Probes keep
  // reading the global axes.
  double rotate = 0.0;                   // [degrees]
  std::array<double, 2> rotate_about{};  // [m]
  SourcePos pos;                         // the [mesh] table
  SourcePos file_pos;                    // the 'file' value
};

struct NodeSetSpec {
  using Kind = SetKind;
  Kind kind = Kind::group;
  std::string name;
  std::string group;              // kind == group
  std::array<double, 4> box{};    // kind == box: xmin, ymin, xmax, ymax [m]
  std::array<double, 2> point{};  // kind == nearest: x, y [m]
  SourcePos pos;                  // the selector's value
};

/// A reference by name to a node set: a [sets] entry or a group of the mesh.
struct SetRef {
  std::string name;
  SourcePos pos;
};

struct SupportSpec {
  SetRef set;
  std::array<std::optional<double>, 3> value;  // prescribed u [m], v [m], phi [rad]
};

/// time = { kind = ... }: the shape of a load's or motion's history (bc/time_function.hpp).
struct TimeFunctionSpec {
  TimeFunctionKind kind = TimeFunctionKind::constant;
  double t0 = 0.0, t1 = 0.0;          // ramp, step [s]
  std::vector<double> times, values;  // table
};

struct LoadSpec {
  using Kind = LoadKind;
  Kind kind = Kind::total;
  SetRef set;
  double fx = 0.0, fy = 0.0, moment = 0.0;  // total/nodal: [N], [N], [N m]
  double tx = 0.0, ty = 0.0;                // traction [Pa]
  double q = 0.0;      // follower: [N/m] per unit reference edge length, along the current normal
  SourcePos type_pos;  // the 'type' value (or the table), for refusals
  TimeFunctionSpec time;  // dynamic analyses scale the load by time(t)
};

/// A DOF of a node set driven by a history in a dynamic analysis ([[motion]]).
struct MotionSpec {
  using Kind = MotionKind;
  SetRef set;
  Dof dof = Dof::u;
  Kind kind = Kind::velocity;
  double value = 0.0;  // amplitude [m, rad, m/s or rad/s]
  TimeFunctionSpec time;
  SourcePos pos;  // the [[motion]] table
};

/// [[wall]]: a rigid wall or platen in penalty contact with the lattice points of a dynamic
/// analysis (bc/rigid_wall.hpp, docs/dynamics.md "Rigid walls"): a half-plane (point, normal)
/// or a segment (from, to; its normal the left normal of from -> to); held, moved by a
/// history (kind, value, time) or free (mass, ground_stiffness, initial_velocity).
struct WallSpec {
  std::string name;
  bool segment = false;
  std::array<double, 2> point{}, normal{};  // half-plane [m]; normal as given (any length > 0)
  std::array<double, 2> from{}, to{};       // segment [m]
  double stiffness = 0.0;  // penalty per unit length of contact [N/m^2]; 0 = the default
  double friction = 0.0;   // Coulomb coefficient
  MotionKind kind = MotionKind::velocity;
  std::array<double, 2> value{};  // amplitude of the history [m/s or m]
  TimeFunctionSpec time;
  double mass = 0.0;                         // [kg]; > 0: a free wall
  double ground_stiffness = 0.0;             // [N/m] free walls: spring to the start position
  std::array<double, 2> initial_velocity{};  // [m/s] free walls
  std::optional<SetRef> set;                 // the points that may touch it (default: all)
  SourcePos pos;                             // the [[wall]] table
};

/// [fracture]: spring breaking in a dynamic analysis (docs/model.md §6, docs/fracture.md). The
/// critical strains are the materials' critical_strain.
struct FractureSpec {
  StrainMeasure measure = StrainMeasure::normal;
  bool bonded_interfaces = true;  // springs between two materials never break
  double weibull_modulus = 0.0;   // 0: uniform strength
  long weibull_seed = 1;
  bool contact = true;  // broken springs resist interpenetration
  SourcePos pos;        // the [fracture] table
};

/// [analysis] keys of type = "static" (the default).
struct StaticSpec {
  // The PETSc solver under mpirun (docs/parallel.md); one process ignores it (sparse LDL^T).
  DistributedSolver distributed_solver = DistributedSolver::direct;
};

/// [analysis] keys of type = "dynamic".
struct DynamicSpec {
  double end_time = 0.0;      // [s], required
  double dt = 0.0;            // [s]; 0 = dt_safety (or 0.9) x the stable limit
  double dt_safety = 0.0;     // dt as a fraction of the stable limit; 0 = not given
  double mass_damping = 0.0;  // alpha [1/s] of f = -alpha m v
  // Where the keys stand (the [analysis] table when absent), for the refusals that need the
  // time step (dynamic_step_count).
  SourcePos end_time_pos, mass_damping_pos;
};

/// [analysis] keys of type = "relaxation".
struct RelaxationSpec {
  double tolerance = 1e-10;         // relative force residual
  long max_iterations = 1'000'000;  // a run not converged by then is a solve error
};

/// [analysis] keys of type = "nonlinear" (docs/large_deformation.md).
struct NonlinearSpec {
  long load_steps = 10;  // equal load-factor steps to the full load
  NonlinearForces forces = NonlinearForces::element;
  double tolerance = 1e-10;  // relative force residual of each Newton solve
  long max_iterations = 25;  // Newton iterations per solve before the step is halved
};

/// [analysis] keys of type = "sequentially_linear" (docs/fracture.md §6).
struct SequentiallyLinearSpec {
  double saw_tooth_ratio = 1.2;  // each tooth leaves 1/a of a triangle's stiffness
  long max_events = 100000;      // events before the analysis ends
};

struct AnalysisSpec {
  using Kind = AnalysisType;
  using Forces = NonlinearForces;
  Kind kind = Kind::static_solve;
  StaticSpec static_solve;
  DynamicSpec dynamic;
  RelaxationSpec relaxation;
  NonlinearSpec nonlinear;
  SequentiallyLinearSpec sequentially_linear;
  SourcePos pos;  // the [analysis] table (or the dt value), for run-time refusals
};

/// Which criterion a [[stop]] table gives (exactly one per table).
enum class StopCriterion { break_in, broken_at_least, probe_peak, at_time };

/// [[stop]]: a rule that ends a dynamic run before end_time (docs/deck.md):
///   break_in         a spring breaks with its reference midpoint in the box (closed);
///   broken_at_least  the springs broken by their strain (breaks.csv mode normal or principal,
///                    not the released ones) number at least N;
///   probe_peak       at a row of timeseries.csv, |probe| < f max|probe| over the rows so far,
///                    at rows_below consecutive rows;
///   at_time          the time has reached at_time.
struct StopSpec {
  using Criterion = StopCriterion;
  Criterion criterion = Criterion::break_in;
  std::string name;                     // label in summary.json (default "stop<k>")
  std::array<double, 4> box{};          // break_in: xmin, ymin, xmax, ymax [m]
  long broken_at_least = 1;             // broken_at_least: N >= 1
  std::string probe;                    // probe_peak: the [[probe]] it reads ...
  std::size_t probe_index = 0;          // ... its index in Deck::probes
  double below_fraction_of_peak = 0.0;  // probe_peak: f in (0, 1), required
  long rows_below = 1;                  // probe_peak: consecutive rows below f x peak
  double at_time = 0.0;                 // at_time [s]
  SourcePos pos;                        // the criterion's value
};

struct ProbeSpec {
  using Quantity = ProbeQuantity;
  using Stat = ProbeStat;
  Quantity quantity = Quantity::v;
  Stat stat = Stat::mean;
  std::string name;
  SetRef set;        // the points evaluated, or (wall probes) empty
  std::string wall;  // a [[wall]]'s name: its reaction or displacement (instead of a set)
  SourcePos wall_pos;
  // Moments (reaction_moment, internal_moment): the point [m] they are taken about, in the
  // deck's frame (turned with the scene); absent: the set's reference centroid.
  std::optional<std::array<double, 2>> about;
};

struct OutputSpec {
  bool vtu = true;
  long vtu_interval = 0;         // dynamic: steps between VTU frames (0: the final state only)
  long csv_interval = 10;        // dynamic: steps between rows of timeseries.csv
  long checkpoint_interval = 0;  // dynamic: steps between checkpoints (0: none; run/checkpoint.hpp)
  VtuFormat vtu_format = VtuFormat::binary;  // the VTU files' arrays: zlib binary or ASCII
  VtuPrecision vtu_precision = VtuPrecision::float32;  // binary: Float32 or (exact) Float64
};

struct Deck {
  std::string path;  // the deck file, for messages ("<built-in>" for code-made decks)
  std::vector<std::string> overrides;  // the --set options applied, as given (echoed in summary)
  std::string title;
  ElementModel model = ElementModel::lsma;
  PlaneState plane = PlaneState::stress;
  double thickness = 1.0;  // [m]
  std::vector<MaterialSpec> materials;
  MeshSpec mesh;
  std::vector<NodeSetSpec> sets;
  std::vector<SupportSpec> supports;
  std::vector<LoadSpec> loads;
  std::vector<ProbeSpec> probes;
  std::vector<MotionSpec> motions;
  std::vector<WallSpec> walls;
  std::vector<StopSpec> stops;
  AnalysisSpec analysis;
  std::optional<FractureSpec> fracture;
  OutputSpec output;

  /// The deck with every default filled in, as echoed into summary.json.
  nlohmann::json resolved() const;
};

/// Reads and checks a deck. Throws InputError "file:line:col: key '...': ..." for TOML
/// syntax errors, unknown keys, wrong types, out-of-range values, missing required keys
/// and references to undefined names that can be checked without the mesh.
///
/// `overrides` are `lsma run --set` options, "section.key=value" with a TOML value, applied in
/// order to the parsed TOML before it is read, as if written in the deck: the same checks
/// hold, and a refusal of an overridden value names the option instead of a line of the file
/// ("--set model.thickness=-1: key 'model.thickness': must be > 0 (got -1)"). The key is a
/// TOML dotted key; the k-th table of an array of tables ([[material]], [[load]], ...) is
/// addressed by its number as the deck's messages count it, from 1: material.2.E = the E of
/// the second [[material]]. A new table of such an array cannot be made by an override.
Deck read_deck(const std::string& path, const std::vector<std::string>& overrides = {});

/// Same, from TOML text (path is used in messages and to resolve relative mesh files).
Deck parse_deck(const std::string& toml_text, const std::string& path,
                const std::vector<std::string>& overrides = {});

/// The most steps a dynamic run may take, and the most iterations, load steps or events of the
/// static analyses: far below what a step counter (long) holds, far above any run that ends.
inline constexpr double max_steps = 1e12;

/// Beeman's step with mass damping (the predictor v_p, docs/dynamics.md) is stable only while
/// alpha dt < 3/5: for a mode without stiffness (rigid-body motion, and the limit of the lowest
/// modes) the step's characteristic polynomial, in z per step with c = alpha dt, is
///   z^3 + (11 c / 6 - 1) z^2 - (7 c / 6) z + c / 3,
/// whose value at z = -1 is 10 c / 3 - 2: a root leaves the unit circle through -1 at c = 3/5.
/// Stiff modes lower the bound further (to 0 as omega dt reaches 2); the runaway guard
/// (run/run_guard.hpp) stops such runs.
inline constexpr double max_damping_dt = 0.6;

/// The number of steps of a dynamic analysis with time step dt, ceil(end_time / dt) (a last
/// partial step counts whole), after the checks that need dt: end_time / dt <= max_steps
/// (refused naming analysis.end_time) and mass_damping x dt < max_damping_dt (refused naming
/// analysis.mass_damping). Throws InputError at the key's position. The deck reader calls it
/// when the deck gives dt; the dynamic run calls it with the dt it derives from the stable
/// limit (dt_safety).
long dynamic_step_count(const AnalysisSpec& analysis, double dt);

/// A [[stop]] rule as the resolved deck echoes it: its name and its criterion's keys.
nlohmann::json stop_json(const StopSpec& s);

/// The key tables of every section, for the check that docs/deck.md documents each key.
std::vector<DeckSection> deck_sections();

}  // namespace lsma

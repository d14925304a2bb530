// The input deck: a TOML file turned into plain structs, with every default resolved and
// the position of every value kept, so that checks that need the mesh (an unknown group
// name, an empty node set) can still point at the line of the deck. The full key reference
// is docs/deck.md. The deck reader knows no solver.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lsma/bc/time_function.hpp"
#include "lsma/core/error.hpp"
#include "lsma/fem/element_model.hpp"
#include "lsma/fem/material.hpp"
#include "lsma/fracture/break_pass.hpp"
#include "lsma/mesh/structured_mesh.hpp"

namespace lsma {

struct MaterialSpec {
  Material material;   // name defaults to the region name or "material<k>"
  std::string region;  // mesh region it applies to; "" = every region not named
  SourcePos pos;       // the [[material]] table
};

struct MeshSpec {
  enum class Kind { rectangle, gmsh } kind = Kind::rectangle;
  RectangleSpec rectangle;              // kind == rectangle
  std::string count_reading = "cells";  // how the counts were given: "points" or "cells"
  std::string file;                     // kind == gmsh: path as resolved against the deck's folder
  SourcePos pos;                        // the [mesh] table
  SourcePos file_pos;                   // the 'file' value
};

struct NodeSetSpec {
  enum class Kind { group, box, nearest } kind = Kind::group;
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

struct LoadSpec {
  enum class Kind { total, nodal, traction, follower } kind = Kind::total;
  SetRef set;
  double fx = 0.0, fy = 0.0, moment = 0.0;  // total/nodal: [N], [N], [N m]
  double tx = 0.0, ty = 0.0;                // traction [Pa]
  double q =
      0.0;  // follower: [N/m] per unit reference edge length, along the current outward normal
  SourcePos type_pos;  // the 'type' value (or the table), for refusals
  TimeFunction time;   // dynamic analyses scale the load by time(t)
};

/// A DOF of a node set driven by a history in a dynamic analysis ([[motion]]).
struct MotionSpec {
  SetRef set;
  int dof = 0;  // 0 u, 1 v, 2 phi
  enum class Kind { displacement, velocity } kind = Kind::velocity;
  double value = 0.0;  // amplitude [m, rad, m/s or rad/s]
  TimeFunction time;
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

struct AnalysisSpec {
  enum class Kind { static_solve, dynamic, relaxation, nonlinear } kind = Kind::static_solve;
  /// nonlinear: the objective spring forces Newton uses (docs/large_deformation.md).
  enum class Forces { element, node_frame } forces = Forces::element;
  long load_steps = 10;             // nonlinear: equal load-factor steps to the full load
  double end_time = 0.0;            // dynamic [s]
  double dt = 0.0;                  // dynamic [s]; 0 = 0.9 x the stable limit
  double mass_damping = 0.0;        // dynamic: alpha [1/s] of f = -alpha m v
  double tolerance = 1e-10;         // relaxation, nonlinear: relative force residual
  long max_iterations = 1'000'000;  // relaxation; nonlinear: per Newton solve (default 25)
  SourcePos pos;                    // the [analysis] table (or the dt value), for run-time refusals
};

struct ProbeSpec {
  enum class Quantity { u, v, phi, section_rotation } quantity = Quantity::v;
  enum class Stat { mean, min, max } stat = Stat::mean;
  std::string name;
  SetRef set;
};

struct OutputSpec {
  bool vtu = true;
  long vtu_interval = 0;   // dynamic: steps between VTU frames (0: the final state only)
  long csv_interval = 10;  // dynamic: steps between rows of timeseries.csv
};

struct Deck {
  std::string path;  // the deck file, for messages ("<built-in>" for code-made decks)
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
  AnalysisSpec analysis;
  std::optional<FractureSpec> fracture;
  OutputSpec output;

  /// The deck with every default filled in, as echoed into summary.json.
  nlohmann::json resolved() const;
};

/// Reads and checks a deck. Throws InputError "file:line:col: key '...': ..." for TOML
/// syntax errors, unknown keys, wrong types, out-of-range values, missing required keys
/// and references to undefined names that can be checked without the mesh.
Deck read_deck(const std::string& path);

/// Same, from TOML text (path is used in messages and to resolve relative mesh files).
Deck parse_deck(const std::string& toml_text, const std::string& path);

std::string to_string(ProbeSpec::Quantity q);
std::string to_string(ProbeSpec::Stat s);
std::string to_string(LoadSpec::Kind k);
std::string to_string(AnalysisSpec::Kind k);
std::string to_string(AnalysisSpec::Forces f);
nlohmann::json to_json(const TimeFunction& f);

}  // namespace lsma

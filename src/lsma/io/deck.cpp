#include "lsma/io/deck.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "lsma/io/key_table.hpp"
#include "lsma/io/toml_reader.hpp"
#include "lsma/io/utf8.hpp"

namespace lsma {

namespace {

constexpr long long max_lattice_points = 50'000'000;  // keeps ids in int and memory sane

// --- the key tables, one per section (docs/deck.md explains each key at length) -----------

const std::vector<Key<Deck>>& top_keys() {
  static const std::vector<Key<Deck>> k = {
      {"title", &Deck::title, "free text, echoed into summary.json"},
      {"model", {}, "[model]: element, plane state, thickness"},
      {"material", {}, "[[material]]: one per region, or a default"},
      {"mesh", {}, "[mesh]: a generated rectangle or a Gmsh file"},
      {"sets", {}, "[sets.NAME]: named node sets"},
      {"support", {}, "[[support]]: prescribed DOFs"},
      {"load", {}, "[[load]]: forces, tractions, follower loads"},
      {"probe", {}, "[[probe]]: numbers reported in summary.json"},
      {"motion", {}, "[[motion]]: driven DOFs of a dynamic analysis"},
      {"wall", {}, "[[wall]]: rigid walls and platens in contact (dynamic analysis)"},
      {"stop", {}, "[[stop]]: rules that end a dynamic analysis early"},
      {"analysis", {}, "[analysis]: which analysis, and its settings"},
      {"fracture", {}, "[fracture]: spring breaking"},
      {"output", {}, "[output]: which files are written"},
  };
  return k;
}

const std::vector<Key<Deck>>& model_keys() {
  static const std::vector<Key<Deck>> k = {
      {"element", &Deck::model, "element the springs are mapped from"},
      {"plane", &Deck::plane, "plane state of the elasticity matrix; decides the admissible nu"},
      {"thickness", &Deck::thickness, "out-of-plane thickness [m]", {}, false, above(0)},
  };
  return k;
}

const std::vector<Key<MaterialSpec>>& material_keys() {
  static const std::vector<Key<MaterialSpec>> k = {
      {"name", &MaterialSpec::name, "label in summary.json (default: the region, or material<k>)"},
      {"region", &MaterialSpec::region, "mesh region it applies to (absent: the default)"},
      {"E", &MaterialSpec::E, "Young's modulus [Pa]", {}, true, above(0)},
      // The bound depends on the plane state: checked by hand in read_materials.
      {"nu", &MaterialSpec::nu, "Poisson's ratio", {}, true},
      {"density", &MaterialSpec::density, "mass density [kg/m^3]", {}, false, at_least(0)},
      {"critical_strain",
       &MaterialSpec::critical_strain,
       "tensile strain at which its springs break",
       {},
       false,
       at_least(0),
       "0: the material never breaks"},
      {"tensile_strength",
       &MaterialSpec::tensile_strength,
       "tensile strength f_t [Pa] at which its triangles start to soften",
       {},
       false,
       at_least(0),
       "0: no softening; give it with fracture_energy"},
      {"fracture_energy",
       &MaterialSpec::fracture_energy,
       "fracture energy G_F [J/m^2] its triangles dissipate per unit crack area",
       {},
       false,
       at_least(0),
       "0: no softening; give it with tensile_strength"},
      {"equivalent_strain", &MaterialSpec::equivalent_strain,
       "the strain whose history drives the softening: the largest principal strain, or the "
       "largest principal effective stress over E (Rankine)"},
      {"rate_law", &MaterialSpec::rate_law,
       "dynamic increase of tensile_strength with the strain rate (fib Model Code 2010; "
       "dynamic analyses only)"},
  };
  return k;
}

const std::vector<Key<MeshSpec>>& mesh_keys() {
  static const std::vector<Key<MeshSpec>> k = {
      {"kind", &MeshSpec::kind, "a generated rectangle or a Gmsh file", {}, true},
      {"file", {}, "Gmsh .msh file, relative to the deck's folder", "gmsh"},
      {"size", {}, "side lengths [lx, ly] [m], both > 0", "rectangle"},
      {"origin", {}, "lower-left corner [x0, y0] [m]", "rectangle"},
      {"cells", {}, "cells along x and y (or 'points')", "rectangle"},
      {"points", {}, "lattice points along x and y (or 'cells')", "rectangle"},
      {"diagonal", {}, "how each cell is cut", "rectangle"},
      {"rotate", &MeshSpec::rotate, "turn the whole scene by this many degrees (a multiple of 90)"},
      {"rotate_about", {}, "the point [x, y] [m] the scene turns about"},
  };
  return k;
}

const std::vector<Key<NodeSetSpec>>& set_keys() {
  static const std::vector<Key<NodeSetSpec>> k = {
      {"group", {}, "the points of a mesh group"},
      {"box", {}, "the points in [xmin, ymin, xmax, ymax] [m]"},
      {"nearest", {}, "the one point nearest to [x, y] [m]"},
  };
  return k;
}

const std::vector<Key<SupportSpec>>& support_keys() {
  static const std::vector<Key<SupportSpec>> k = {
      {"set", {}, "points supported"},
      {"fix", {}, "DOFs held at 0"},
      {"u", {}, "prescribed displacement in x [m]"},
      {"v", {}, "prescribed displacement in y [m]"},
      {"phi", {}, "prescribed rotation [rad]"},
  };
  return k;
}

const std::vector<Key<LoadSpec>>& load_keys() {
  static const std::vector<Key<LoadSpec>> k = {
      {"set", {}, "points loaded"},
      {"type", &LoadSpec::kind, "how the load is applied"},
      {"fx", &LoadSpec::fx, "force in x [N]", "total nodal"},
      {"fy", &LoadSpec::fy, "force in y [N]", "total nodal"},
      {"moment", &LoadSpec::moment, "moment about z [N m]", "total nodal"},
      {"tx", &LoadSpec::tx, "traction in x [Pa]", "traction"},
      {"ty", &LoadSpec::ty, "traction in y [Pa]", "traction"},
      {"q", &LoadSpec::q, "line load along the current outward normal [N/m]", "follower", true},
      {"time", {}, "time function scaling the load in a dynamic analysis"},
  };
  return k;
}

const std::vector<Key<TimeFunctionSpec>>& time_keys() {
  static const std::vector<Key<TimeFunctionSpec>> k = {
      {"kind", &TimeFunctionSpec::kind, "the shape of the history", {}, true},
      {"t0", &TimeFunctionSpec::t0, "start [s]", "ramp step"},
      {"t1", &TimeFunctionSpec::t1, "end of the ramp [s], > t0", "ramp", true},
      {"times", {}, "strictly increasing times [s]", "table"},
      {"values", {}, "one value per time", "table"},
  };
  return k;
}

const std::vector<Key<MotionSpec>>& motion_keys() {
  static const std::vector<Key<MotionSpec>> k = {
      {"set", {}, "points driven"},
      {"dof", &MotionSpec::dof, "the DOF driven", {}, true},
      {"kind", &MotionSpec::kind, "whether the history gives the velocity or the displacement"},
      {"value", &MotionSpec::value, "amplitude [m/s, rad/s, m or rad]", {}, true},
      {"time", {}, "time function: the shape of the history"},
  };
  return k;
}

const std::vector<Key<WallSpec>>& wall_keys() {
  static const std::vector<Key<WallSpec>> k = {
      {"name",
       &WallSpec::name,
       "label of its probes and in summary.json; non-empty, unique",
       {},
       true},
      {"point", {}, "half-plane: a point [x, y] [m] of its face"},
      {"normal", {}, "half-plane: its outward normal [nx, ny] (towards the body; not zero)"},
      {"from", {}, "segment: first end [x, y] [m]"},
      {"to", {}, "segment: second end [x, y] [m]; the normal is the left normal of from -> to"},
      {"stiffness",
       &WallSpec::stiffness,
       "penalty per unit length of contact [N/m^2] (default 10 E t / h)",
       {},
       false,
       above(0),
       "omit it for the default 10 E t / h"},
      {"friction", &WallSpec::friction, "Coulomb friction coefficient", {}, false, at_least(0)},
      {"kind", &WallSpec::kind, "whether the history gives the wall's velocity or displacement"},
      {"value", {}, "amplitude [vx, vy] [m/s] or [dx, dy] [m] of the history"},
      {"time", {}, "time function: the shape of the history"},
      {"mass", &WallSpec::mass, "free wall: its mass [kg]", {}, false, above(0)},
      {"ground_stiffness",
       &WallSpec::ground_stiffness,
       "free wall: spring to its start position [N/m]",
       {},
       false,
       at_least(0)},
      {"initial_velocity", {}, "free wall: its velocity [vx, vy] [m/s] at t = 0"},
      {"set", {}, "points that may touch it (default: every boundary point)"},
  };
  return k;
}

const std::vector<Key<StopSpec>>& stop_keys() {
  static const std::vector<Key<StopSpec>> k = {
      {"name", &StopSpec::name, "label in summary.json (default stop<k>)"},
      {"break_in",
       {},
       "stop when a spring breaks with its midpoint in [xmin, ymin, xmax, ymax] [m]"},
      {"broken_at_least",
       &StopSpec::broken_at_least,
       "stop when this many springs have broken by their strain",
       {},
       false,
       at_least(1)},
      {"probe", &StopSpec::probe, "stop when this probe falls below a fraction of its peak"},
      {"below_fraction_of_peak",
       &StopSpec::below_fraction_of_peak,
       "with probe: the fraction f of the peak |value|",
       {},
       false,
       {0, 1, true, true}},
      {"rows_below",
       &StopSpec::rows_below,
       "with probe: consecutive rows of timeseries.csv below f x peak",
       {},
       false,
       at_least(1)},
      {"at_time", &StopSpec::at_time, "stop once the time reaches this [s]", {}, false, above(0)},
  };
  return k;
}

const std::vector<Key<ProbeSpec>>& probe_keys() {
  static const std::vector<Key<ProbeSpec>> k = {
      {"name", &ProbeSpec::name, "key in summary.json probes; non-empty, unique", {}, true},
      {"set", {}, "points evaluated"},
      {"wall", {}, "a [[wall]] instead of a set: its reaction_x, reaction_y, u or v"},
      {"quantity",
       &ProbeSpec::quantity,
       "a displacement, the section rotation, or a reaction or internal force summed over the set",
       {},
       true},
      {"stat", &ProbeSpec::stat, "statistic over the set"},
      {"about", {}, "moments: the point [x, y] [m] (default: the set's reference centroid)"},
  };
  return k;
}

const std::vector<Key<AnalysisSpec>>& analysis_keys() {
  static const std::vector<Key<AnalysisSpec>> k = {
      {"type", &AnalysisSpec::kind, "which analysis"},
  };
  return k;
}

const std::vector<Key<StaticSpec>>& static_keys() {
  static const std::vector<Key<StaticSpec>> k = {
      {"distributed_solver", &StaticSpec::distributed_solver,
       "PETSc solver under mpirun: CG with algebraic multigrid, or MUMPS's LU", "static"},
  };
  return k;
}

const std::vector<Key<DynamicSpec>>& dynamic_keys() {
  static const std::vector<Key<DynamicSpec>> k = {
      {"end_time", &DynamicSpec::end_time, "simulated time [s]", "dynamic", true, above(0)},
      {"dt", &DynamicSpec::dt, "time step [s] (default 0.9 x the stable limit)", "dynamic", false,
       above(0), "omit it for 0.9 x the stable limit"},
      {"dt_safety",
       &DynamicSpec::dt_safety,
       "time step as a fraction of the stable limit (instead of dt)",
       "dynamic",
       false,
       {0, 1, true, false},
       "a fraction of the stable limit"},
      {"mass_damping", &DynamicSpec::mass_damping, "alpha [1/s] of the damping force -alpha m v",
       "dynamic", false, at_least(0)},
  };
  return k;
}

const std::vector<Key<RelaxationSpec>>& relaxation_keys() {
  static const std::vector<Key<RelaxationSpec>> k = {
      {"tolerance",
       &RelaxationSpec::tolerance,
       "relative force residual to stop at",
       "relaxation",
       false,
       {0, 1, true, true}},
      {"max_iterations",
       &RelaxationSpec::max_iterations,
       "iterations before a solve error",
       "relaxation",
       false,
       {1, max_steps}},
  };
  return k;
}

const std::vector<Key<NonlinearSpec>>& nonlinear_keys() {
  static const std::vector<Key<NonlinearSpec>> k = {
      {"load_steps",
       &NonlinearSpec::load_steps,
       "equal load-factor steps to the full load",
       "nonlinear",
       false,
       {1, max_steps}},
      {"forces", &NonlinearSpec::forces, "the objective spring forces Newton uses", "nonlinear"},
      {"tolerance",
       &NonlinearSpec::tolerance,
       "relative residual of each Newton solve",
       "nonlinear",
       false,
       {0, 1, true, true}},
      {"max_iterations",
       &NonlinearSpec::max_iterations,
       "Newton iterations per solve",
       "nonlinear",
       false,
       {1, 100000},
       "Newton iterations per solve"},
  };
  return k;
}

const std::vector<Key<SequentiallyLinearSpec>>& sequentially_linear_keys() {
  static const std::vector<Key<SequentiallyLinearSpec>> k = {
      {"saw_tooth_ratio",
       &SequentiallyLinearSpec::saw_tooth_ratio,
       "a: each tooth of the saw-tooth softening leaves 1/a of a triangle's stiffness",
       "sequentially_linear",
       false,
       {1, 100, true, false},
       "a ratio above 1"},
      {"max_events",
       &SequentiallyLinearSpec::max_events,
       "events before the analysis ends",
       "sequentially_linear",
       false,
       {1, max_steps}},
  };
  return k;
}

std::vector<KeyInfo> analysis_infos() {
  std::vector<KeyInfo> all = key_infos(analysis_keys());
  for (const auto& k : key_infos(static_keys())) all.push_back(k);
  for (const auto& k : key_infos(dynamic_keys())) all.push_back(k);
  for (const auto& k : key_infos(relaxation_keys())) all.push_back(k);
  for (const auto& k : key_infos(nonlinear_keys())) all.push_back(k);
  for (const auto& k : key_infos(sequentially_linear_keys())) all.push_back(k);
  return all;
}

const std::vector<Key<FractureSpec>>& fracture_keys() {
  static const std::vector<Key<FractureSpec>> k = {
      {"measure", &FractureSpec::measure, "strain that must pass the critical strain"},
      {"bonded_interfaces", &FractureSpec::bonded_interfaces,
       "springs between two materials never break"},
      {"weibull_modulus",
       &FractureSpec::weibull_modulus,
       "Weibull modulus of the spring strengths (0: uniform)",
       {},
       false,
       at_least(0),
       "0: every spring of a material has its critical_strain"},
      {"weibull_seed",
       &FractureSpec::weibull_seed,
       "seed of the strength field",
       {},
       false,
       at_least(0)},
      {"contact", &FractureSpec::contact, "broken springs in compression push their ends apart"},
  };
  return k;
}

const std::vector<Key<OutputSpec>>& output_keys() {
  static const std::vector<Key<OutputSpec>> k = {
      {"vtu", &OutputSpec::vtu, "write lattice.vtu (dynamic: frames)"},
      {"vtu_interval",
       &OutputSpec::vtu_interval,
       "dynamic: steps between VTU frames (0: the final state only)",
       {},
       false,
       {0, max_steps}},
      {"csv_interval",
       &OutputSpec::csv_interval,
       "dynamic: steps between rows of timeseries.csv",
       {},
       false,
       {1, max_steps}},
      {"checkpoint_interval",
       &OutputSpec::checkpoint_interval,
       "dynamic: steps between checkpoints, DIR/checkpoint.lsma, for lsma run --resume (0: "
       "none; an interrupted run writes one anyway)",
       {},
       false,
       {0, max_steps}},
      {"vtu_format", &OutputSpec::vtu_format,
       "the VTU files' arrays: binary (appended, zlib-compressed) or ascii"},
      {"vtu_precision", &OutputSpec::vtu_precision,
       "binary VTU files: floating-point arrays as float32 (rounded) or float64 (exact)"},
  };
  return k;
}

// --- readers --------------------------------------------------------------------------------

// The value of key named by the vocabulary of E, or nullopt when absent.
template <NamedEnum E>
std::optional<E> read_name(const TomlTable& t, const std::string& key) {
  const auto s = t.string(key);
  if (!s) return std::nullopt;
  const auto v = parse_name<E>(*s);
  if (!v) t.fail(key, "\"" + *s + "\" is not one of " + name_list<E>());
  return v;
}

void read_model(const TomlTable& root, Deck& deck) {
  const auto t = root.table("model");
  if (!t) return;  // all defaults
  read_keys(*t, model_keys(), "", deck);
  finish_section(*t, key_infos(model_keys()), "", "");
}

void read_materials(const TomlTable& root, Deck& deck) {
  const auto list = root.table_array("material");
  if (list.empty())
    throw InputError(root.table_pos(), "missing [[material]]: at least one material is required");
  std::set<std::string> regions;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const TomlTable& t = list[k];
    MaterialSpec m;
    m.pos = t.table_pos();
    read_keys(t, material_keys(), "", m);
    if (!t.has("name")) m.name = m.region.empty() ? "material" + std::to_string(k + 1) : m.region;
    // The bound of fem's poisson_ratio_admissible: D finite and positive definite, and a 3D
    // isotropic solid (nu <= 0.5; strictly below in plane strain, where D is singular there).
    const bool stress = deck.plane == PlaneState::stress;
    if (!(m.nu > -1 && (stress ? m.nu <= 0.5 : m.nu < 0.5)))
      t.fail("nu", "Poisson's ratio " + num(m.nu) + " is outside " +
                       (stress ? "(-1, 0.5] for plane stress" : "(-1, 0.5) for plane strain"));
    // Softening (docs/fracture.md §5): both keys or neither, and not with the brittle law.
    if ((m.tensile_strength > 0) != (m.fracture_energy > 0))
      t.fail(m.tensile_strength > 0 ? "tensile_strength" : "fracture_energy",
             "a softening material needs both tensile_strength and fracture_energy > 0");
    if (t.has("rate_law")) m.rate_law_pos = t.pos("rate_law");
    if (t.has("equivalent_strain") && !(m.tensile_strength > 0))
      t.fail("equivalent_strain",
             "the equivalent strain drives softening: give it with tensile_strength and "
             "fracture_energy");
    if (m.rate_law != RateLaw::none && !(m.tensile_strength > 0))
      t.fail("rate_law",
             "a rate law scales tensile_strength: give it with tensile_strength and "
             "fracture_energy");
    if (m.tensile_strength > 0 && m.critical_strain > 0)
      t.fail("critical_strain",
             "give either critical_strain (brittle springs) or tensile_strength and "
             "fracture_energy (softening triangles), not both");
    if (!regions.insert(m.region).second)
      t.fail(t.has("region") ? "region" : "E",
             m.region.empty()
                 ? "a second material without 'region': only one default material is allowed"
                 : "region \"" + m.region + "\" already has a material");
    finish_section(t, key_infos(material_keys()), "", "");
    deck.materials.push_back(m);
  }
}

void read_mesh(const TomlTable& root, Deck& deck) {
  const auto t = root.table("mesh");
  if (!t) throw InputError(root.table_pos(), "missing [mesh] table");
  MeshSpec& m = deck.mesh;
  m.pos = t->table_pos();
  read_keys(*t, mesh_keys(), "", m);
  if (m.kind == MeshKind::gmsh) {
    const std::string file = t->required_string("file");
    m.file_pos = t->pos("file");
    std::filesystem::path p(file);
    if (p.is_relative() && deck.path != "<built-in>")
      p = std::filesystem::path(deck.path).parent_path() / p;
    m.file = p.lexically_normal().string();
    if (!std::filesystem::is_regular_file(m.file))
      t->fail("file", "mesh file \"" + m.file + "\" does not exist");
  } else {
    auto& r = m.rectangle;
    if (auto o = t->numbers<2>("origin")) {
      r.x0 = (*o)[0];
      r.y0 = (*o)[1];
    }
    const auto size = t->numbers<2>("size");
    if (!size) t->fail("size", "missing ([length_x, length_y] in m)");
    if ((*size)[0] <= 0 || (*size)[1] <= 0) t->fail("size", "lengths must be > 0");
    r.lx = (*size)[0];
    r.ly = (*size)[1];
    const bool has_points = t->has("points"), has_cells = t->has("cells");
    if (has_points == has_cells)
      t->fail(has_points ? "cells" : "points",
              "give exactly one of 'points' (lattice points per side) or 'cells'");
    const std::string key = has_points ? "points" : "cells";
    const auto counts = *t->integers<2>(key);
    const long long lo = has_points ? 2 : 1;
    if (counts[0] < lo || counts[1] < lo) t->fail(key, "counts must be >= " + std::to_string(lo));
    // Each count is bounded first so that the product cannot overflow.
    if (counts[0] > max_lattice_points || counts[1] > max_lattice_points ||
        (counts[0] + 1) * (counts[1] + 1) > max_lattice_points)
      t->fail(key, "more than " + std::to_string(max_lattice_points) + " lattice points");
    r.nx = static_cast<int>(has_points ? counts[0] - 1 : counts[0]);
    r.ny = static_cast<int>(has_points ? counts[1] - 1 : counts[1]);
    m.count_reading = key;
    if (auto d = read_name<DiagonalPattern>(*t, "diagonal")) r.diagonal = *d;
  }
  if (std::fmod(m.rotate, 90.0) != 0.0)
    t->fail("rotate", num(m.rotate) +
                          " is not a multiple of 90 degrees (only quarter turns keep boxes boxes "
                          "and are exact)");
  if (auto c = t->numbers<2>("rotate_about")) m.rotate_about = *c;
  finish_section(*t, key_infos(mesh_keys()), "kind", to_string(m.kind));
}

void read_sets(const TomlTable& root, Deck& deck) {
  const auto t = root.table("sets");
  if (!t) return;
  for (const std::string& name : t->keys()) {
    const auto s = t->table(name);
    NodeSetSpec spec;
    spec.name = name;
    int selectors = 0;
    if (s->has("group")) {
      spec.kind = SetKind::group;
      spec.group = *s->string("group");
      spec.pos = s->pos("group");
      ++selectors;
    }
    if (s->has("box")) {
      spec.kind = SetKind::box;
      spec.box = *s->numbers<4>("box");
      spec.pos = s->pos("box");
      if (spec.box[0] > spec.box[2] || spec.box[1] > spec.box[3])
        s->fail("box", "expected [xmin, ymin, xmax, ymax] with xmin <= xmax and ymin <= ymax");
      ++selectors;
    }
    if (s->has("nearest")) {
      spec.kind = SetKind::nearest;
      spec.point = *s->numbers<2>("nearest");
      spec.pos = s->pos("nearest");
      ++selectors;
    }
    finish_section(*s, key_infos(set_keys()), "", "");
    if (selectors != 1)
      throw InputError(s->table_pos(),
                       "set '" + s->path() + "': give exactly one of 'group', 'box' or 'nearest'");
    deck.sets.push_back(spec);
  }
  t->finish();  // every key of [sets] was read as a set
}

SetRef read_set_ref(const TomlTable& t) { return SetRef{t.required_string("set"), t.pos("set")}; }

void read_supports(const TomlTable& root, Deck& deck) {
  for (const TomlTable& t : root.table_array("support")) {
    SupportSpec s;
    s.set = read_set_ref(t);
    for (const auto& d : Vocabulary<Dof>::names)
      s.value[static_cast<int>(d.value)] = t.number(std::string(d.name));
    if (auto fix = t.strings("fix")) {
      for (const std::string& d : *fix) {
        const auto dof = parse_name<Dof>(d);
        if (!dof) t.fail("fix", "\"" + d + "\" is not one of " + name_list<Dof>());
        auto& value = s.value[static_cast<int>(*dof)];
        if (value && *value != 0.0)
          t.fail("fix", "\"" + d + "\" is both fixed and given the value " + num(*value));
        value = 0.0;
      }
    }
    if (!s.value[0] && !s.value[1] && !s.value[2])
      t.fail("set", "the support prescribes nothing: give 'fix' or a value for u, v or phi");
    finish_section(t, key_infos(support_keys()), "", "");
    deck.supports.push_back(s);
  }
}

// time = { kind = "constant" | "ramp" (t0, t1) | "step" (t0) | "table" (times, values) }
TimeFunctionSpec read_time_function(const TomlTable& parent) {
  const auto t = parent.table("time");
  if (!t) return {};
  TimeFunctionSpec f;
  read_keys(*t, time_keys(), "", f);
  const std::string kind = to_string(f.kind);
  read_keys(*t, time_keys(), kind, f);
  if (f.kind == TimeFunctionKind::ramp && !(f.t1 > f.t0))
    t->fail("t1", "the ramp must end after it starts (t1 > t0)");
  if (f.kind == TimeFunctionKind::table) {
    auto read_list = [&](const std::string& key) {
      const auto list = t->number_list(key);
      if (!list) t->fail(key, "missing (an array of numbers)");
      return *list;
    };
    f.times = read_list("times");
    f.values = read_list("values");
    if (f.times.empty() || f.times.size() != f.values.size())
      t->fail("values", "needs one value per entry of 'times' (and at least one)");
    for (std::size_t k = 1; k < f.times.size(); ++k)
      if (!(f.times[k] > f.times[k - 1])) t->fail("times", "must increase strictly");
  }
  finish_section(*t, key_infos(time_keys()), "kind", kind);
  return f;
}

void read_loads(const TomlTable& root, Deck& deck) {
  for (const TomlTable& t : root.table_array("load")) {
    LoadSpec l;
    l.set = read_set_ref(t);
    read_keys(t, load_keys(), "", l);
    l.type_pos = t.has("type") ? t.pos("type") : t.table_pos();
    const std::string type = to_string(l.kind);
    read_keys(t, load_keys(), type, l);
    if (l.moment != 0.0 && !has_rotation(deck.model))
      t.fail("moment",
             "the " + to_string(deck.model) + " model has no rotation DOF to carry a moment");
    l.time = read_time_function(t);
    finish_section(t, key_infos(load_keys()), "type", type);
    deck.loads.push_back(l);
  }
}

void read_probes(const TomlTable& root, Deck& deck) {
  std::set<std::string> names;
  for (const TomlTable& t : root.table_array("probe")) {
    ProbeSpec p;
    read_keys(t, probe_keys(), "", p);
    if (p.name.empty()) t.fail("name", "must not be empty");
    if (!names.insert(p.name).second) t.fail("name", "probe \"" + p.name + "\" is defined twice");
    const std::string quantity = to_string(p.quantity);
    if (t.has("wall")) {
      // A wall's probe: the force it exerts on the body, or its displacement.
      if (t.has("set")) t.fail("set", "give either 'set' or 'wall', not both");
      p.wall = *t.string("wall");
      p.wall_pos = t.pos("wall");
      const auto w = std::find_if(deck.walls.begin(), deck.walls.end(),
                                  [&](const WallSpec& s) { return s.name == p.wall; });
      if (w == deck.walls.end()) {
        std::string known;
        for (const auto& s : deck.walls) known += (known.empty() ? "\"" : ", \"") + s.name + "\"";
        t.fail("wall",
               "\"" + p.wall + "\" is not a [[wall]] of this deck" +
                   (known.empty() ? std::string(" (it has none)") : " (its walls: " + known + ")"));
      }
      if (p.quantity != ProbeQuantity::reaction_x && p.quantity != ProbeQuantity::reaction_y &&
          p.quantity != ProbeQuantity::u && p.quantity != ProbeQuantity::v)
        t.fail("quantity", "a wall's probe reads reaction_x, reaction_y, u or v, not " + quantity);
      if (t.has("stat")) t.fail("stat", "a wall's probe is one value: leave 'stat' out");
      if (t.has("about")) t.fail("about", "a wall's probe takes no moment point");
      finish_section(t, key_infos(probe_keys()), "", "");
      deck.probes.push_back(p);
      continue;
    }
    p.set = read_set_ref(t);
    if (p.quantity == ProbeQuantity::section_rotation && p.stat != ProbeStat::mean)
      t.fail("stat", "section_rotation is one value per set: use stat = \"mean\"");
    if (is_force_probe(p.quantity) && p.stat != ProbeStat::mean)
      t.fail("stat", quantity + " is a sum over the set, not a statistic: leave 'stat' out");
    p.about = t.numbers<2>("about");
    if (p.about && !is_moment_probe(p.quantity))
      t.fail("about",
             "only moments (reaction_moment, internal_moment) are taken about a point, not " +
                 quantity);
    finish_section(t, key_infos(probe_keys()), "", "");
    deck.probes.push_back(p);
  }
}

// [[wall]]: the geometry (one of the two forms), the motion (a history or a mass, not both);
// the analysis type is checked after [analysis] (check_walls).
void read_walls(const TomlTable& root, Deck& deck) {
  std::set<std::string> names;
  for (const TomlTable& t : root.table_array("wall")) {
    WallSpec w;
    w.pos = t.table_pos();
    read_keys(t, wall_keys(), "", w);
    if (w.name.empty()) t.fail("name", "must not be empty");
    if (!names.insert(w.name).second) t.fail("name", "wall \"" + w.name + "\" is defined twice");
    const bool half = t.has("point") || t.has("normal"), seg = t.has("from") || t.has("to");
    if (half && seg)
      t.fail(t.has("from") ? "from" : "to",
             "give a half-plane (point, normal) or a segment (from, to), not both");
    if (!half && !seg)
      t.fail("point", "missing: give a half-plane (point, normal) or a segment (from, to)");
    w.segment = seg;
    auto pair = [&](const std::string& key) {
      const auto v = t.numbers<2>(key);
      if (!v) t.fail(key, "missing ([x, y] in m)");
      return *v;
    };
    if (seg) {
      w.from = pair("from");
      w.to = pair("to");
      if (w.from == w.to) t.fail("to", "the segment has zero length (from = to)");
    } else {
      w.point = pair("point");
      w.normal = pair("normal");
      if (w.normal[0] == 0.0 && w.normal[1] == 0.0) t.fail("normal", "must not be zero");
    }
    const bool motion = t.has("kind") || t.has("value") || t.has("time");
    if (t.has("mass") && motion)
      t.fail(t.has("value")  ? "value"
             : t.has("kind") ? "kind"
                             : "time",
             "a wall is either moved by a history (kind, value, time) or free (mass), not both");
    for (const std::string key : {"ground_stiffness", "initial_velocity"})
      if (t.has(key) && !t.has("mass")) t.fail(key, "only for a free wall (give its 'mass')");
    if (auto v = t.numbers<2>("value")) w.value = *v;
    if (auto v = t.numbers<2>("initial_velocity")) w.initial_velocity = *v;
    w.time = read_time_function(t);
    if (t.has("set")) w.set = read_set_ref(t);
    finish_section(t, key_infos(wall_keys()), "", "");
    deck.walls.push_back(w);
  }
}

// Contact with rigid walls is nonlinear: only the explicit dynamics (and its damping, for
// quasi-static loading) resolves it.
void check_walls(const Deck& deck) {
  if (!deck.walls.empty() && deck.analysis.kind != AnalysisType::dynamic)
    throw InputError(deck.walls.front().pos,
                     "[[wall]] '" + deck.walls.front().name +
                         "': rigid walls need [analysis] type = \"dynamic\" (contact is "
                         "nonlinear; load quasi-statically with mass_damping)");
}

void read_motions(const TomlTable& root, Deck& deck) {
  for (const TomlTable& t : root.table_array("motion")) {
    MotionSpec m;
    m.pos = t.table_pos();
    m.set = read_set_ref(t);
    read_keys(t, motion_keys(), "", m);
    if (m.dof == Dof::phi && !has_rotation(deck.model))
      t.fail("dof", "the " + to_string(deck.model) + " model has no rotation DOF to drive");
    m.time = read_time_function(t);
    finish_section(t, key_infos(motion_keys()), "", "");
    deck.motions.push_back(m);
  }
}

// One criterion per [[stop]] table; its modifiers (below_fraction_of_peak, rows_below) only
// with the criterion they modify.
void read_stops(const TomlTable& root, Deck& deck) {
  static const std::vector<std::pair<std::string, StopCriterion>> criteria = {
      {"break_in", StopCriterion::break_in},
      {"broken_at_least", StopCriterion::broken_at_least},
      {"probe", StopCriterion::probe_peak},
      {"at_time", StopCriterion::at_time}};
  const auto list = root.table_array("stop");
  for (std::size_t k = 0; k < list.size(); ++k) {
    const TomlTable& t = list[k];
    StopSpec s;
    read_keys(t, stop_keys(), "", s);
    if (!t.has("name")) s.name = "stop" + std::to_string(k + 1);
    const auto box = t.numbers<4>("break_in");
    finish_section(t, key_infos(stop_keys()), "", "");  // first: a misspelt criterion is named
    // The criteria given, in file order (a second one is refused where it stands).
    std::vector<std::pair<SourcePos, std::pair<std::string, StopCriterion>>> present;
    for (const auto& c : criteria)
      if (t.has(c.first)) present.push_back({t.pos(c.first), c});
    std::sort(present.begin(), present.end(), [](const auto& a, const auto& b) {
      return std::pair(a.first.line, a.first.column) < std::pair(b.first.line, b.first.column);
    });
    std::string given;  // the criterion's key
    for (const auto& [pos, c] : present) {
      if (!given.empty())
        t.fail(c.first, "a [[stop]] table gives exactly one criterion, and '" + given +
                            "' is given too: write one [[stop]] table per rule");
      given = c.first;
      s.criterion = c.second;
    }
    if (given.empty())
      throw InputError(t.table_pos(), "key '" + t.path() +
                                          "': no stop criterion: give one of 'break_in', "
                                          "'broken_at_least', 'probe' (with "
                                          "'below_fraction_of_peak') or 'at_time'");
    s.pos = t.pos(given);
    for (const std::string key : {"below_fraction_of_peak", "rows_below"})
      if (t.has(key) && s.criterion != StopCriterion::probe_peak)
        t.fail(key, "modifies the 'probe' criterion only (this rule is '" + given + "')");
    if (deck.analysis.kind != AnalysisType::dynamic &&
        deck.analysis.kind != AnalysisType::sequentially_linear)
      t.fail(given, "a stop rule needs [analysis] type = \"dynamic\" or \"sequentially_linear\"");
    if (deck.analysis.kind == AnalysisType::sequentially_linear &&
        s.criterion == StopCriterion::at_time)
      t.fail(given,
             "a sequentially linear analysis has no time: stop it by a probe, a count "
             "of broken springs or a box");
    switch (s.criterion) {
      case StopCriterion::break_in:
        s.box = *box;
        if (s.box[0] > s.box[2] || s.box[1] > s.box[3])
          t.fail("break_in",
                 "expected [xmin, ymin, xmax, ymax] with xmin <= xmax and ymin <= ymax");
        break;
      case StopCriterion::probe_peak: {
        std::string known;
        for (std::size_t i = 0; i < deck.probes.size(); ++i) {
          if (deck.probes[i].name == s.probe) s.probe_index = i;
          known += (known.empty() ? "\"" : ", \"") + deck.probes[i].name + "\"";
        }
        if (deck.probes.empty() || deck.probes[s.probe_index].name != s.probe)
          t.fail("probe", "\"" + s.probe + "\" is not a [[probe]] of this deck" +
                              (known.empty() ? std::string(" (it has none)")
                                             : " (its probes: " + known + ")"));
        if (!t.has("below_fraction_of_peak"))
          t.fail("below_fraction_of_peak",
                 "missing (the fraction f in (0, 1) of the probe's peak |value|)");
        break;
      }
      case StopCriterion::at_time:
        if (s.at_time > deck.analysis.dynamic.end_time)
          t.fail("at_time", "is after analysis.end_time = " + num(deck.analysis.dynamic.end_time) +
                                ": the run ends before the rule could stop it");
        break;
      case StopCriterion::broken_at_least:
        break;
    }
    if ((s.criterion == StopCriterion::break_in || s.criterion == StopCriterion::broken_at_least) &&
        !deck.fracture)
      t.fail(given, "springs break only with a [fracture] table");
    deck.stops.push_back(s);
  }
}

void read_analysis(const TomlTable& root, Deck& deck) {
  const auto t = root.table("analysis");
  AnalysisSpec& a = deck.analysis;
  if (!t) {
    // No [analysis]: the static default, which has no time for a history to run in.
    if (!deck.motions.empty())
      throw InputError(deck.motions.front().pos,
                       "key 'motion[1]': [[motion]] histories need [analysis] type = "
                       "\"dynamic\", and this deck has no [analysis] table (its analysis is "
                       "static): add [analysis] with type = \"dynamic\" and end_time, or remove "
                       "the [[motion]] tables");
    return;
  }
  a.pos = t->table_pos();
  read_keys(*t, analysis_keys(), "", a);
  const std::string type = to_string(a.kind);
  read_keys(*t, static_keys(), type, a.static_solve);
  read_keys(*t, dynamic_keys(), type, a.dynamic);
  read_keys(*t, relaxation_keys(), type, a.relaxation);
  read_keys(*t, nonlinear_keys(), type, a.nonlinear);
  read_keys(*t, sequentially_linear_keys(), type, a.sequentially_linear);
  if (a.kind == AnalysisType::dynamic && t->has("dt") && t->has("dt_safety"))
    t->fail("dt_safety", "give either 'analysis.dt' or 'analysis.dt_safety', not both");
  a.dynamic.end_time_pos = t->pos("end_time");
  a.dynamic.mass_damping_pos = t->pos("mass_damping");
  if (a.kind == AnalysisType::dynamic && t->has("dt")) a.pos = t->pos("dt");
  if (a.kind == AnalysisType::dynamic && t->has("dt_safety")) a.pos = t->pos("dt_safety");
  // A time step given: the checks that need it, now (a derived one is checked by the run).
  if (a.kind == AnalysisType::dynamic && a.dynamic.dt > 0) dynamic_step_count(a, a.dynamic.dt);
  if (a.kind == AnalysisType::nonlinear) {
    if (deck.model == ElementModel::born)
      t->fail(
          "type",
          "the born model is not objective (it is the contrast of the rotation study): a nonlinear "
          "analysis needs lsma, cst or opt");
    if (a.nonlinear.forces == NonlinearForces::node_frame && !has_rotation(deck.model))
      t->fail("forces", "node frames turn with phi, which the " + to_string(deck.model) +
                            " model does not have: use forces = \"element\"");
  }
  finish_section(*t, analysis_infos(), "type", type);
  if (a.kind != AnalysisType::dynamic && !deck.motions.empty())
    throw InputError(t->pos("type"),
                     "key 'analysis.type': [[motion]] histories need type = \"dynamic\"");
}

// Follower loads depend on the deformed shape: only the nonlinear analysis follows it.
void check_follower_loads(const Deck& deck) {
  for (std::size_t k = 0; k < deck.loads.size(); ++k)
    if (deck.loads[k].kind == LoadKind::follower && deck.analysis.kind != AnalysisType::nonlinear)
      throw InputError(deck.loads[k].type_pos,
                       "key 'load[" + std::to_string(k + 1) +
                           "].type': a follower load needs [analysis] type = \"nonlinear\"");
}

void read_fracture(const TomlTable& root, Deck& deck) {
  const auto t = root.table("fracture");
  if (!t) {
    if (deck.analysis.kind == AnalysisType::sequentially_linear)
      throw InputError(deck.analysis.pos,
                       "key 'analysis.type': a sequentially linear analysis needs a [fracture] "
                       "table (and a material with critical_strain, or tensile_strength and "
                       "fracture_energy)");
    return;
  }
  FractureSpec f;
  f.pos = t->table_pos();
  read_keys(*t, fracture_keys(), "", f);
  finish_section(*t, key_infos(fracture_keys()), "", "");
  const AnalysisType kind = deck.analysis.kind;
  if (kind != AnalysisType::dynamic && kind != AnalysisType::sequentially_linear)
    throw InputError(f.pos,
                     "[fracture]: spring breaking needs [analysis] type = \"dynamic\" or "
                     "\"sequentially_linear\"");
  if (kind == AnalysisType::sequentially_linear && f.measure != StrainMeasure::normal)
    throw InputError(f.pos,
                     "[fracture]: a sequentially linear analysis breaks springs by the "
                     "normal strain only (measure = \"normal\")");
  if (kind == AnalysisType::sequentially_linear && deck.model == ElementModel::opt)
    throw InputError(f.pos,
                     "[fracture]: a sequentially linear analysis needs element = "
                     "\"lsma\" or \"cst\" (opt's node-frame terms are not a sum of "
                     "triangle stiffnesses)");
  if (deck.model == ElementModel::born)
    throw InputError(f.pos,
                     "[fracture]: element = \"born\" cannot break (its springs are not made of "
                     "triangles); use lsma, opt or cst");
  bool breakable = false;
  for (const auto& m : deck.materials)
    breakable = breakable || m.critical_strain > 0 || m.tensile_strength > 0;
  if (!breakable)
    throw InputError(
        f.pos,
        "[fracture]: no material can break (give a [[material]] a critical_strain > 0, "
        "or tensile_strength and fracture_energy)");
  deck.fracture = f;
}

// A rate law reads the strain rate of a dynamic fracture run: anywhere else it would do
// nothing, so it is refused.
void check_rate_laws(const Deck& deck) {
  for (std::size_t k = 0; k < deck.materials.size(); ++k) {
    const MaterialSpec& m = deck.materials[k];
    if (m.rate_law == RateLaw::none) continue;
    if (deck.analysis.kind != AnalysisType::dynamic || !deck.fracture)
      throw InputError(m.rate_law_pos, "key 'material[" + std::to_string(k + 1) +
                                           "].rate_law': a rate-dependent strength needs "
                                           "[analysis] type = \"dynamic\" and a [fracture] "
                                           "table (static analyses have no strain rate)");
  }
}

void read_output(const TomlTable& root, Deck& deck) {
  const auto t = root.table("output");
  if (!t) return;
  read_keys(*t, output_keys(), "", deck.output);
  // ASCII writes every float as Float64 text of 9 significant digits: a precision asked for
  // would be silently ignored.
  if (deck.output.vtu_format == VtuFormat::ascii && t->has("vtu_precision"))
    t->fail("vtu_precision",
            "applies to vtu_format = \"binary\" only (ASCII files hold 9 significant digits)");
  finish_section(*t, key_infos(output_keys()), "", "");
}

nlohmann::json to_json(const TimeFunctionSpec& f) {
  nlohmann::json j;
  echo_keys(time_keys(), "", f, j);
  echo_keys(time_keys(), to_string(f.kind), f, j);
  if (f.kind == TimeFunctionKind::table) {
    j["times"] = f.times;
    j["values"] = f.values;
  }
  return j;
}

}  // namespace

nlohmann::json stop_json(const StopSpec& s) {
  nlohmann::json j = {{"name", s.name}};
  switch (s.criterion) {
    case StopCriterion::break_in:
      j["break_in"] = s.box;
      break;
    case StopCriterion::broken_at_least:
      j["broken_at_least"] = s.broken_at_least;
      break;
    case StopCriterion::probe_peak:
      j["probe"] = s.probe;
      j["below_fraction_of_peak"] = s.below_fraction_of_peak;
      j["rows_below"] = s.rows_below;
      break;
    case StopCriterion::at_time:
      j["at_time"] = s.at_time;
      break;
  }
  return j;
}

std::vector<DeckSection> deck_sections() {
  return {
      {"Top level", "", key_infos(top_keys())},
      {"`[model]`", "", key_infos(model_keys())},
      {"`[[material]]`", "", key_infos(material_keys())},
      {"`[mesh]`", "kind", key_infos(mesh_keys())},
      {"`[sets.NAME]`", "", key_infos(set_keys())},
      {"`[[support]]`", "", key_infos(support_keys())},
      {"`[[load]]`", "type", key_infos(load_keys())},
      {"Time functions", "kind", key_infos(time_keys())},
      {"`[[motion]]`", "", key_infos(motion_keys())},
      {"`[[wall]]`", "", key_infos(wall_keys())},
      {"`[[stop]]`", "", key_infos(stop_keys())},
      {"`[[probe]]`", "", key_infos(probe_keys())},
      {"`[analysis]`", "type", analysis_infos()},
      {"`[fracture]`", "", key_infos(fracture_keys())},
      {"`[output]`", "", key_infos(output_keys())},
  };
}

namespace {

// --- --set overrides (read_deck) ---------------------------------------------------------

// Moves the override's values into the deck's table: tables of a dotted key are merged key by
// key, an array of tables is entered by the number of one of its tables (from 1), and anything
// else, an inline table { ... } too, replaces the deck's value, as writing it would. The nodes are
// moved, not copied, because toml++ copies no source region: a moved node keeps the option as its
// source, and source_pos reports it as the option. Whether a top-level key is an array of tables
// ([[material]], ...): its row's doc says so.
bool is_table_array(const std::string& key) {
  for (const auto& k : top_keys())
    if (k.name == key) return k.doc.substr(0, 2) == "[[";
  return false;
}

void merge_override(toml::table& deck, toml::table& set, const std::string& path,
                    const SourcePos& option) {
  for (auto&& [key, value] : set) {
    const std::string name =
        path.empty() ? std::string(key.str()) : path + "." + std::string(key.str());
    toml::node* target = deck.get(key.str());
    toml::table* sub = value.as_table();
    if (sub && !sub->is_inline() && target && target->is_table()) {
      merge_override(*target->as_table(), *sub, name, option);
    } else if (sub && !sub->is_inline() && target && target->is_array_of_tables()) {
      toml::array& list = *target->as_array();
      const std::string range = "1 to " + std::to_string(list.size());
      for (auto&& [index, entry] : *sub) {
        const std::string k(index.str());
        char* end = nullptr;
        const long n = std::strtol(k.c_str(), &end, 10);
        if (k.empty() || *end != '\0' || !std::isdigit(static_cast<unsigned char>(k[0])))
          throw InputError(option, "key '" + name + "." + k + "': [[" + name +
                                       "]] is an array of tables: give the number of one (" +
                                       range + "), as in " + name + ".1." + k);
        if (n < 1 || n > static_cast<long>(list.size()))
          throw InputError(option, "key '" + name + "." + k + "': the deck has " +
                                       std::to_string(list.size()) + " [[" + name + "]] table" +
                                       (list.size() == 1 ? "" : "s") + " (" + range +
                                       "); --set changes one, it makes none");
        const auto at = list.cbegin() + (n - 1);
        toml::table* element = entry.as_table();
        if (!element)
          throw InputError(option, "key '" + name + "." + k + "': a table of [[" + name +
                                       "]] is not a value: give " + name + "." + k +
                                       ".KEY=VALUE, or the whole table as " + name + "." + k +
                                       "={KEY = VALUE, ...}");
        if (element->is_inline())
          list.replace(at, std::move(*element));
        else
          merge_override(*list[static_cast<std::size_t>(n - 1)].as_table(), *element,
                         name + "[" + k + "]", option);
      }
    } else if (sub && !target && path.empty() && is_table_array(name)) {
      throw InputError(option, "key '" + name + "': the deck has no [[" + name +
                                   "]] table; --set changes one, it makes none");
    } else {
      deck.insert_or_assign(toml::key(key), std::move(value));
    }
  }
}

void apply_override(toml::table& deck, const std::string& text) {
  const SourcePos option{"--set " + text, 0, 0};
  if (text.find('=') == std::string::npos)
    throw InputError(option, "expected section.key=value (a TOML value; no '=' given)");
  toml::table set;
  try {
    set = toml::parse(text, option.file);
  } catch (const toml::parse_error& e) {
    throw InputError(option, "expected section.key=value with a TOML value (" +
                                 std::string(e.description()) +
                                 "; a string is quoted: analysis.type=\"dynamic\")");
  }
  merge_override(deck, set, "", option);
}

}  // namespace

Deck parse_deck(const std::string& toml_text, const std::string& path,
                const std::vector<std::string>& overrides) {
  toml::table tbl;
  try {
    tbl = toml::parse(toml_text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(source_pos(path, e.source()),
                     "TOML syntax error: " + std::string(e.description()));
  }
  for (const std::string& o : overrides) apply_override(tbl, o);
  Deck deck;
  deck.path = path;
  deck.overrides = overrides;
  const TomlTable root(tbl, path, "");
  read_keys(root, top_keys(), "", deck);
  read_model(root, deck);  // first: the plane state decides the admissible nu
  read_materials(root, deck);
  read_mesh(root, deck);
  read_sets(root, deck);
  read_supports(root, deck);
  read_loads(root, deck);
  read_walls(root, deck);
  read_probes(root, deck);
  read_motions(root, deck);
  read_analysis(root, deck);
  check_follower_loads(deck);
  check_walls(deck);
  read_fracture(root, deck);
  check_rate_laws(deck);
  read_stops(root, deck);
  read_output(root, deck);
  finish_section(root, key_infos(top_keys()), "", "");
  return deck;
}

Deck read_deck(const std::string& path, const std::vector<std::string>& overrides) {
  const SourcePos file{path, 0, 0};
  // A folder opens as a stream that reads nothing: it would pass for an empty deck.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(file, "is a directory, not a deck file");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(file, std::string("cannot open deck file") +
                               (errno != 0 ? std::string(": ") + std::strerror(errno) : ""));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(file, "cannot read deck file");
  return parse_deck(text.str(), path, overrides);
}

long dynamic_step_count(const AnalysisSpec& analysis, double dt) {
  const DynamicSpec& d = analysis.dynamic;
  LSMA_REQUIRE(dt > 0 && std::isfinite(dt), "dynamic_step_count: dt = " + num(dt));
  // Where dt came from, for the messages.
  const std::string from = d.dt > 0 ? "analysis.dt"
                           : d.dt_safety > 0
                               ? "dt_safety = " + num(d.dt_safety) + " x the stable limit"
                               : "the default 0.9 x the stable limit";
  const double steps = d.end_time / dt;
  if (!(steps <= max_steps))
    throw InputError(d.end_time_pos,
                     "key 'analysis.end_time': end_time / dt = " + num(d.end_time) + " s / " +
                         num(dt) + " s (" + from + ") = " + num(steps) + " steps: more than the " +
                         num(max_steps) +
                         " steps a run may take (a larger dt or a shorter end_time)");
  if (!(d.mass_damping * dt < max_damping_dt))
    throw InputError(d.mass_damping_pos,
                     "key 'analysis.mass_damping': alpha dt = " + num(d.mass_damping) + " /s x " +
                         num(dt) + " s (" + from + ") = " + num(d.mass_damping * dt) +
                         ", and the damped Beeman step is unstable unless alpha dt < " +
                         num(max_damping_dt) + ": alpha must be < " + num(max_damping_dt / dt) +
                         " /s with this dt");
  return static_cast<long>(std::ceil(steps - 1e-9));
}

nlohmann::json Deck::resolved() const {
  using nlohmann::json;
  json j;
  echo_keys(top_keys(), "", *this, j);
  echo_keys(model_keys(), "", *this, j["model"]);
  for (const auto& m : materials) {
    json e;
    echo_keys(material_keys(), "", m, e);
    j["material"].push_back(e);
  }
  if (mesh.kind == MeshKind::gmsh) {
    j["mesh"] = {{"kind", "gmsh"}, {"file", valid_utf8(mesh.file)}};  // a path: any bytes
  } else {
    const auto& r = mesh.rectangle;
    j["mesh"] = {{"kind", "rectangle"},
                 {"origin", {r.x0, r.y0}},
                 {"size", {r.lx, r.ly}},
                 {"cells", {r.nx, r.ny}},
                 {"points", {r.nx + 1, r.ny + 1}},
                 {"counts_given_as", mesh.count_reading},
                 {"diagonal", to_string(r.diagonal)}};
  }
  j["mesh"]["rotate"] = mesh.rotate;
  j["mesh"]["rotate_about"] = mesh.rotate_about;
  j["sets"] = json::object();
  for (const auto& s : sets) {
    if (s.kind == SetKind::group) j["sets"][s.name] = {{"group", s.group}};
    if (s.kind == SetKind::box) j["sets"][s.name] = {{"box", s.box}};
    if (s.kind == SetKind::nearest) j["sets"][s.name] = {{"nearest", s.point}};
  }
  j["support"] = json::array();
  for (const auto& s : supports) {
    json e = {{"set", s.set.name}};
    for (const auto& d : Vocabulary<Dof>::names)
      if (const auto& value = s.value[static_cast<int>(d.value)]) e[std::string(d.name)] = *value;
    j["support"].push_back(e);
  }
  j["load"] = json::array();
  for (const auto& l : loads) {
    json e = {{"set", l.set.name}, {"time", to_json(l.time)}};
    echo_keys(load_keys(), "", l, e);
    echo_keys(load_keys(), to_string(l.kind), l, e);
    j["load"].push_back(e);
  }
  j["probe"] = json::array();
  for (const auto& p : probes) {
    json e = p.wall.empty() ? json{{"set", p.set.name}} : json{{"wall", p.wall}};
    echo_keys(probe_keys(), "", p, e);
    if (p.about) e["about"] = *p.about;
    j["probe"].push_back(e);
  }
  j["motion"] = json::array();
  for (const auto& m : motions) {
    json e = {{"set", m.set.name}, {"time", to_json(m.time)}};
    echo_keys(motion_keys(), "", m, e);
    j["motion"].push_back(e);
  }
  j["wall"] = json::array();
  for (const auto& w : walls) {
    json e;
    echo_keys(wall_keys(), "", w, e);
    if (w.segment) {
      e["from"] = w.from;
      e["to"] = w.to;
    } else {
      e["point"] = w.point;
      e["normal"] = w.normal;
    }
    if (w.stiffness == 0.0) e["stiffness"] = "default";
    if (w.mass > 0) {
      e.erase("kind");
      e["initial_velocity"] = w.initial_velocity;
    } else {
      e.erase("ground_stiffness");
      e.erase("mass");
      e["value"] = w.value;
      e["time"] = to_json(w.time);
    }
    if (w.set) e["set"] = w.set->name;
    j["wall"].push_back(e);
  }
  j["stop"] = json::array();
  for (const auto& s : stops) j["stop"].push_back(stop_json(s));
  echo_keys(analysis_keys(), "", analysis, j["analysis"]);
  const std::string type = to_string(analysis.kind);
  echo_keys(static_keys(), type, analysis.static_solve, j["analysis"]);
  echo_keys(dynamic_keys(), type, analysis.dynamic, j["analysis"]);
  echo_keys(relaxation_keys(), type, analysis.relaxation, j["analysis"]);
  echo_keys(nonlinear_keys(), type, analysis.nonlinear, j["analysis"]);
  if (fracture) echo_keys(fracture_keys(), "", *fracture, j["fracture"]);
  echo_keys(output_keys(), "", output, j["output"]);
  return j;
}

}  // namespace lsma

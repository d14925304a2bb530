#include "lsma/io/deck.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "lsma/io/toml_reader.hpp"

namespace lsma {

std::string to_string(ProbeSpec::Quantity q) {
  switch (q) {
    case ProbeSpec::Quantity::u:
      return "u";
    case ProbeSpec::Quantity::v:
      return "v";
    case ProbeSpec::Quantity::phi:
      return "phi";
    case ProbeSpec::Quantity::section_rotation:
      return "section_rotation";
  }
  return "?";
}

std::string to_string(ProbeSpec::Stat s) {
  switch (s) {
    case ProbeSpec::Stat::mean:
      return "mean";
    case ProbeSpec::Stat::min:
      return "min";
    case ProbeSpec::Stat::max:
      return "max";
  }
  return "?";
}

std::string to_string(LoadSpec::Kind k) {
  switch (k) {
    case LoadSpec::Kind::total:
      return "total";
    case LoadSpec::Kind::nodal:
      return "nodal";
    case LoadSpec::Kind::traction:
      return "traction";
    case LoadSpec::Kind::follower:
      return "follower";
  }
  return "?";
}

std::string to_string(AnalysisSpec::Kind k) {
  switch (k) {
    case AnalysisSpec::Kind::static_solve:
      return "static";
    case AnalysisSpec::Kind::dynamic:
      return "dynamic";
    case AnalysisSpec::Kind::relaxation:
      return "relaxation";
    case AnalysisSpec::Kind::nonlinear:
      return "nonlinear";
  }
  return "?";
}

std::string to_string(AnalysisSpec::Forces f) {
  return f == AnalysisSpec::Forces::element ? "element" : "node_frame";
}

nlohmann::json to_json(const TimeFunction& f) {
  nlohmann::json j = {{"kind", to_string(f.kind)}};
  if (f.kind == TimeFunction::Kind::ramp) {
    j["t0"] = f.t0;
    j["t1"] = f.t1;
  }
  if (f.kind == TimeFunction::Kind::step) j["t0"] = f.t0;
  if (f.kind == TimeFunction::Kind::table) {
    j["times"] = f.times;
    j["values"] = f.values;
  }
  return j;
}

namespace {

constexpr long long max_lattice_points = 50'000'000;  // keeps ids in int and memory sane

// A value echoed in a message as the user wrote it, near enough: std::to_string's fixed six
// decimals would print nu = 0.5000001 as "0.500000" and E = -1e-9 as "-0.000000".
std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

void read_model(const TomlTable& root, Deck& deck) {
  const auto t = root.table("model");
  if (!t) return;  // all defaults
  if (auto e = t->choice("element", {"lsma", "cst", "born", "opt"}))
    deck.model = *parse_element_model(*e);
  if (auto p = t->choice("plane", {"stress", "strain"}))
    deck.plane = *p == "stress" ? PlaneState::stress : PlaneState::strain;
  deck.thickness = t->number("thickness", deck.thickness);
  if (deck.thickness <= 0) t->fail("thickness", "must be > 0 (got " + num(deck.thickness) + ")");
  t->finish();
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
    m.region = t.string("region").value_or("");
    m.material.name =
        t.string("name").value_or(m.region.empty() ? "material" + std::to_string(k + 1) : m.region);
    m.material.E = t.required_number("E");
    if (m.material.E <= 0)
      t.fail("E", "Young's modulus must be > 0 (got " + num(m.material.E) + ")");
    m.material.nu = t.required_number("nu");
    if (!poisson_ratio_admissible(m.material.nu, deck.plane))
      t.fail("nu", "Poisson's ratio " + num(m.material.nu) + " is outside " +
                       (deck.plane == PlaneState::stress ? "(-1, 0.5] for plane stress"
                                                         : "(-1, 0.5) for plane strain"));
    m.material.density = t.number("density", 0.0);
    if (m.material.density < 0) t.fail("density", "must be >= 0");
    m.material.critical_strain = t.number("critical_strain", 0.0);
    if (!(m.material.critical_strain >= 0) || std::isinf(m.material.critical_strain))
      t.fail("critical_strain",
             "must be a finite strain >= 0 (0: the material never breaks), got " +
                 num(m.material.critical_strain));
    if (!regions.insert(m.region).second)
      t.fail(t.has("region") ? "region" : "E",
             m.region.empty()
                 ? "a second material without 'region': only one default material is allowed"
                 : "region \"" + m.region + "\" already has a material");
    t.finish();
    deck.materials.push_back(m);
  }
}

void read_mesh(const TomlTable& root, Deck& deck) {
  const auto t = root.table("mesh");
  if (!t) throw InputError(root.table_pos(), "missing [mesh] table");
  MeshSpec& m = deck.mesh;
  m.pos = t->table_pos();
  const auto kind = t->choice("kind", {"rectangle", "gmsh"});
  if (!kind) t->fail("kind", "missing (\"rectangle\" or \"gmsh\")");
  if (*kind == "gmsh") {
    m.kind = MeshSpec::Kind::gmsh;
    const std::string file = t->required_string("file");
    m.file_pos = t->pos("file");
    std::filesystem::path p(file);
    if (p.is_relative() && deck.path != "<built-in>")
      p = std::filesystem::path(deck.path).parent_path() / p;
    m.file = p.lexically_normal().string();
    if (!std::filesystem::is_regular_file(m.file))
      t->fail("file", "mesh file \"" + m.file + "\" does not exist");
  } else {
    m.kind = MeshSpec::Kind::rectangle;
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
    if (auto d = t->choice("diagonal", {"one-way", "alternating", "crossed"}))
      r.diagonal = *parse_diagonal_pattern(*d);
  }
  t->finish();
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
      spec.kind = NodeSetSpec::Kind::group;
      spec.group = *s->string("group");
      spec.pos = s->pos("group");
      ++selectors;
    }
    if (s->has("box")) {
      spec.kind = NodeSetSpec::Kind::box;
      spec.box = *s->numbers<4>("box");
      spec.pos = s->pos("box");
      if (spec.box[0] > spec.box[2] || spec.box[1] > spec.box[3])
        s->fail("box", "expected [xmin, ymin, xmax, ymax] with xmin <= xmax and ymin <= ymax");
      ++selectors;
    }
    if (s->has("nearest")) {
      spec.kind = NodeSetSpec::Kind::nearest;
      spec.point = *s->numbers<2>("nearest");
      spec.pos = s->pos("nearest");
      ++selectors;
    }
    if (selectors != 1)
      throw InputError(s->table_pos(),
                       "set '" + s->path() + "': give exactly one of 'group', 'box' or 'nearest'");
    s->finish();
    deck.sets.push_back(spec);
  }
  t->finish();
}

SetRef read_set_ref(const TomlTable& t) { return SetRef{t.required_string("set"), t.pos("set")}; }

void read_supports(const TomlTable& root, Deck& deck) {
  for (const TomlTable& t : root.table_array("support")) {
    SupportSpec s;
    s.set = read_set_ref(t);
    const char* dof_names[3] = {"u", "v", "phi"};
    for (int k = 0; k < 3; ++k) s.value[k] = t.number(dof_names[k]);
    if (auto fix = t.strings("fix")) {
      for (const std::string& d : *fix) {
        int k = d == "u" ? 0 : d == "v" ? 1 : d == "phi" ? 2 : -1;
        if (k < 0) t.fail("fix", "\"" + d + "\" is not one of \"u\", \"v\", \"phi\"");
        if (s.value[k] && *s.value[k] != 0.0)
          t.fail("fix", "\"" + d + "\" is both fixed and given the value " + num(*s.value[k]));
        s.value[k] = 0.0;
      }
    }
    if (!s.value[0] && !s.value[1] && !s.value[2])
      t.fail("set", "the support prescribes nothing: give 'fix' or a value for u, v or phi");
    t.finish();
    deck.supports.push_back(s);
  }
}

// time = { kind = "constant" | "ramp" (t0, t1) | "step" (t0) | "table" (times, values) }
TimeFunction read_time_function(const TomlTable& parent) {
  const auto t = parent.table("time");
  if (!t) return TimeFunction::constant_one();
  const auto kind = t->choice("kind", {"constant", "ramp", "step", "table"});
  if (!kind) t->fail("kind", "missing (\"constant\", \"ramp\", \"step\" or \"table\")");
  TimeFunction f;
  if (*kind == "ramp") {
    f = TimeFunction::ramp(t->number("t0", 0.0), t->required_number("t1"));
    if (!(f.t1 > f.t0)) t->fail("t1", "the ramp must end after it starts (t1 > t0)");
  } else if (*kind == "step") {
    f = TimeFunction::step(t->number("t0", 0.0));
  } else if (*kind == "table") {
    auto read_list = [&](const std::string& key) {
      const auto list = t->number_list(key);
      if (!list) t->fail(key, "missing (an array of numbers)");
      return *list;
    };
    std::vector<double> times = read_list("times"), values = read_list("values");
    if (times.empty() || times.size() != values.size())
      t->fail("values", "needs one value per entry of 'times' (and at least one)");
    for (std::size_t k = 1; k < times.size(); ++k)
      if (!(times[k] > times[k - 1])) t->fail("times", "must increase strictly");
    f = TimeFunction::table(std::move(times), std::move(values));
  }
  t->finish();
  return f;
}

void read_loads(const TomlTable& root, Deck& deck) {
  for (const TomlTable& t : root.table_array("load")) {
    LoadSpec l;
    l.set = read_set_ref(t);
    const std::string type =
        t.choice("type", {"total", "nodal", "traction", "follower"}).value_or("total");
    l.type_pos = t.has("type") ? t.pos("type") : t.table_pos();
    l.kind = type == "total"      ? LoadSpec::Kind::total
             : type == "nodal"    ? LoadSpec::Kind::nodal
             : type == "traction" ? LoadSpec::Kind::traction
                                  : LoadSpec::Kind::follower;
    if (l.kind == LoadSpec::Kind::traction) {
      l.tx = t.number("tx", 0.0);
      l.ty = t.number("ty", 0.0);
    } else if (l.kind == LoadSpec::Kind::follower) {
      l.q = t.required_number("q");
    } else {
      l.fx = t.number("fx", 0.0);
      l.fy = t.number("fy", 0.0);
      l.moment = t.number("moment", 0.0);
      if (l.moment != 0.0 && !has_rotation(deck.model))
        t.fail("moment",
               "the " + to_string(deck.model) + " model has no rotation DOF to carry a moment");
    }
    l.time = read_time_function(t);
    t.finish();
    deck.loads.push_back(l);
  }
}

void read_probes(const TomlTable& root, Deck& deck) {
  std::set<std::string> names;
  for (const TomlTable& t : root.table_array("probe")) {
    ProbeSpec p;
    p.name = t.required_string("name");
    if (p.name.empty()) t.fail("name", "must not be empty");
    if (!names.insert(p.name).second) t.fail("name", "probe \"" + p.name + "\" is defined twice");
    p.set = read_set_ref(t);
    const auto q = t.choice("quantity", {"u", "v", "phi", "section_rotation"});
    if (!q) t.fail("quantity", "missing (\"u\", \"v\", \"phi\" or \"section_rotation\")");
    p.quantity = *q == "u"     ? ProbeSpec::Quantity::u
                 : *q == "v"   ? ProbeSpec::Quantity::v
                 : *q == "phi" ? ProbeSpec::Quantity::phi
                               : ProbeSpec::Quantity::section_rotation;
    const std::string stat = t.choice("stat", {"mean", "min", "max"}).value_or("mean");
    p.stat = stat == "mean"  ? ProbeSpec::Stat::mean
             : stat == "min" ? ProbeSpec::Stat::min
                             : ProbeSpec::Stat::max;
    if (p.quantity == ProbeSpec::Quantity::section_rotation && stat != "mean")
      t.fail("stat", "section_rotation is one value per set: use stat = \"mean\"");
    t.finish();
    deck.probes.push_back(p);
  }
}

void read_motions(const TomlTable& root, Deck& deck) {
  for (const TomlTable& t : root.table_array("motion")) {
    MotionSpec m;
    m.set = read_set_ref(t);
    const auto dof = t.choice("dof", {"u", "v", "phi"});
    if (!dof) t.fail("dof", "missing (\"u\", \"v\" or \"phi\")");
    m.dof = *dof == "u" ? 0 : *dof == "v" ? 1 : 2;
    if (m.dof == 2 && !has_rotation(deck.model))
      t.fail("dof", "the " + to_string(deck.model) + " model has no rotation DOF to drive");
    const std::string kind = t.choice("kind", {"displacement", "velocity"}).value_or("velocity");
    m.kind = kind == "displacement" ? MotionSpec::Kind::displacement : MotionSpec::Kind::velocity;
    m.value = t.required_number("value");
    m.time = read_time_function(t);
    t.finish();
    deck.motions.push_back(m);
  }
}

void read_analysis(const TomlTable& root, Deck& deck) {
  const auto t = root.table("analysis");
  AnalysisSpec& a = deck.analysis;
  if (!t) return;
  a.pos = t->table_pos();
  const std::string type =
      t->choice("type", {"static", "dynamic", "relaxation", "nonlinear"}).value_or("static");
  a.kind = type == "static"       ? AnalysisSpec::Kind::static_solve
           : type == "dynamic"    ? AnalysisSpec::Kind::dynamic
           : type == "relaxation" ? AnalysisSpec::Kind::relaxation
                                  : AnalysisSpec::Kind::nonlinear;
  if (a.kind == AnalysisSpec::Kind::dynamic) {
    a.end_time = t->required_number("end_time");
    if (!(a.end_time > 0)) t->fail("end_time", "must be > 0");
    a.dt = t->number("dt", 0.0);
    if (t->has("dt")) a.pos = t->pos("dt");
    if (a.dt < 0 || (t->has("dt") && a.dt == 0))
      t->fail("dt", "must be > 0 (omit it for 0.9 x the stable limit)");
    a.mass_damping = t->number("mass_damping", 0.0);
    if (a.mass_damping < 0) t->fail("mass_damping", "must be >= 0");
  }
  if (a.kind == AnalysisSpec::Kind::relaxation) {
    a.tolerance = t->number("tolerance", a.tolerance);
    if (!(a.tolerance > 0 && a.tolerance < 1)) t->fail("tolerance", "must lie in (0, 1)");
    if (auto it = t->integer("max_iterations")) {
      if (*it < 1) t->fail("max_iterations", "must be >= 1");
      a.max_iterations = static_cast<long>(*it);
    }
  }
  if (a.kind == AnalysisSpec::Kind::nonlinear) {
    if (deck.model == ElementModel::born)
      t->fail(
          "type",
          "the born model is not objective (it is the contrast of the rotation study): a nonlinear "
          "analysis needs lsma, cst or opt");
    if (auto steps = t->integer("load_steps")) {
      if (*steps < 1) t->fail("load_steps", "must be >= 1");
      a.load_steps = static_cast<long>(*steps);
    }
    a.forces = t->choice("forces", {"element", "node_frame"}).value_or("element") == "element"
                   ? AnalysisSpec::Forces::element
                   : AnalysisSpec::Forces::node_frame;
    if (a.forces == AnalysisSpec::Forces::node_frame && !has_rotation(deck.model))
      t->fail("forces", "node frames turn with phi, which the " + to_string(deck.model) +
                            " model does not have: use forces = \"element\"");
    a.tolerance = t->number("tolerance", a.tolerance);
    if (!(a.tolerance > 0 && a.tolerance < 1)) t->fail("tolerance", "must lie in (0, 1)");
    a.max_iterations = 25;
    if (auto it = t->integer("max_iterations")) {
      if (*it < 1 || *it > 100000)
        t->fail("max_iterations", "must lie in [1, 100000] (Newton iterations per solve)");
      a.max_iterations = static_cast<long>(*it);
    }
  }
  t->finish();
  if (a.kind != AnalysisSpec::Kind::dynamic && !deck.motions.empty())
    throw InputError(t->pos("type"),
                     "key 'analysis.type': [[motion]] histories need type = \"dynamic\"");
}

// Follower loads depend on the deformed shape: only the nonlinear analysis follows it.
void check_follower_loads(const Deck& deck) {
  for (std::size_t k = 0; k < deck.loads.size(); ++k)
    if (deck.loads[k].kind == LoadSpec::Kind::follower &&
        deck.analysis.kind != AnalysisSpec::Kind::nonlinear)
      throw InputError(deck.loads[k].type_pos,
                       "key 'load[" + std::to_string(k + 1) +
                           "].type': a follower load needs [analysis] type = \"nonlinear\"");
}

void read_fracture(const TomlTable& root, Deck& deck) {
  const auto t = root.table("fracture");
  if (!t) return;
  FractureSpec f;
  f.pos = t->table_pos();
  if (auto m = t->choice("measure", {"normal", "principal"}))
    f.measure = *m == "normal" ? StrainMeasure::normal : StrainMeasure::principal;
  f.bonded_interfaces = t->boolean("bonded_interfaces").value_or(true);
  f.contact = t->boolean("contact").value_or(true);
  f.weibull_modulus = t->number("weibull_modulus", 0.0);
  if (!(f.weibull_modulus >= 0) || std::isinf(f.weibull_modulus))
    t->fail("weibull_modulus",
            "must be a finite number >= 0 (0: every spring of a material has its critical_strain)");
  if (auto seed = t->integer("weibull_seed")) {
    if (*seed < 0) t->fail("weibull_seed", "must be >= 0");
    f.weibull_seed = static_cast<long>(*seed);
  }
  t->finish();
  if (deck.analysis.kind != AnalysisSpec::Kind::dynamic)
    throw InputError(f.pos, "[fracture]: spring breaking needs [analysis] type = \"dynamic\"");
  if (deck.model == ElementModel::born)
    throw InputError(f.pos,
                     "[fracture]: element = \"born\" cannot break (its springs are not made of "
                     "triangles); use lsma, opt or cst");
  bool breakable = false;
  for (const auto& m : deck.materials) breakable = breakable || m.material.critical_strain > 0;
  if (!breakable)
    throw InputError(
        f.pos, "[fracture]: no material can break (give a [[material]] a critical_strain > 0)");
  deck.fracture = f;
}

void read_output(const TomlTable& root, Deck& deck) {
  const auto t = root.table("output");
  if (!t) return;
  deck.output.vtu = t->boolean("vtu").value_or(true);
  for (const char* key : {"vtu_interval", "csv_interval"})
    if (auto v = t->integer(key)) {
      if (*v < 0 || (*v == 0 && std::string(key) == "csv_interval"))
        t->fail(key,
                std::string("must be ") + (std::string(key) == "csv_interval" ? ">= 1" : ">= 0"));
      (std::string(key) == "vtu_interval" ? deck.output.vtu_interval : deck.output.csv_interval) =
          static_cast<long>(*v);
    }
  t->finish();
}

}  // namespace

Deck parse_deck(const std::string& toml_text, const std::string& path) {
  toml::table tbl;
  try {
    tbl = toml::parse(toml_text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(source_pos(path, e.source()),
                     "TOML syntax error: " + std::string(e.description()));
  }
  Deck deck;
  deck.path = path;
  const TomlTable root(tbl, path, "");
  deck.title = root.string("title").value_or("");
  read_model(root, deck);  // first: the plane state decides the admissible nu
  read_materials(root, deck);
  read_mesh(root, deck);
  read_sets(root, deck);
  read_supports(root, deck);
  read_loads(root, deck);
  read_probes(root, deck);
  read_motions(root, deck);
  read_analysis(root, deck);
  check_follower_loads(deck);
  read_fracture(root, deck);
  read_output(root, deck);
  root.finish();
  return deck;
}

Deck read_deck(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourcePos{path, 0, 0}, "cannot open deck file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_deck(text.str(), path);
}

nlohmann::json Deck::resolved() const {
  using nlohmann::json;
  json j;
  j["title"] = title;
  j["model"] = {
      {"element", to_string(model)}, {"plane", to_string(plane)}, {"thickness", thickness}};
  for (const auto& m : materials)
    j["material"].push_back({{"name", m.material.name},
                             {"region", m.region},
                             {"E", m.material.E},
                             {"nu", m.material.nu},
                             {"density", m.material.density},
                             {"critical_strain", m.material.critical_strain}});
  if (mesh.kind == MeshSpec::Kind::gmsh) {
    j["mesh"] = {{"kind", "gmsh"}, {"file", mesh.file}};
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
  j["sets"] = json::object();
  for (const auto& s : sets) {
    if (s.kind == NodeSetSpec::Kind::group) j["sets"][s.name] = {{"group", s.group}};
    if (s.kind == NodeSetSpec::Kind::box) j["sets"][s.name] = {{"box", s.box}};
    if (s.kind == NodeSetSpec::Kind::nearest) j["sets"][s.name] = {{"nearest", s.point}};
  }
  j["support"] = json::array();
  for (const auto& s : supports) {
    json e = {{"set", s.set.name}};
    const char* n[3] = {"u", "v", "phi"};
    for (int k = 0; k < 3; ++k)
      if (s.value[k]) e[n[k]] = *s.value[k];
    j["support"].push_back(e);
  }
  j["load"] = json::array();
  for (const auto& l : loads) {
    json e = {{"set", l.set.name}, {"type", to_string(l.kind)}, {"time", to_json(l.time)}};
    if (l.kind == LoadSpec::Kind::traction) {
      e["tx"] = l.tx;
      e["ty"] = l.ty;
    } else if (l.kind == LoadSpec::Kind::follower) {
      e["q"] = l.q;
    } else {
      e["fx"] = l.fx;
      e["fy"] = l.fy;
      e["moment"] = l.moment;
    }
    j["load"].push_back(e);
  }
  j["probe"] = json::array();
  for (const auto& p : probes)
    j["probe"].push_back({{"name", p.name},
                          {"set", p.set.name},
                          {"quantity", to_string(p.quantity)},
                          {"stat", to_string(p.stat)}});
  j["motion"] = json::array();
  for (const auto& m : motions)
    j["motion"].push_back(
        {{"set", m.set.name},
         {"dof", m.dof == 0   ? "u"
                 : m.dof == 1 ? "v"
                              : "phi"},
         {"kind", m.kind == MotionSpec::Kind::velocity ? "velocity" : "displacement"},
         {"value", m.value},
         {"time", to_json(m.time)}});
  j["analysis"] = {{"type", to_string(analysis.kind)}};
  if (analysis.kind == AnalysisSpec::Kind::dynamic) {
    j["analysis"]["end_time"] = analysis.end_time;
    j["analysis"]["dt"] = analysis.dt;
    j["analysis"]["mass_damping"] = analysis.mass_damping;
  }
  if (analysis.kind == AnalysisSpec::Kind::relaxation ||
      analysis.kind == AnalysisSpec::Kind::nonlinear) {
    j["analysis"]["tolerance"] = analysis.tolerance;
    j["analysis"]["max_iterations"] = analysis.max_iterations;
  }
  if (analysis.kind == AnalysisSpec::Kind::nonlinear) {
    j["analysis"]["load_steps"] = analysis.load_steps;
    j["analysis"]["forces"] = to_string(analysis.forces);
  }
  if (fracture)
    j["fracture"] = {
        {"measure", fracture->measure == StrainMeasure::normal ? "normal" : "principal"},
        {"bonded_interfaces", fracture->bonded_interfaces},
        {"contact", fracture->contact},
        {"weibull_modulus", fracture->weibull_modulus},
        {"weibull_seed", fracture->weibull_seed}};
  j["output"] = {{"vtu", output.vtu},
                 {"vtu_interval", output.vtu_interval},
                 {"csv_interval", output.csv_interval}};
  return j;
}

}  // namespace lsma

#include "lsma/run/problem.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>

#include "lsma/io/key_table.hpp"
#include "lsma/io/utf8.hpp"
#include "lsma/mapping/spring_mapping.hpp"
#include "lsma/mesh/boundary_edges.hpp"
#include "lsma/mesh/gmsh_reader.hpp"
#include "lsma/mesh/node_sets.hpp"
#include "lsma/mesh/structured_mesh.hpp"
#include "lsma/run/run_control.hpp"

namespace lsma {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string group_list(const TriMesh& mesh) {
  std::string s;
  for (const auto& [name, ids] : mesh.node_groups) s += (s.empty() ? "" : ", ") + name;
  return s.empty() ? "none" : s;
}

std::vector<int> select_nodes(const NodeSetSpec& spec, const TriMesh& mesh, const SceneTurn& turn) {
  std::vector<int> ids;
  switch (spec.kind) {
    case NodeSetSpec::Kind::group: {
      const auto it = mesh.node_groups.find(spec.group);
      if (it == mesh.node_groups.end())
        throw InputError(spec.pos, "key 'sets." + spec.name + ".group': the mesh has no group \"" +
                                       spec.group + "\" (its groups: " + group_list(mesh) + ")");
      ids = it->second;
      break;
    }
    case NodeSetSpec::Kind::box: {
      const auto b = turn.box(spec.box);
      ids = nodes_in_box(mesh, b[0], b[1], b[2], b[3]);
      if (ids.empty())
        throw InputError(spec.pos,
                         "key 'sets." + spec.name + ".box': no lattice point lies in the box");
      break;
    }
    case NodeSetSpec::Kind::nearest: {
      const auto q = turn.point(spec.point[0], spec.point[1]);
      ids = {nearest_node(mesh, q[0], q[1])};
      break;
    }
  }
  return ids;
}

// A set named in the deck: a [sets] entry, else a group of the mesh of that name.
const std::vector<int>& resolve_set(const SetRef& ref, const Deck& deck, const TriMesh& mesh,
                                    std::map<std::string, std::vector<int>>& sets,
                                    const std::string& key) {
  if (auto it = sets.find(ref.name); it != sets.end()) return it->second;
  for (const auto& spec : deck.sets)
    if (spec.name == ref.name)
      return sets[ref.name] = select_nodes(spec, mesh, scene_turn(deck.mesh));
  if (auto it = mesh.node_groups.find(ref.name); it != mesh.node_groups.end())
    return sets[ref.name] = it->second;
  std::string defined;
  for (const auto& spec : deck.sets) defined += (defined.empty() ? "" : ", ") + spec.name;
  throw InputError(ref.pos, "key '" + key + "': \"" + ref.name + "\" is neither a set of [sets] (" +
                                (defined.empty() ? "none" : defined) +
                                ") nor a group of the mesh (" + group_list(mesh) + ")");
}

// The deck's own spec structs, turned into the types of mesh/, fem/ and bc/.
RectangleSpec rectangle_of(const RectangleMeshSpec& r) {
  return RectangleSpec{r.x0, r.y0, r.lx, r.ly, r.nx, r.ny, r.diagonal};
}

Material material_of(const MaterialSpec& m) {
  return Material{m.name,
                  m.E,
                  m.nu,
                  m.density,
                  m.critical_strain,
                  m.tensile_strength,
                  m.fracture_energy,
                  m.rate_law,
                  m.equivalent_strain};
}

}  // namespace

std::array<double, 2> SceneTurn::point(double x, double y) const {
  const double dx = x - cx, dy = y - cy;
  return {cx + (cos * dx - sin * dy), cy + (sin * dx + cos * dy)};
}

std::array<double, 2> SceneTurn::vector(double x, double y) const {
  return {cos * x - sin * y, sin * x + cos * y};
}

std::array<double, 4> SceneTurn::box(const std::array<double, 4>& b) const {
  const auto p = point(b[0], b[1]), q = point(b[2], b[3]);
  return {std::min(p[0], q[0]), std::min(p[1], q[1]), std::max(p[0], q[0]), std::max(p[1], q[1])};
}

std::pair<int, double> SceneTurn::dof(int d) const {
  if (d == 2) return {2, 1.0};
  const auto e = d == 0 ? vector(1, 0) : vector(0, 1);  // exactly +-e_x or +-e_y
  return e[0] != 0 ? std::pair<int, double>{0, e[0]} : std::pair<int, double>{1, e[1]};
}

SceneTurn scene_turn(const MeshSpec& mesh) {
  // A multiple of 90 degrees (the deck reader checks it): cos and sin are exactly 0 or +-1.
  const long quarter = ((std::lround(mesh.rotate / 90.0) % 4) + 4) % 4;
  const double c[4] = {1, 0, -1, 0}, s[4] = {0, 1, 0, -1};
  return {c[quarter], s[quarter], mesh.rotate_about[0], mesh.rotate_about[1]};
}

TimeFunction time_function(const TimeFunctionSpec& f) {
  switch (f.kind) {
    case TimeFunctionKind::constant:
      return TimeFunction::constant_one();
    case TimeFunctionKind::ramp:
      return TimeFunction::ramp(f.t0, f.t1);
    case TimeFunctionKind::step:
      return TimeFunction::step(f.t0);
    case TimeFunctionKind::table:
      return TimeFunction::table(f.times, f.values);
  }
  return TimeFunction::constant_one();
}

nlohmann::json summary_header(const Problem& p) {
  nlohmann::json j;
  j["lsma_version"] = LSMA_VERSION;
  // File names and options are bytes, JSON is UTF-8 (io/utf8.hpp): a name that is not UTF-8
  // is written with U+FFFD in place of its stray bytes.
  j["deck"] = valid_utf8(p.deck.path);
  // Absolute, so that `lsma crack DIR` rebuilds the lattice from any working folder.
  if (!p.deck.path.empty() && p.deck.path.front() != '<')
    j["deck_file"] = valid_utf8(std::filesystem::absolute(p.deck.path).lexically_normal().string());
  j["threads"] = omp_get_max_threads();
  j["wait_policy"] = wait_policy();          // of the OpenMP runtime (run/run_control.hpp)
  j["overrides"] = nlohmann::json::array();  // lsma run --set, as given, applied in this order
  for (const std::string& o : p.deck.overrides) j["overrides"].push_back(valid_utf8(o));
  j["nodes"] = p.lattice.n_nodes();
  j["springs"] = p.lattice.n_springs();
  j["triangles"] = p.mesh.n_tris();
  j["model"] = to_string(p.fe.model);
  j["resolved_deck"] = p.deck.resolved();
  j["mapping"] = {{"max_block_row_sum", p.max_block_row_sum}};
  return j;
}

TriMesh build_mesh(const Deck& deck) {
  TriMesh mesh = deck.mesh.kind == MeshSpec::Kind::gmsh
                     ? read_gmsh(deck.mesh.file)
                     : rectangle_mesh(rectangle_of(deck.mesh.rectangle));
  if (deck.mesh.rotate != 0.0) {
    const SceneTurn turn = scene_turn(deck.mesh);
    for (int a = 0; a < mesh.n_nodes(); ++a) {
      const auto p = turn.point(mesh.x[a], mesh.y[a]);
      mesh.x[a] = p[0];
      mesh.y[a] = p[1];
    }
  }
  return mesh;
}

std::vector<Material> region_materials(const Deck& deck, const TriMesh& mesh) {
  std::vector<Material> out;
  for (std::size_t k = 0; k < deck.materials.size(); ++k) {
    const auto& spec = deck.materials[k];
    if (spec.region.empty()) continue;
    bool found = false;
    for (const auto& r : mesh.region_names) found = found || r == spec.region;
    if (!found) {
      std::string names;
      for (const auto& r : mesh.region_names)
        if (!r.empty()) names += (names.empty() ? "\"" : ", \"") + r + "\"";
      // The message names the key, as every deck error does; a rectangle has one unnamed region.
      throw InputError(spec.pos, "key 'material[" + std::to_string(k + 1) +
                                     "].region': the mesh has no region \"" + spec.region +
                                     "\" (its regions: " + (names.empty() ? "none named" : names) +
                                     ")");
    }
  }
  for (const auto& r : mesh.region_names) {
    const MaterialSpec* chosen = nullptr;
    for (const auto& spec : deck.materials)
      if (spec.region == r) chosen = &spec;
    if (!chosen)
      for (const auto& spec : deck.materials)
        if (spec.region.empty()) chosen = &spec;
    if (!chosen)
      throw InputError(deck.mesh.pos, "mesh region \"" + r +
                                          "\" has no material: add a [[material]] "
                                          "with region = \"" +
                                          r + "\" or one without 'region'");
    out.push_back(material_of(*chosen));
  }
  return out;
}

namespace {
// A softening material's triangles must be smaller than 2 l_ch = 2 E G_F / f_t^2, or their
// softening would snap back within one triangle (docs/fracture.md §5).
void check_softening_sizes(const Deck& deck, const TriMesh& mesh) {
  for (std::size_t k = 0; k < deck.materials.size(); ++k) {
    const MaterialSpec& m = deck.materials[k];
    if (!(m.tensile_strength > 0 && m.fracture_energy > 0)) continue;
    const double limit = 2 * m.E * m.fracture_energy / (m.tensile_strength * m.tensile_strength);
    double longest = 0;
    for (int e = 0; e < mesh.n_tris(); ++e) {
      const std::string& r = mesh.region_names[mesh.tri_region[e]];
      bool named = false;
      for (const auto& spec : deck.materials) named = named || (spec.region == r && !r.empty());
      if (!(m.region.empty() ? !named : m.region == r)) continue;
      const auto& t = mesh.tri[e];
      for (int c = 0; c < 3; ++c) {
        const int a = t[c], b = t[(c + 1) % 3];
        longest = std::max(longest, std::hypot(mesh.x[b] - mesh.x[a], mesh.y[b] - mesh.y[a]));
      }
    }
    if (longest >= limit)
      throw InputError(m.pos, "key 'material[" + std::to_string(k + 1) +
                                  "].fracture_energy': a triangle side of " + num(longest) +
                                  " m reaches 2 l_ch = 2 E G_F / f_t^2 = " + num(limit) +
                                  " m, where the softening would snap back within one triangle "
                                  "(docs/fracture.md §5): refine the mesh below " +
                                  num(limit) + " m");
  }
}
}  // namespace

Problem build_problem(const Deck& deck) {
  Problem p;
  p.deck = deck;
  auto t0 = std::chrono::steady_clock::now();
  p.mesh = build_mesh(deck);
  p.times.mesh = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  p.fe.model = deck.model;
  p.fe.plane = deck.plane;
  p.fe.thickness = deck.thickness;
  p.fe.region_material = region_materials(deck, p.mesh);
  check_softening_sizes(deck, p.mesh);
  MappingResult mapped = map_fe_to_springs(p.mesh, p.fe);
  p.lattice = std::move(mapped.lattice);
  p.max_block_row_sum = mapped.max_block_row_sum;
  p.times.mapping = seconds_since(t0);

  // Every [sets] entry is resolved, named or not, so that a typo in an unused set (an unknown
  // group, an empty box) is reported rather than silently ignored.
  for (const auto& spec : deck.sets)
    resolve_set(SetRef{spec.name, spec.pos}, deck, p.mesh, p.sets, "sets." + spec.name);

  // Directions turn with the scene: a support, motion or load along x of the deck acts along
  // the turned x axis (a quarter turn maps it onto +-u or +-v exactly).
  const SceneTurn turn = scene_turn(deck.mesh);
  p.bc = BoundaryConditions(p.mesh.n_nodes());
  for (std::size_t k = 0; k < deck.supports.size(); ++k) {
    const auto& s = deck.supports[k];
    const auto& nodes =
        resolve_set(s.set, deck, p.mesh, p.sets, "support[" + std::to_string(k + 1) + "].set");
    std::array<std::optional<double>, 3> value;
    for (int d = 0; d < 3; ++d)
      if (s.value[d]) {
        const auto [dof, sign] = turn.dof(d);
        value[dof] = sign * *s.value[d];
      }
    for (int d = 0; d < 3; ++d)
      if (value[d]) add_support(p.bc, nodes, d, *value[d]);
  }
  for (std::size_t k = 0; k < deck.loads.size(); ++k) {
    const auto& l = deck.loads[k];
    const std::string key = "load[" + std::to_string(k + 1) + "].set";
    const auto& nodes = resolve_set(l.set, deck, p.mesh, p.sets, key);
    if (l.kind == LoadSpec::Kind::follower) {
      p.follower_loads.push_back(follower_load_on(p.mesh, p.lattice, nodes, l.q));
      if (p.follower_loads.back().edges.empty())
        throw InputError(l.set.pos, "key '" + key + "': set \"" + l.set.name +
                                        "\" holds no boundary edge (a follower load needs two "
                                        "neighbouring boundary points)");
      continue;
    }
    BoundaryConditions one(p.mesh.n_nodes());  // this load alone, for its time function
    const auto f = turn.vector(l.fx, l.fy), tr = turn.vector(l.tx, l.ty);
    switch (l.kind) {
      case LoadSpec::Kind::total:
        add_total_load(one, nodes, f[0], f[1], l.moment);
        break;
      case LoadSpec::Kind::nodal:
        add_nodal_load(one, nodes, f[0], f[1], l.moment);
        break;
      case LoadSpec::Kind::traction:
        if (add_edge_traction(one, p.mesh, p.lattice, nodes, tr[0], tr[1], deck.thickness) == 0)
          throw InputError(l.set.pos, "key '" + key + "': set \"" + l.set.name +
                                          "\" holds no boundary edge (a traction needs two "
                                          "neighbouring boundary points)");
        break;
      case LoadSpec::Kind::follower:
        break;  // above
    }
    TimedLoad timed;
    timed.fn = time_function(l.time);
    for (int a = 0; a < p.mesh.n_nodes(); ++a) {
      p.bc.fx[a] += one.fx[a];
      p.bc.fy[a] += one.fy[a];
      p.bc.moment[a] += one.moment[a];
      if (one.fx[a] != 0.0 || one.fy[a] != 0.0 || one.moment[a] != 0.0) {
        timed.node.push_back(a);
        timed.fx.push_back(one.fx[a]);
        timed.fy.push_back(one.fy[a]);
        timed.moment.push_back(one.moment[a]);
      }
    }
    p.timed_loads.push_back(std::move(timed));
  }
  // Supports hold their DOFs at the prescribed value for the whole of a dynamic run: the
  // lattice starts there, and the history is constant.
  for (const auto& pd : p.bc.prescribed) {
    double* x[3] = {p.lattice.nodes.u.data(), p.lattice.nodes.v.data(), p.lattice.nodes.phi.data()};
    x[pd.dof][pd.node] = pd.value;
  }
  for (int d = 0; d < 3; ++d) {
    PrescribedMotion hold{PrescribedMotion::Kind::displacement, {}, d, 0.0, {}};
    for (const auto& pd : p.bc.prescribed)
      if (pd.dof == d) hold.nodes.push_back(pd.node);
    if (!hold.nodes.empty()) p.motions.push_back(std::move(hold));
  }
  for (std::size_t k = 0; k < deck.motions.size(); ++k) {
    const auto& m = deck.motions[k];
    const auto& nodes =
        resolve_set(m.set, deck, p.mesh, p.sets, "motion[" + std::to_string(k + 1) + "].set");
    const auto [dof, sign] = turn.dof(static_cast<int>(m.dof));
    p.motions.push_back({m.kind, nodes, dof, sign * m.value, time_function(m.time)});
  }
  // Rigid walls: geometry and motion turn with the scene; the candidates are the boundary
  // points (of the wall's set) with a tributary length along the wall.
  for (std::size_t k = 0; k < deck.walls.size(); ++k) {
    const WallSpec& ws = deck.walls[k];
    RigidWall w;
    w.name = ws.name;
    w.segment = ws.segment;
    if (ws.segment) {
      w.a = turn.point(ws.from[0], ws.from[1]);
      w.b = turn.point(ws.to[0], ws.to[1]);
      const double dx = w.b[0] - w.a[0], dy = w.b[1] - w.a[1], l = std::hypot(dx, dy);
      w.normal = {-dy / l, dx / l};
    } else {
      w.a = w.b = turn.point(ws.point[0], ws.point[1]);
      const auto n = turn.vector(ws.normal[0], ws.normal[1]);
      const double l = std::hypot(n[0], n[1]);
      w.normal = {n[0] / l, n[1] / l};
    }
    w.stiffness = ws.stiffness > 0 ? ws.stiffness : default_wall_stiffness(deck, p.mesh);
    w.friction = ws.friction;
    w.free = ws.mass > 0;
    w.kind = ws.kind;
    w.amplitude = turn.vector(ws.value[0], ws.value[1]);
    w.fn = time_function(ws.time);
    w.mass = ws.mass;
    w.ground_stiffness = ws.ground_stiffness;
    w.initial_velocity = turn.vector(ws.initial_velocity[0], ws.initial_velocity[1]);
    const std::string key = "wall[" + std::to_string(k + 1) + "].set";
    const std::vector<int>* set =
        ws.set ? &resolve_set(*ws.set, deck, p.mesh, p.sets, key) : nullptr;
    if (assign_contact_points(w, p.mesh, set) == 0)
      throw InputError(ws.set ? ws.set->pos : ws.pos,
                       "key '" + (ws.set ? key : "wall[" + std::to_string(k + 1) + "]") +
                           "': no boundary point " +
                           (ws.set ? "of set \"" + ws.set->name + "\" " : std::string()) +
                           "has a boundary edge along the wall (nothing could touch it)");
    p.walls.push_back(std::move(w));
  }
  for (const auto& s : deck.stops) p.stop_boxes.push_back(turn.box(s.box));
  for (std::size_t k = 0; k < deck.probes.size(); ++k) {
    const auto& probe = deck.probes[k];
    if (!probe.wall.empty()) continue;  // a wall's probe (the deck reader checked the name)
    const std::string key = "probe[" + std::to_string(k + 1) + "].set";
    const auto& nodes = resolve_set(probe.set, deck, p.mesh, p.sets, key);
    // Checked here, with the key, rather than after the solve in evaluate_probe.
    if (probe.quantity == ProbeSpec::Quantity::section_rotation) {
      bool two_y = false;
      for (int a : nodes) two_y = two_y || p.mesh.y[a] != p.mesh.y[nodes.front()];
      if (!two_y)
        throw InputError(probe.set.pos, "key '" + key +
                                            "': section_rotation needs points at two "
                                            "different y in set \"" +
                                            probe.set.name + "\"");
    }
  }
  for (int a = 0; a < p.mesh.n_nodes(); ++a) p.lattice.nodes.fixed[a] = 0;
  for (const auto& pd : p.bc.prescribed)
    p.lattice.nodes.fixed[pd.node] |= static_cast<std::uint8_t>(1u << pd.dof);
  return p;
}

double default_wall_stiffness(const Deck& deck, const TriMesh& mesh) {
  double E = 0;
  for (const auto& m : deck.materials) E = std::max(E, m.E);
  const auto edges = boundary_edges(mesh);
  double h = 0;
  for (const auto& e : edges)
    h += std::hypot(mesh.x[e[1]] - mesh.x[e[0]], mesh.y[e[1]] - mesh.y[e[0]]);
  h /= std::max<std::size_t>(1, edges.size());
  return 10.0 * E * deck.thickness / h;
}

FractureOptions fracture_options(const Problem& p) {
  LSMA_REQUIRE(p.deck.fracture.has_value(), "fracture_options: the deck has no [fracture]");
  const FractureSpec& fs = *p.deck.fracture;
  FractureOptions fo;
  fo.measure = fs.measure;
  fo.contact = fs.contact;
  fo.strength.bonded_interfaces = fs.bonded_interfaces;
  fo.strength.weibull_modulus = fs.weibull_modulus;
  fo.strength.weibull_seed = static_cast<std::uint64_t>(fs.weibull_seed);
  for (const Material& m : p.fe.region_material) {
    fo.strength.critical_strain_by_region.push_back(m.critical_strain);
    fo.softening_by_region.push_back(softening_law(m, p.deck.plane));
  }
  return fo;
}

SofteningLaw softening_law(const Material& m, PlaneState plane) {
  return {m.name,
          m.E,
          m.tensile_strength,
          m.fracture_energy,
          m.rate_law,
          m.equivalent_strain,
          m.nu,
          plane == PlaneState::strain};
}

}  // namespace lsma

#include "lsma/fracture/fracture.hpp"

#include <cmath>
#include <utility>

#include "lsma/core/error.hpp"

namespace lsma {

Fracture::Fracture(const Lattice& lat, const TriMesh& mesh, const FractureOptions& options)
    : Fracture(lat, mesh, spring_critical_strains(lat, options.strength), options) {}

Fracture::Fracture(const Lattice& lat, const TriMesh& mesh, std::vector<double> critical_strain,
                   const FractureOptions& options, const TriMesh* principal_mesh)
    : pass_(lat, principal_mesh ? *principal_mesh : mesh, std::move(critical_strain),
            options.measure),
      contact_on_(options.contact),
      release_(options.release_triangles),
      elements_(lat.elements) {
  // Both are the caller's to ensure: the deck refuses fracture with the Born model, and the
  // run maps the triangle blocks before it builds the fracture.
  LSMA_REQUIRE(
      lat.springs_from_triangles,
      "fracture: the Born model's springs are not made of triangle blocks; use lsma, opt or cst");
  LSMA_REQUIRE(elements_.n_tris() == mesh.n_tris(),
               "fracture: the lattice carries no triangle blocks of this mesh "
               "(mapping/element_blocks.hpp, add_element_blocks)");
  const int m = lat.n_springs();
  intact_k_n_.resize(static_cast<std::size_t>(m));
  for (int s = 0; s < m; ++s) intact_k_n_[s] = spring_frame_stiffness(lat, s).k_n;
  spring_tris_.assign(static_cast<std::size_t>(m), {-1, -1});
  live_tris_.assign(static_cast<std::size_t>(m), 0);
  released_.assign(elements_.tri.size(), 0);
  weight_.assign(elements_.tri.size(), 1.0);
  bool softens = false;
  for (const SofteningLaw& l : options.softening_by_region) softens = softens || l.softens();
  if (softens) {
    LSMA_REQUIRE(release_, "fracture: softening needs release_triangles");
    softening_.emplace(elements_, lat.nodes, mesh.tri_region, options.softening_by_region);
  }
  for (std::size_t e = 0; e < elements_.tri.size(); ++e)
    for (int s : elements_.spring[e]) {
      auto& slot = spring_tris_[s];
      (slot[0] < 0 ? slot[0] : slot[1]) = static_cast<int>(e);
      ++live_tris_[s];
    }
}

namespace {
// The block of triangle e in lattice spring s: pair k of ElementBlocks is (a, b) = (0,1),
// (0,2),(1,0),(1,2),(2,0),(2,1); a lattice spring's block is S_ij, i < j. k is the edge.
const double* triangle_block(const ElementBlocks& eb, const Lattice& lat, int e, int k) {
  static constexpr int pair_index[3][3] = {{-1, 0, 1}, {2, -1, 3}, {4, 5, -1}};
  const auto& t = eb.tri[e];
  const int s = eb.spring[e][k];
  int a = k, b = (k + 1) % 3;
  if (t[a] != lat.springs.i[s]) std::swap(a, b);
  return &eb.block[54 * static_cast<std::size_t>(e) + 9 * pair_index[a][b]];
}
}  // namespace

// Takes triangle e's damage from omega = before to after < 1: (after - before) of its blocks
// leave its three springs.
void Fracture::damage_triangle(Lattice& lat, int e, double before, double after) {
  const double d = after - before;
  for (int k = 0; k < 3; ++k) {
    const double* Se = triangle_block(elements_, lat, e, k);
    double* S = &lat.springs.block[9 * static_cast<std::size_t>(elements_.spring[e][k])];
    for (int q = 0; q < 9; ++q) S[q] -= d * Se[q];
  }
  weight_[e] = 1.0 - after;
}

// Subtracts what is left of triangle e's blocks (weight_[e] of them) from its three springs.
void Fracture::release_triangle(Lattice& lat, int e, const double* u, const double* v,
                                const double* phi, double time, long step, bool by_softening) {
  released_[e] = 1;
  if (!by_softening) last_released_.emplace_back(e, weight_[e]);
  const double w = weight_[e];
  weight_[e] = 0.0;
  for (int k = 0; k < 3; ++k) {
    const int s = elements_.spring[e][k];
    const double* Se = triangle_block(elements_, lat, e, k);
    double* S = &lat.springs.block[9 * static_cast<std::size_t>(s)];
    if (--live_tris_[s] == 0) {
      for (int q = 0; q < 9; ++q) S[q] = 0.0;  // exactly nothing left, not round-off
      if (lat.springs.state[s] == SpringState::intact) {
        lat.springs.state[s] = SpringState::broken;
        log_.push_back(make_break_event(lat, s, time, step,
                                        pass_.strain(lat, s, u, v, phi, pass_.measure()),
                                        pass_.critical_strain()[s], BreakMode::released));
        if (contact_on_)
          contact_.add(lat, s, intact_k_n_[s], u,
                       v);  // a released spring resists interpenetration too
      }
    } else {
      for (int q = 0; q < 9; ++q) S[q] -= w * Se[q];
    }
  }
}

void Fracture::break_spring(Lattice& lat, int s, const double* u, const double* v,
                            const double* phi, double strain, double threshold, double load_factor,
                            long event) {
  last_released_.clear();
  last_damaged_.clear();
  LSMA_REQUIRE(lat.springs.state[s] == SpringState::intact, "break_spring: the spring is broken");
  lat.springs.state[s] = SpringState::broken;
  log_.push_back(make_break_event(
      lat, s, load_factor, event, strain, threshold,
      pass_.measure() == StrainMeasure::normal ? BreakMode::normal : BreakMode::principal));
  last_broken_ = 1;
  if (contact_on_) contact_.add(lat, s, intact_k_n_[s], u, v);
  if (!release_) return;
  for (int e : spring_tris_[s])
    if (e >= 0 && !released_[e]) release_triangle(lat, e, u, v, phi, load_factor, event, false);
  reweigh_frames(lat);
}

void Fracture::raise_damage(Lattice& lat, int e, double omega, const double* u, const double* v,
                            const double* phi, double load_factor, long event) {
  last_released_.clear();
  last_damaged_.clear();
  last_broken_ = 0;
  LSMA_REQUIRE(!released_[e] && omega > 1.0 - weight_[e],
               "raise_damage: damage only grows, on a triangle not yet released");
  const double before = 1.0 - weight_[e];
  last_damaged_.push_back({e, before, omega});
  if (omega >= 1.0)
    release_triangle(lat, e, u, v, phi, load_factor, event, true);
  else
    damage_triangle(lat, e, before, omega);
  reweigh_frames(lat);
}

// The springs' share of stiffness left, for the chord frames: the mean weight of their
// triangles (1 - omega, 0 released; a spring on the boundary has one). Only the springs of
// the triangles the last change touched.
void Fracture::reweigh_frames(Lattice& lat) const {
  if (!softening_) return;
  if (lat.springs.frame_weight.empty()) lat.springs.frame_weight.assign(lat.n_springs(), 1.0);
  auto reweigh = [&](int tri) {
    for (int s : elements_.spring[tri]) {
      double sum = 0;
      int count = 0;
      for (int e : spring_tris_[s])
        if (e >= 0) sum += weight_[e], ++count;
      lat.springs.frame_weight[s] = count > 0 ? sum / count : 0.0;
    }
  };
  for (const DamageStep& d : last_damaged_) reweigh(d.triangle);
  for (const auto& r : last_released_) reweigh(r.first);
}

void Fracture::apply_damage(Lattice& lat, const std::vector<DamageStep>& steps,
                            const std::vector<TriangleSofteningState>& states, const double* u,
                            const double* v, const double* phi, double time, long step) {
  LSMA_REQUIRE(softening_ && states.size() == steps.size(),
               "apply_damage: a state per damage step, on a fracture that softens");
  last_released_.clear();
  last_broken_ = 0;
  last_damaged_ = steps;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const DamageStep& d = steps[k];
    LSMA_REQUIRE(!released_[d.triangle] && d.before == softening_->damage(d.triangle) &&
                     states[k].omega == d.after,
                 "apply_damage: a damage step that does not start from the triangle's damage");
    softening_->set_state(d.triangle, states[k]);
  }
  take_damage_steps(lat, u, v, phi, time, step);
}

// The softening triangles of last_damaged_ damaged, or released at omega = 1, in its order;
// then the frames of their springs reweighed.
void Fracture::take_damage_steps(Lattice& lat, const double* u, const double* v, const double* phi,
                                 double time, long step) {
  for (const DamageStep& d : last_damaged_) {
    if (d.after >= 1.0)
      release_triangle(lat, d.triangle, u, v, phi, time, step, true);
    else
      damage_triangle(lat, d.triangle, d.before, d.after);
  }
  reweigh_frames(lat);
}

int Fracture::break_pass(Lattice& lat, const double* u, const double* v, const double* phi,
                         double time, long step, const double* vu, const double* vv) {
  const std::size_t first = log_.size();
  last_released_.clear();
  last_damaged_.clear();
  const int n = pass_.run(lat, u, v, phi, time, step, log_);
  last_broken_ = n;
  if (n > 0) {
    if (contact_on_)
      for (std::size_t k = first; k < log_.size(); ++k)
        contact_.add(lat, log_[k].spring, intact_k_n_[log_[k].spring], u, v);
    if (!release_) return n;
    const std::size_t broken_end = log_.size();
    for (std::size_t k = first; k < broken_end; ++k)
      for (int e : spring_tris_[log_[k].spring])
        if (e >= 0 && !released_[e]) release_triangle(lat, e, u, v, phi, time, step, false);
  }
  if (softening_) {
    softening_->update(u, v, released_, last_damaged_, vu, vv);
    take_damage_steps(lat, u, v, phi, time, step);
  }
  return n + static_cast<int>(last_damaged_.size());
}

void Fracture::save_state(StateWriter& out) const {
  std::vector<double> times, values;  // values per event: x, y, strain, threshold
  std::vector<long> steps;
  std::vector<int> springs;
  std::vector<std::uint8_t> modes;
  for (const BreakEvent& e : log_) {
    times.push_back(e.time);
    steps.push_back(e.step);
    springs.push_back(e.spring);
    values.insert(values.end(), {e.x, e.y, e.strain, e.threshold});
    modes.push_back(static_cast<std::uint8_t>(e.mode));
  }
  out.put("fracture.log.time", times);
  out.put("fracture.log.step", steps);
  out.put("fracture.log.spring", springs);
  out.put("fracture.log.values", values);
  out.put("fracture.log.mode", modes);
  out.put("fracture.released", released_);
  out.put("fracture.weight", weight_);
  out.put("fracture.live_triangles", live_tris_);
  contact_.save_state(out);
  if (softening_) softening_->save_state(out);
}

void Fracture::restore_state(const StateReader& in) {
  std::vector<double> times, values;
  std::vector<long> steps;
  std::vector<int> springs;
  std::vector<std::uint8_t> modes;
  in.get("fracture.log.time", times);
  const long n = static_cast<long>(times.size());
  in.get("fracture.log.step", steps, n);
  in.get("fracture.log.spring", springs, n);
  in.get("fracture.log.values", values, 4 * n);
  in.get("fracture.log.mode", modes, n);
  log_.resize(times.size());
  for (std::size_t k = 0; k < log_.size(); ++k) {
    if (springs[k] < 0 || springs[k] >= static_cast<int>(live_tris_.size()) || modes[k] > 2)
      throw InputError(in.source() + ": checkpoint break log entry " + std::to_string(k) +
                       " names no spring of this lattice");
    log_[k] = BreakEvent{.time = times[k],
                         .step = steps[k],
                         .spring = springs[k],
                         .x = values[4 * k],
                         .y = values[4 * k + 1],
                         .strain = values[4 * k + 2],
                         .threshold = values[4 * k + 3],
                         .mode = static_cast<BreakMode>(modes[k])};
  }
  in.get("fracture.released", released_, static_cast<long>(released_.size()));
  in.get("fracture.weight", weight_, static_cast<long>(weight_.size()));
  in.get("fracture.live_triangles", live_tris_, static_cast<long>(live_tris_.size()));
  contact_.restore_state(in);
  if (softening_) softening_->restore_state(in);
  // The last pass's lists belong to the step that made them; a continuation starts between
  // steps, where nothing reads them before the next pass rewrites them.
  last_released_.clear();
  last_damaged_.clear();
  last_broken_ = 0;
}

}  // namespace lsma

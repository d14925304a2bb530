#include "lsma/parallel/distributed_checkpoint.hpp"

#include <mpi.h>

#include <algorithm>
#include <array>
#include <string_view>

#include "lsma/core/error.hpp"

namespace lsma {

namespace {

// ExplicitDynamics::save_state's records by how they are laid out: per node (the names of
// its per-DOF arrays end in the DOF, those of its per-node sums in ".node"), per driven DOF,
// per loaded DOF; everything else is one value.
bool per_node(std::string_view name) {
  for (std::string_view dof : {".u", ".v", ".phi", ".node"})
    if (name.size() > dof.size() && name.substr(name.size() - dof.size()) == dof) return true;
  return false;
}
constexpr std::string_view reactions = "dynamics.reactions";
bool per_load(std::string_view name) {
  return name == "dynamics.load_now" || name == "dynamics.load_new";
}
// The ledger's sums the run keeps on rank 0 (distributed_run.cpp). (The damping's are per
// node.)
constexpr std::string_view external_work = "dynamics.external_work",
                           fracture_dissipation = "dynamics.fracture_dissipation",
                           softening_dissipation = "dynamics.softening_dissipation",
                           initial_total = "dynamics.initial_total";

// The number of the piece's driven DOFs: its work terms come driven first.
int local_driven(const DistributedPiece& piece) {
  return static_cast<int>(std::count_if(piece.places.begin(), piece.places.end(),
                                        [&](int r) { return r < piece.n_driven; }));
}

// The index of global spring s among the local springs (increasing), -1 if not there.
int local_spring(const std::vector<int>& springs, int s) {
  const auto it = std::lower_bound(springs.begin(), springs.end(), s);
  return it != springs.end() && *it == s ? static_cast<int>(it - springs.begin()) : -1;
}

}  // namespace

std::string distributed_checkpoint(const DistributedPiece& piece, const Deck& deck, Lattice& whole,
                                   const RunSums& sums, const LedgerCheck* check,
                                   const RunRecords* run) {
  MPI_Comm comm = MPI_COMM_WORLD;
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  const bool root = rank == 0;
  const int n = whole.n_nodes(), n_local = piece.lat.n_nodes();
  const RankPart& mine = piece.mine;

  // This rank's integrator's records, before anything reads its velocities (in the lean form
  // reading them forms them: the record says whether they were current, as in one process).
  StateWriter mine_out;
  piece.sim.save_state(mine_out);
  const StateReader local(mine_out.bytes(), "rank " + std::to_string(rank) + "'s state");

  // The per-node arrays, owned values gathered into global order: u, v, phi, then the
  // integrator's per-node records that hold values (the lean form leaves some empty).
  std::vector<std::string> node_records;
  std::vector<std::vector<double>> node_values = {piece.lat.nodes.u, piece.lat.nodes.v,
                                                  piece.lat.nodes.phi};
  for (const std::string& name : local.names()) {
    if (!per_node(name)) continue;
    std::vector<double> v;
    local.get(name, v);
    LSMA_REQUIRE(v.empty() || static_cast<int>(v.size()) == n_local,
                 "distributed checkpoint: record '" + name + "' is not per node");
    node_records.push_back(name);
    if (!v.empty()) node_values.push_back(std::move(v));
  }
  const int arrays = static_cast<int>(node_values.size());
  std::vector<double> send;
  for (const auto& values : node_values)
    for (int a : mine.owned) send.push_back(values[mine.local_index(a)]);
  std::vector<std::vector<int>> owned_of(ranks);
  std::vector<int> counts(ranks, 0), displs(ranks, 0);
  if (root) {
    for (int a = 0; a < n; ++a) owned_of[piece.part[a]].push_back(a);
    for (int q = 0; q < ranks; ++q) {
      counts[q] = arrays * static_cast<int>(owned_of[q].size());
      if (q > 0) displs[q] = displs[q - 1] + counts[q - 1];
    }
  }
  std::vector<double> received(root ? static_cast<std::size_t>(arrays) * n : 0);
  MPI_Gatherv(send.data(), static_cast<int>(send.size()), MPI_DOUBLE, received.data(),
              counts.data(), displs.data(), MPI_DOUBLE, 0, comm);

  // The work terms' records: per term its place and two values (driven: the reaction, 0;
  // loaded: the load's value now and new).
  std::vector<double> term_send;
  {
    std::vector<double> r, now, fresh;
    local.get(std::string(reactions), r);
    local.get("dynamics.load_now", now);
    local.get("dynamics.load_new", fresh);
    const int d = local_driven(piece);
    LSMA_REQUIRE(static_cast<int>(r.size()) == d && static_cast<int>(now.size() + r.size()) ==
                                                        static_cast<int>(piece.places.size()),
                 "distributed checkpoint: the integrator's terms are not the rank's work terms");
    for (int t = 0; t < static_cast<int>(piece.places.size()); ++t) {
      term_send.push_back(t < d ? r[t] : now[t - d]);
      term_send.push_back(t < d ? 0.0 : fresh[t - d]);
    }
  }
  const int my_terms = static_cast<int>(piece.places.size());
  std::vector<int> term_counts(ranks), term_displs(ranks, 0), places;
  MPI_Gather(&my_terms, 1, MPI_INT, term_counts.data(), 1, MPI_INT, 0, comm);
  const int n_terms = piece.n_driven + piece.n_loaded;
  if (root) {
    for (int q = 1; q < ranks; ++q) term_displs[q] = term_displs[q - 1] + term_counts[q - 1];
    places.resize(n_terms);
  }
  MPI_Gatherv(piece.places.data(), my_terms, MPI_INT, places.data(), term_counts.data(),
              term_displs.data(), MPI_INT, 0, comm);
  std::vector<double> term_values(root ? 2 * static_cast<std::size_t>(n_terms) : 0);
  for (int q = 0; q < ranks && root; ++q) {
    term_counts[q] *= 2;
    term_displs[q] *= 2;
  }
  MPI_Gatherv(term_send.data(), static_cast<int>(term_send.size()), MPI_DOUBLE, term_values.data(),
              term_counts.data(), term_displs.data(), MPI_DOUBLE, 0, comm);

  // The softening triangles' histories from the ranks that decide them (see the header), in
  // increasing triangle id per rank.
  const TriangleSoftening* softening = piece.fracture ? piece.fracture->softening() : nullptr;
  std::vector<double> histories;  // rank 0: per triangle of the whole lattice
  if (softening) {
    std::vector<double> history_send;
    for (std::size_t t = 0; t < mine.triangles.size(); ++t)
      if (std::binary_search(mine.decided_triangles.begin(), mine.decided_triangles.end(),
                             mine.triangles[t]))
        history_send.push_back(softening->history(static_cast<int>(t)));
    const int my_count = static_cast<int>(history_send.size());
    std::vector<int> history_counts(ranks), history_displs(ranks, 0);
    MPI_Gather(&my_count, 1, MPI_INT, history_counts.data(), 1, MPI_INT, 0, comm);
    const int n_tris = static_cast<int>(whole.elements.tri.size());
    std::vector<double> received_histories(root ? n_tris : 0);
    for (int q = 1; q < ranks && root; ++q)
      history_displs[q] = history_displs[q - 1] + history_counts[q - 1];
    MPI_Gatherv(history_send.data(), my_count, MPI_DOUBLE, received_histories.data(),
                history_counts.data(), history_displs.data(), MPI_DOUBLE, 0, comm);
    if (root) {
      histories.resize(static_cast<std::size_t>(n_tris));
      std::vector<int> next = history_displs;
      for (int e = 0; e < n_tris; ++e) {
        const auto& t = whole.elements.tri[e];
        histories[e] = received_histories[next[piece.part[std::min({t[0], t[1], t[2]})]]++];
      }
    }
  }
  if (!root) return {};

  // Rank 0: the global arrays, then the records in one process's order.
  std::vector<std::vector<double>> global(arrays, std::vector<double>(n));
  for (int q = 0; q < ranks; ++q) {
    const double* in = received.data() + displs[q];
    for (int c = 0; c < arrays; ++c)
      for (int a : owned_of[q]) global[c][a] = *in++;
  }
  std::vector<double> global_reactions(piece.n_driven), load_now(piece.n_loaded),
      load_new(piece.n_loaded);
  for (int t = 0; t < n_terms; ++t) {
    const int at = places[t];
    if (at < piece.n_driven) {
      global_reactions[at] = term_values[2 * t];
    } else {
      load_now[at - piece.n_driven] = term_values[2 * t];
      load_new[at - piece.n_driven] = term_values[2 * t + 1];
    }
  }
  whole.nodes.u = std::move(global[0]);
  whole.nodes.v = std::move(global[1]);
  whole.nodes.phi = std::move(global[2]);

  StateWriter out;
  save_run_identity(out, deck, whole);
  std::size_t next = 3;  // the next gathered per-node array
  for (const std::string& name : local.names()) {
    if (per_node(name)) {
      out.put(name, local.count(name) > 0 ? global[next++] : std::vector<double>{});
    } else if (name == reactions) {
      out.put(name, global_reactions);
    } else if (name == "dynamics.load_now") {
      out.put(name, load_now);
    } else if (name == "dynamics.load_new") {
      out.put(name, load_new);
    } else if (name == external_work) {
      out.put(name, sums.external_work);
    } else if (name == fracture_dissipation) {
      out.put(name, sums.fracture_dissipation);
    } else if (name == softening_dissipation) {
      out.put(name, sums.softening_dissipation);
    } else if (name == initial_total) {
      out.put(name, sums.initial_total);
    } else {
      LSMA_REQUIRE(local.count(name) == 1,
                   "distributed checkpoint: record '" + name + "' has no place in the run's");
      out.copy(local, name);  // time, step count, dt, the integrator's form: alike everywhere
    }
  }
  if (piece.shadow) {
    std::array<std::vector<double>, 2> scratch;  // what the contact's forces go into
    scratch.fill(std::vector<double>(n, 0.0));
    piece.shadow->add_contact_forces(whole, whole.nodes.u.data(), whole.nodes.v.data(),
                                     scratch[0].data(), scratch[1].data());
    StateWriter shadow_out;
    piece.shadow->save_state(shadow_out);
    const StateReader records(shadow_out.bytes(), "the shadow's state");
    for (const std::string& name : records.names()) {
      if (name == "softening.kappa")
        out.put(name, histories);
      else
        out.copy(records, name);
    }
  }
  if (piece.walls) piece.walls->save_state(out);
  check->save_state(out);
  save_run_records(out, *run);
  return out.bytes();
}

RunSums restore_distributed(const StateReader& in, const Deck& deck, Lattice& whole,
                            const DistributedPiece& piece) {
  restore_lattice(in, deck, whole);
  const RankPart& mine = piece.mine;
  Lattice& lat = piece.lat;
  const long n = whole.n_nodes();

  // The local lattice's arrays at its points and springs.
  for (std::size_t l = 0; l < mine.local.size(); ++l) {
    const int a = mine.local[l];
    lat.nodes.u[l] = whole.nodes.u[a];
    lat.nodes.v[l] = whole.nodes.v[a];
    lat.nodes.phi[l] = whole.nodes.phi[a];
  }
  const auto& gs = whole.springs;
  const int m = lat.n_springs();
  if (!gs.frame_weight.empty()) lat.springs.frame_weight.assign(m, 1.0);
  for (int l = 0; l < m; ++l) {
    const int s = piece.springs[l];
    std::copy_n(gs.block.begin() + 9 * static_cast<std::ptrdiff_t>(s), 9,
                lat.springs.block.begin() + 9 * static_cast<std::ptrdiff_t>(l));
    lat.springs.state[l] = gs.state[s];
    if (!gs.frame_weight.empty()) lat.springs.frame_weight[l] = gs.frame_weight[s];
  }

  // The integrator's records cut to the piece.
  StateWriter cut;
  const int d = local_driven(piece);
  for (const std::string& name : in.names()) {
    if (name.rfind("dynamics.", 0) != 0) continue;
    std::vector<double> g;
    if (per_node(name)) {
      std::vector<double> v;
      if (in.count(name) > 0) {
        in.get(name, g, n);
        for (int a : mine.local) v.push_back(g[a]);
      }
      cut.put(name, v);
    } else if (name == reactions) {
      in.get(name, g, piece.n_driven);
      std::vector<double> v;
      for (int t = 0; t < d; ++t) v.push_back(g[piece.places[t]]);
      cut.put(name, v);
    } else if (per_load(name)) {
      in.get(name, g, piece.n_loaded);
      std::vector<double> v;
      for (std::size_t t = d; t < piece.places.size(); ++t)
        v.push_back(g[piece.places[t] - piece.n_driven]);
      cut.put(name, v);
    } else {
      cut.copy(in, name);  // the scalars (the piece's own sums are never read)
    }
  }

  // The fracture's records cut to the piece (see the header).
  if (piece.fracture) {
    cut.put("fracture.log.time", std::vector<double>{});
    cut.put("fracture.log.step", std::vector<long>{});
    cut.put("fracture.log.spring", std::vector<int>{});
    cut.put("fracture.log.values", std::vector<double>{});
    cut.put("fracture.log.mode", std::vector<std::uint8_t>{});
    const ElementBlocks& tris = lat.elements;
    const long n_tris = static_cast<long>(whole.elements.tri.size());
    std::vector<std::uint8_t> released_all, released;
    std::vector<double> weight_all, weight;
    in.get("fracture.released", released_all, n_tris);
    in.get("fracture.weight", weight_all, n_tris);
    std::vector<int> live(static_cast<std::size_t>(m), 0);
    for (std::size_t t = 0; t < mine.triangles.size(); ++t) {
      const int e = mine.triangles[t];
      released.push_back(released_all[e]);
      weight.push_back(weight_all[e]);
      if (!released_all[e])
        for (int s : tris.spring[t]) ++live[s];
    }
    cut.put("fracture.released", released);
    cut.put("fracture.weight", weight);
    cut.put("fracture.live_triangles", live);
    std::vector<int> contacts, springs;
    std::vector<double> k_n, length, fx, fy, k_n_all, length_all, fx_all, fy_all;
    in.get("contact.springs", contacts);
    const long c = static_cast<long>(contacts.size());
    in.get("contact.k_n", k_n_all, c);
    in.get("contact.length", length_all, c);
    in.get("contact.fx", fx_all, c);
    in.get("contact.fy", fy_all, c);
    for (long k = 0; k < c; ++k) {
      const int l = local_spring(piece.springs, contacts[k]);
      if (l < 0) continue;
      springs.push_back(l);
      k_n.push_back(k_n_all[k]);
      length.push_back(length_all[k]);
      fx.push_back(fx_all[k]);
      fy.push_back(fy_all[k]);
    }
    cut.put("contact.springs", springs);
    cut.put("contact.k_n", k_n);
    cut.put("contact.length", length);
    cut.put("contact.fx", fx);
    cut.put("contact.fy", fy);
    cut.put("contact.energy", 0.0);  // the piece's own: formed again with its next forces
    cut.put("contact.active", 0);
    if (piece.fracture->softening()) {  // per triangle, at the piece's triangles
      for (const char* name : {"softening.kappa", "softening.omega", "softening.width",
                               "softening.eps_f", "softening.onset"}) {
        std::vector<double> all, values;
        in.get(name, all, n_tris);
        for (int e : mine.triangles) values.push_back(all[e]);
        cut.put(name, values);
      }
      cut.copy(in, "softening.capped");
    }
  }
  const StateReader local(cut.bytes(), in.source());
  piece.sim.restore_state(local);
  if (piece.fracture) piece.fracture->restore_state(local);
  if (piece.shadow) piece.shadow->restore_state(in);
  if (piece.walls) piece.walls->restore_state(in);
  return {.external_work = in.get_double(std::string(external_work)),
          .fracture_dissipation = in.get_double(std::string(fracture_dissipation)),
          .softening_dissipation = in.get_double(std::string(softening_dissipation)),
          .initial_total = in.get_double(std::string(initial_total))};
}

}  // namespace lsma

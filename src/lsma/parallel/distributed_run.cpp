#include "lsma/parallel/distributed_run.hpp"

#include <mpi.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "lsma/core/error.hpp"
#include "lsma/dynamics/ledger_sums.hpp"
#include "lsma/dynamics/stable_time_step.hpp"
#include "lsma/fracture/break_log.hpp"
#include "lsma/fracture/fracture.hpp"
#include "lsma/io/atomic_file.hpp"
#include "lsma/mapping/element_blocks.hpp"
#include "lsma/output/vtu_writer.hpp"
#include "lsma/parallel/distributed_checkpoint.hpp"
#include "lsma/parallel/halo_exchange.hpp"
#include "lsma/parallel/local_lattice.hpp"
#include "lsma/parallel/mpi_session.hpp"
#include "lsma/parallel/partition.hpp"
#include "lsma/parallel/partition_report.hpp"
#include "lsma/run/checkpoint.hpp"
#include "lsma/run/interrupt.hpp"
#include "lsma/run/run_guard.hpp"
#include "lsma/run/streamed_file.hpp"
#include "lsma/run/vtu_frame.hpp"

namespace lsma {

namespace {

namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The positions, in `order`, of the (local node, dof) pairs `local` (local numbering, mapped to
// global by `global_id`).
std::vector<int> positions_in(const std::vector<std::pair<int, int>>& order,
                              const std::vector<std::pair<int, int>>& local,
                              const std::vector<int>& global_id, int n, int offset) {
  std::vector<int> where(3 * static_cast<std::size_t>(n), -1);
  for (std::size_t r = 0; r < order.size(); ++r)
    where[3 * static_cast<std::size_t>(order[r].first) + order[r].second] = static_cast<int>(r);
  std::vector<int> out;
  for (const auto& [a, k] : local) {
    const int r = where[3 * static_cast<std::size_t>(global_id[a]) + k];
    LSMA_REQUIRE(r >= 0, "distributed run: a local driven or loaded DOF the whole problem lacks");
    out.push_back(offset + r);
  }
  return out;
}

// What each rank reports at the end for summary.json's "distributed" block.
constexpr int stat_count = 8;  // owned, ghosts, neighbours, springs, sent, received, wait, loop

// summary.json "distributed": the partition and, per rank, what it held and what its halo
// exchange sent each step.
nlohmann::json distributed_json(const std::vector<double>& stats, int ranks, int values_per_point,
                                long shadow_steps, long damage_steps) {
  nlohmann::json j = {{"ranks", ranks},
                      {"partition", "METIS_PartGraphKway (parallel/partition.hpp)"},
                      {"halo_values_per_point", values_per_point},
                      {"per_rank", nlohmann::json::array()}};
  long bytes = 0;
  for (int q = 0; q < ranks; ++q) {
    const double* s = stats.data() + static_cast<std::size_t>(stat_count) * q;
    const long sent_bytes = static_cast<long>(s[4]) * values_per_point * sizeof(double);
    bytes += sent_bytes;
    j["per_rank"].push_back(
        {{"rank", q},
         {"owned_points", static_cast<long>(s[0])},
         {"ghost_points", static_cast<long>(s[1])},
         {"neighbour_ranks", static_cast<long>(s[2])},
         {"springs", static_cast<long>(s[3])},
         {"sent_bytes_per_step", sent_bytes},
         {"received_bytes_per_step", static_cast<long>(s[5]) * values_per_point * sizeof(double)},
         {"halo_wait_seconds", s[6]},
         {"step_loop_seconds", s[7]}});
  }
  j["halo_bytes_per_step"] = bytes;  // all ranks' messages of one exchange
  // The steps of this run (a continuation: since it resumed) in which something broke (or,
  // with a rate law, grew in damage): rank 0 gathered every point and stepped the whole
  // lattice's fracture; and those in which triangles grew in damage alone: the ranks sent
  // rank 0 their damage steps.
  j["shadow_steps"] = shadow_steps;
  j["damage_steps"] = damage_steps;
  return j;
}

}  // namespace

DynamicRunResult run_dynamic_distributed(Problem& p, const RunOutput& output,
                                         const ProgressFn& progress) {
  const auto t_start = std::chrono::steady_clock::now();
  MPI_Comm comm = MPI_COMM_WORLD;
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  const bool root = rank == 0;
  const AnalysisSpec& an = p.deck.analysis;
  const OutputSpec& out = p.deck.output;
  const std::vector<StopSpec>& stops = p.deck.stops;
  // A continuation (docs/parallel.md, "Checkpoints across rank counts"): rank 0 checks the
  // folder and reads its checkpoint before any work, then the other ranks read it too.
  const bool resume = !output.dir.empty() && output.mode == OutputMode::resume;
  std::optional<StateReader> checkpoint;
  if (resume) {
    agree_on_root([&] {
      check_output_dir(output.dir, output.mode);
      checkpoint.emplace(read_checkpoint(output.dir));
      return 0;
    });
    if (!root) checkpoint.emplace(read_checkpoint(output.dir));
  }
  const int n = p.lattice.n_nodes(), nd = p.lattice.dofs_per_node;
  if (ranks > n)
    throw InputError(p.deck.mesh.pos, "mpirun -np " + std::to_string(ranks) + ": more ranks than " +
                                          std::to_string(n) + " lattice points");

  // The time step of the whole lattice, as one process forms it (every rank alike).
  DynamicsOptions options;
  options.dt = an.dynamic.dt;
  options.dt_safety = an.dynamic.dt_safety;
  options.mass_damping = an.dynamic.mass_damping;
  TimeStepBound bound;
  double dt = 0;
  try {
    if (p.walls.empty()) {
      bound = stable_time_step(p.lattice);
    } else {  // with the walls' penalties at their points, as one process's integrator
      const RigidWalls whole_walls(p.walls);
      std::vector<double> rows(3 * static_cast<std::size_t>(n), 0.0);
      const double wall_lambda = whole_walls.add_stiffness_bounds(p.lattice, rows);
      bound = stable_time_step(p.lattice, rows, wall_lambda);
    }
    dt = ExplicitDynamics::time_step(bound, options);
  } catch (const InputError& e) {
    throw InputError(an.pos, std::string(an.dynamic.dt > 0          ? "key 'analysis.dt': "
                                         : an.dynamic.dt_safety > 0 ? "key 'analysis.dt_safety': "
                                                                    : "analysis: ") +
                                 e.what());
  }
  const long total = dynamic_step_count(an, dt);

  // The partition (the same on every rank) and this rank's piece. With fracture the whole
  // lattice carries its triangles' blocks (as in one process), and the piece holds the
  // springs between two ghosts along its triangles too (docs/parallel.md, "Fracture").
  const bool fractures = p.deck.fracture.has_value();
  FractureOptions fracture_opts;
  std::vector<double> critical;  // per spring of the whole lattice
  if (fractures) {
    add_element_blocks(p.mesh, p.fe, p.lattice);
    fracture_opts = fracture_options(p);
    critical = spring_critical_strains(p.lattice, fracture_opts.strength);
  }
  const auto& sp = p.lattice.springs;
  const std::vector<int> part = partition_points(point_graph(n, sp.i, sp.j), ranks);
  const RankPart mine = rank_part(halo_graph(p), sp.i, sp.j, p.mesh.tri, part, ranks, rank);
  const std::vector<int> springs = local_springs(mine, fractures);
  Lattice lat = local_lattice(p.lattice, mine, springs);
  std::vector<TimedLoad> loads = local_loads(p.timed_loads, mine);
  std::vector<PrescribedMotion> motions = local_motions(p.motions, mine);
  const int n_local = lat.n_nodes();

  HaloExchange halo(comm, halo_pattern(mine, true));
  // The arrays of the step's exchange: u, v, phi, and with a softening rate law the
  // velocities at the start of the step (the strain rate of a triangle reads its corners').
  const int exchanged_arrays = halo_values_per_point(p);
  const bool rate_law = exchanged_arrays == 5;
  std::array<double*, 5> positions = {lat.nodes.u.data(), lat.nodes.v.data(), lat.nodes.phi.data(),
                                      nullptr, nullptr};
  std::vector<double> terms;  // this rank's external-work terms since the last row
  options.dt = dt;            // the whole lattice's: a local lattice's own bound is its ghosts'
  options.dt_safety = 0;
  // The exchange overlapped with the forces (DynamicsOptions::finish_positions): started after
  // the positions, finished after every node's force, whereupon the owned points with a ghost
  // neighbour (RankPart::boundary) have theirs computed again.
  std::vector<int> boundary_local;
  for (int a : mine.boundary) boundary_local.push_back(mine.local_index(a));
  double halo_wait = 0;  // seconds in finish(): the messages not yet there when the forces are
  options.after_positions = [&] {
    halo.start(std::span<double* const>(positions.data(), exchanged_arrays));
  };
  options.finish_positions = [&] {
    const auto t0 = std::chrono::steady_clock::now();
    halo.finish();
    halo_wait += seconds_since(t0);
  };
  options.overlap_nodes = &boundary_local;
  options.work_terms = &terms;
  // Fracture: the unchanged Fracture on the local lattice, with the whole lattice's critical
  // strains at its springs. Each spring it holds has exact end positions after the exchange,
  // so it breaks where and when the whole lattice's does, and it releases the same triangles
  // at the owned points, in the same order; a softening triangle with an owned corner has all
  // its corners there and grows in damage as the whole lattice's: the owned points' forces
  // keep the one-process bits. Rank 0 keeps the whole lattice's Fracture too (the shadow),
  // stepped only in the steps where something broke, on the gathered positions, or grew in
  // damage, from the ranks' damage steps: the break log, the triangles' weights, the contacts
  // and the fracture and softening dissipation of one process, for the outputs.
  std::optional<Fracture> fracture, shadow;
  if (fractures) {
    // cst's principal measure: each local spring's triangles, both of them (two rings of
    // ghosts hold the corners of the second triangle of a spring between two ghosts).
    std::optional<TriMesh> principal;
    if (principal_measure_of_cst(p)) principal = local_mesh(p.mesh, mine, true);
    fracture.emplace(lat, local_mesh(p.mesh, mine), local_spring_values(critical, springs),
                     fracture_opts, principal ? &*principal : nullptr);
    options.fracture = &*fracture;
    options.forces = SpringForceModel::node_frame;  // as in one process (run/dynamic_run.cpp)
    options.frame = NodeFrame::chords;
    if (root) shadow.emplace(p.lattice, p.mesh, critical, fracture_opts);
  }
  // Rigid walls (bc/rigid_wall.hpp, "Distributed"): every rank holds every wall and candidate
  // and forms the trials at the candidates it owns; in every step one MPI_Allgatherv gives
  // every rank all the trials, and each sums the walls' forces as one process does.
  std::vector<RigidWall> wall_list = p.walls;
  std::vector<std::vector<int>> trials_of(ranks);  // per rank, its candidates' flat positions
  {
    int flat = 0;
    for (RigidWall& w : wall_list) {
      w.local.clear();
      for (int a : w.nodes) {
        w.local.push_back(part[a] == rank ? mine.local_index(a) : -1);
        trials_of[part[a]].push_back(flat++);
      }
    }
  }
  RigidWalls walls(std::move(wall_list));
  std::vector<int> trial_counts(ranks), trial_displs(ranks, 0);
  for (int q = 0; q < ranks; ++q) {
    trial_counts[q] = RigidWalls::trial_values * static_cast<int>(trials_of[q].size());
    if (q > 0) trial_displs[q] = trial_displs[q - 1] + trial_counts[q - 1];
  }
  std::vector<double> trial_send, trial_recv;
  if (!walls.empty()) {
    constexpr int tv = RigidWalls::trial_values;
    walls.set_exchange([&](std::vector<double>& trials) {
      trial_send.clear();
      for (int f : trials_of[rank])
        trial_send.insert(trial_send.end(), trials.begin() + tv * f, trials.begin() + tv * f + tv);
      trial_recv.resize(
          static_cast<std::size_t>(trial_displs[ranks - 1] + trial_counts[ranks - 1]));
      MPI_Allgatherv(trial_send.data(), trial_counts[rank], MPI_DOUBLE, trial_recv.data(),
                     trial_counts.data(), trial_displs.data(), MPI_DOUBLE, comm);
      for (int q = 0; q < ranks; ++q) {
        const double* in = trial_recv.data() + trial_displs[q];
        for (int f : trials_of[q]) {
          std::copy(in, in + tv, trials.begin() + tv * f);
          in += tv;
        }
      }
    });
    options.walls = &walls;
  }
  // Softening beside brittle springs: whether a spring broke anywhere, in every step (the
  // restart of Beeman's history, DynamicsOptions::any_spring_broke).
  bool softens = false, brittle = false;
  for (const Material& m : p.fe.region_material) {
    softens = softens || (fractures && softening_law(m, p.deck.plane).softens());
    brittle = brittle || (fractures && m.critical_strain > 0);
  }
  if (softens && brittle)
    options.any_spring_broke = [comm](bool here) {
      int mine_broke = here ? 1 : 0, any = 0;
      MPI_Allreduce(&mine_broke, &any, 1, MPI_INT, MPI_MAX, comm);
      return any > 0;
    };
  ExplicitDynamics sim(lat, loads, motions, options);
  if (rate_law)
    for (int c = 0; c < 2; ++c) positions[3 + c] = sim.exchanged_velocity(c);

  // The external work's terms: this rank's, by their place in the one-process order (driven
  // DOFs, then loaded DOFs); rank 0 learns every rank's places once.
  const auto global_driven = ExplicitDynamics::driven_dofs(n, nd, p.motions);
  const auto global_loaded = ExplicitDynamics::loaded_dofs(n, nd, p.timed_loads);
  const int n_terms = static_cast<int>(global_driven.size() + global_loaded.size());
  std::vector<int> places = positions_in(
      global_driven, ExplicitDynamics::driven_dofs(n_local, nd, motions), mine.local, n, 0);
  {
    const auto loaded =
        positions_in(global_loaded, ExplicitDynamics::loaded_dofs(n_local, nd, loads), mine.local,
                     n, static_cast<int>(global_driven.size()));
    places.insert(places.end(), loaded.begin(), loaded.end());
  }
  const int my_terms = static_cast<int>(places.size());
  std::vector<int> term_counts(ranks), term_places;
  MPI_Gather(&my_terms, 1, MPI_INT, term_counts.data(), 1, MPI_INT, 0, comm);
  std::vector<int> term_displs(ranks, 0);
  for (int q = 1; q < ranks; ++q) term_displs[q] = term_displs[q - 1] + term_counts[q - 1];
  if (root) {
    LSMA_REQUIRE(term_displs[ranks - 1] + term_counts[ranks - 1] == n_terms,
                 "distributed run: the ranks' work terms are not the problem's");
    term_places.resize(n_terms);
  }
  MPI_Gatherv(places.data(), my_terms, MPI_INT, term_places.data(), term_counts.data(),
              term_displs.data(), MPI_INT, 0, comm);

  // The gathers of owned values to rank 0 (docs/parallel.md, "Global sums"): of every owned
  // point (break steps' positions for the shadow, a row whose guard failed somewhere), or of
  // the owned points of the probes' sets (every row). `local`: this rank's points (local
  // indices, increasing global id); `global_of`, rank 0: each rank's global ids in that order.
  struct OwnedPoints {
    std::vector<int> local;
    std::vector<std::vector<int>> global_of;
  };
  const bool read_forces = probes_read_forces(p.deck);
  const int n_arrays = read_forces ? 12 : 9;  // u v phi, velocities, f_int (, reactions)
  OwnedPoints all_owned, probe_owned;
  std::vector<char> probed(n, 0);
  for (const auto& probe : p.deck.probes)
    if (probe.wall.empty())
      for (int a : p.sets.at(probe.set.name)) probed[a] = 1;
  for (int a : mine.owned) {
    all_owned.local.push_back(mine.local_index(a));
    if (probed[a]) probe_owned.local.push_back(mine.local_index(a));
  }
  if (root) {
    all_owned.global_of.resize(ranks);
    probe_owned.global_of.resize(ranks);
    for (int a = 0; a < n; ++a) {
      all_owned.global_of[part[a]].push_back(a);
      if (probed[a]) probe_owned.global_of[part[a]].push_back(a);
    }
  }
  const std::vector<int>& owned_local = all_owned.local;
  std::vector<double> send, received;
  std::vector<int> counts_now(ranks), displs_now(ranks, 0);
  // Rank 0's global arrays: u, v, phi in p.lattice.nodes (for the probes, the guard and the
  // shadow), the velocities, the internal forces and the reactions here.
  std::array<std::vector<double>, 3> velocity, force, reaction;
  for (auto* a : {&velocity, &force, &reaction})
    for (auto& v : *a) v.assign(root ? n : 0, 0.0);
  std::array<std::vector<double>, 3> local_reactions;
  // The values at `points` of the first `arrays` of the list below (3: the positions alone).
  auto gather_state = [&](int arrays, const OwnedPoints& points) {
    if (root) {
      for (int q = 0; q < ranks; ++q) {
        counts_now[q] = arrays * static_cast<int>(points.global_of[q].size());
        displs_now[q] = q > 0 ? displs_now[q - 1] + counts_now[q - 1] : 0;
      }
      received.resize(static_cast<std::size_t>(displs_now[ranks - 1] + counts_now[ranks - 1]));
    }
    send.clear();
    std::array<const double*, 12> values = {lat.nodes.u.data(),
                                            lat.nodes.v.data(),
                                            lat.nodes.phi.data(),
                                            sim.velocity(0).data(),
                                            sim.velocity(1).data(),
                                            sim.velocity(2).data(),
                                            sim.internal_force(0).data(),
                                            sim.internal_force(1).data(),
                                            sim.internal_force(2).data(),
                                            nullptr,
                                            nullptr,
                                            nullptr};
    if (read_forces && arrays == 12) {
      sim.reactions(local_reactions);
      for (int k = 0; k < 3; ++k) values[9 + k] = local_reactions[k].data();
    }
    for (int c = 0; c < arrays; ++c)
      for (int l : points.local) send.push_back(values[c][l]);
    MPI_Gatherv(send.data(), static_cast<int>(send.size()), MPI_DOUBLE, received.data(),
                counts_now.data(), displs_now.data(), MPI_DOUBLE, 0, comm);
    if (!root) return;
    auto& nodes = p.lattice.nodes;
    std::array<double*, 12> global = {nodes.u.data(),     nodes.v.data(),     nodes.phi.data(),
                                      velocity[0].data(), velocity[1].data(), velocity[2].data(),
                                      force[0].data(),    force[1].data(),    force[2].data(),
                                      reaction[0].data(), reaction[1].data(), reaction[2].data()};
    for (int q = 0; q < ranks; ++q) {
      const double* in = received.data() + displs_now[q];
      for (int c = 0; c < arrays; ++c)
        for (int a : points.global_of[q]) global[c][a] = *in++;
    }
  };

  // The external work, step by step in one process's order: every rank's terms of the steps
  // since the last row, gathered, placed and added as ExplicitDynamics::step adds them.
  double external_work = 0;
  std::vector<double> step_terms(root ? n_terms : 0), all_terms;
  std::vector<int> gathered_counts(ranks), gathered_displs(ranks, 0);
  auto gather_work = [&](long steps) {
    if (n_terms == 0 || steps == 0) return;
    LSMA_REQUIRE(static_cast<long>(terms.size()) == steps * my_terms,
                 "distributed run: the steps' work terms do not add up");
    if (root) {
      for (int q = 0; q < ranks; ++q) {
        gathered_counts[q] = static_cast<int>(steps * term_counts[q]);
        if (q > 0) gathered_displs[q] = gathered_displs[q - 1] + gathered_counts[q - 1];
      }
      all_terms.resize(static_cast<std::size_t>(steps) * n_terms);
    }
    MPI_Gatherv(terms.data(), static_cast<int>(terms.size()), MPI_DOUBLE, all_terms.data(),
                gathered_counts.data(), gathered_displs.data(), MPI_DOUBLE, 0, comm);
    terms.clear();
    if (!root) return;
    for (long s = 0; s < steps; ++s) {
      for (int q = 0; q < ranks; ++q) {
        const double* in = all_terms.data() + gathered_displs[q] + s * term_counts[q];
        const int* at = term_places.data() + term_displs[q];
        for (int r = 0; r < term_counts[q]; ++r) step_terms[at[r]] = in[r];
      }
      double work = 0;
      for (double t : step_terms) work += t;
      external_work += work;
    }
  };

  std::vector<double> rank_stats;  // rank 0, at the end: RankStats of every rank

  DynamicRunResult r;
  r.dt = dt;
  r.dt_limit = bound.dt_limit;
  r.status = "running";
  r.end_time = an.dynamic.end_time;
  const bool files = !output.dir.empty();
  const bool series = files && out.vtu && out.vtu_interval > 0;
  const fs::path dir = output.dir;
  std::optional<StreamedFile> csv, breaks_csv;
  std::size_t breaks_written = 0;                              // shadow log entries in breaks.csv
  double fracture_dissipation = 0, softening_dissipation = 0;  // rank 0's, from the shadow
  long shadow_steps = 0, damage_steps = 0;
  long broken = 0;  // springs broken by their strain, on every rank alike
  std::optional<RunGuard> guard;
  // The frames' pieces: this rank's triangles (all local ones, for the points' damage; the
  // decided ones, shown), its decided springs, and scratch for what the ghosts receive.
  FrameTriangles local_tris, piece_tris;
  std::vector<int> piece_tri_index, piece_springs;  // into the local triangles, springs
  std::vector<double> piece_weights;
  std::array<std::vector<double>, 4> piece_velocity;  // vu, vv, vphi, damage fraction
  if (files && out.vtu) {
    const FrameTriangles whole = frame_triangles(p);
    local_tris.elasticity = piece_tris.elasticity = whole.elasticity;
    for (std::size_t t = 0; t < mine.triangles.size(); ++t) {
      const int e = mine.triangles[t];
      std::array<int, 3> corners{};
      for (int c = 0; c < 3; ++c) corners[c] = mine.local_index(whole.corners.tri[e][c]);
      local_tris.corners.tri.push_back(corners);
      local_tris.region.push_back(whole.region[e]);
      if (std::binary_search(mine.decided_triangles.begin(), mine.decided_triangles.end(), e)) {
        piece_tris.corners.tri.push_back(corners);
        piece_tris.region.push_back(whole.region[e]);
        piece_tri_index.push_back(static_cast<int>(t));
      }
    }
    piece_weights.assign(piece_tri_index.size(), 1.0);
    for (std::size_t l = 0; l < springs.size(); ++l)
      if (part[sp.i[springs[l]]] == rank) piece_springs.push_back(static_cast<int>(l));
  }
  std::vector<long> frame_steps;
  std::vector<double> frame_times, peak(stops.size(), 0.0);
  std::vector<long> rows_below(stops.size(), 0);
  double initial_total = 0, balance_ratio = 0;
  EnergyLedger energy;
  std::vector<ProbeValue> probe_values;
  guard.emplace(p.lattice);  // every rank: its points' test at the rows

  // A continuation: every rank's piece and rank 0's shadow and run loop at the checkpoint's
  // step (parallel/distributed_checkpoint.hpp). The piece was built, as the first run built
  // it, from the intact lattice at rest.
  const DistributedPiece piece{.mine = mine,
                               .part = part,
                               .springs = springs,
                               .places = places,
                               .n_driven = static_cast<int>(global_driven.size()),
                               .n_loaded = static_cast<int>(global_loaded.size()),
                               .lat = lat,
                               .sim = sim,
                               .fracture = fracture ? &*fracture : nullptr,
                               .shadow = shadow ? &*shadow : nullptr,
                               .walls = walls.empty() ? nullptr : &walls};
  RunRecords resumed;
  if (checkpoint) {
    const RunSums sums = restore_distributed(*checkpoint, p.deck, p.lattice, piece);
    external_work = sums.external_work;
    fracture_dissipation = sums.fracture_dissipation;
    softening_dissipation = sums.softening_dissipation;
    initial_total = sums.initial_total;
    resumed = restore_run_records(*checkpoint, stops.size());
    if (resumed.step != sim.step_count())
      throw InputError(checkpoint->source() +
                       ": the checkpoint's run step and integrator step differ");
    if (total < resumed.step)
      throw InputError(an.pos, "key 'analysis.end_time': " + std::to_string(an.dynamic.end_time) +
                                   " s is before the checkpoint's time " +
                                   std::to_string(sim.time()) + " s (step " +
                                   std::to_string(resumed.step) + "): nothing to continue");
    r.ledger_check.restore_state(*checkpoint);
    if (root) guard->restore_max_work(resumed.guard_max_work);
    r.resumed_from = resumed.step;
    broken = resumed.broken;
    breaks_written = static_cast<std::size_t>(resumed.breaks_written);
    balance_ratio = resumed.balance_ratio;
    peak = resumed.peak;
    rows_below = resumed.rows_below;
    frame_steps = resumed.frame_steps;
    frame_times = resumed.frame_times;
  }

  // The folder, on rank 0, only now that the run could be set up (a continuation's cut back
  // to its checkpoint, as one process cuts it).
  agree_on_root([&] {
    if (files && resume) {
      rewind_output_dir(output.dir, resumed.step);
      csv.emplace((dir / "timeseries.csv").string(),
                  static_cast<std::uint64_t>(resumed.timeseries_bytes),
                  static_cast<std::uint32_t>(resumed.timeseries_crc));
      if (fractures)
        breaks_csv.emplace((dir / "breaks.csv").string(),
                           static_cast<std::uint64_t>(resumed.breaks_bytes),
                           static_cast<std::uint32_t>(resumed.breaks_crc));
    } else if (files) {
      prepare_output_dir(output.dir, output.mode);
      csv.emplace((dir / "timeseries.csv").string());
      csv->add(time_series_header(p.deck.probes));
      if (fractures) {
        breaks_csv.emplace((dir / "breaks.csv").string());
        breaks_csv->add(break_log_csv({}));
      }
    }
    if (files) {
      if (series) fs::create_directories(dir / "frames");
    }
    return 0;
  });

  // The ledger's share of this rank (dynamics/ledger_sums.hpp): the points it owns, the
  // triangles it decides (lowest corner owned), the contacts of the springs it decides (node i
  // owned). Their sums, reduced over the ranks, are one process's sums bit for bit.
  std::vector<int> decided_local_triangles;
  std::vector<std::uint8_t> decides_triangle(mine.triangles.size(), 0);  // per local triangle
  for (std::size_t t = 0; t < mine.triangles.size(); ++t)
    if (std::binary_search(mine.decided_triangles.begin(), mine.decided_triangles.end(),
                           mine.triangles[t])) {
      decided_local_triangles.push_back(static_cast<int>(t));
      decides_triangle[t] = 1;
    }
  std::vector<std::uint8_t> decided_springs(springs.size());
  for (std::size_t l = 0; l < springs.size(); ++l)
    decided_springs[l] = part[sp.i[springs[l]]] == rank ? 1 : 0;
  const LedgerShare share{
      .points = &owned_local, .triangles = &decided_local_triangles, .contacts = &decided_springs};
  // The row's words: the ledger's sums, then the ranks whose points failed the guard and those
  // that received SIGINT and SIGTERM (run/interrupt.hpp) since the run began.
  constexpr int guard_word = LedgerSums::words, sigint_word = guard_word + 1,
                sigterm_word = guard_word + 2;
  std::vector<std::int64_t> row_words(LedgerSums::words + 3);
  bool points_failed = false;  // at this row, on some rank
  int agreed_signal = 0;       // at this row, the signal some rank received (SIGINT first)
  // A row's collective part (every rank): the ledger's sums and the guard's test of each
  // rank's points, reduced in one MPI_Allreduce of integers; then the probes' points gathered
  // to rank 0, or every point when the guard failed somewhere (its message names the point).
  auto collect_row = [&] {
    const bool rot = p.lattice.has_rotation();
    const std::array<const double*, 3> x = {lat.nodes.u.data(), lat.nodes.v.data(),
                                            lat.nodes.phi.data()};
    const std::array<const double*, 3> vel = {sim.velocity(0).data(), sim.velocity(1).data(),
                                              sim.velocity(2).data()};
    LedgerSums sums;
    add_ledger_terms(
        sums, lat, sim.triangle_energy(), fracture ? &*fracture : nullptr, x, vel,
        {sim.internal_force(0).data(), sim.internal_force(1).data(), sim.internal_force(2).data()},
        sim.damping_dissipated(), share);
    const auto words = sums.pack();
    std::copy(words.begin(), words.end(), row_words.begin());
    row_words[guard_word] =
        guard->points_within(owned_local.data(), static_cast<int>(owned_local.size()), x[0], x[1],
                             rot ? x[2] : nullptr, vel[0], vel[1], rot ? vel[2] : nullptr)
            ? 0
            : 1;
    row_words[sigint_word] = interrupt_signal() == SIGINT ? 1 : 0;
    row_words[sigterm_word] = interrupt_signal() == SIGTERM ? 1 : 0;
    MPI_Allreduce(MPI_IN_PLACE, row_words.data(), static_cast<int>(row_words.size()), MPI_INT64_T,
                  MPI_SUM, comm);
    const LedgerEnergies le =
        ledger_energies(LedgerSums::unpack(row_words.data()), sim.triangle_energy());
    energy = EnergyLedger{};
    energy.time = sim.time();
    energy.kinetic_translational = le.kinetic_translational;
    energy.kinetic_rotational = le.kinetic_rotational;
    energy.elastic = le.elastic;
    energy.damping_dissipation = le.damping;
    energy.fracture_dissipation = fracture_dissipation;  // rank 0's, as the next three
    energy.softening_dissipation = softening_dissipation;
    energy.external_work = external_work;
    if (!walls.empty()) set_wall_terms(energy, walls);  // every rank's are one process's
    energy.initial_total = initial_total;
    points_failed = row_words[guard_word] > 0;
    agreed_signal = row_words[sigint_word] > 0 ? SIGINT : row_words[sigterm_word] > 0 ? SIGTERM : 0;
    gather_state(n_arrays, points_failed ? all_owned : probe_owned);
  };
  auto probes_now = [&] {
    if (!read_forces) return evaluate_probes(p);
    const ProbeForces f{{force[0].data(), force[1].data(), force[2].data()},
                        {reaction[0].data(), reaction[1].data(), reaction[2].data()},
                        walls.empty() ? nullptr : &walls};
    return evaluate_probes(p, &f);
  };
  // Frames in pieces (docs/parallel.md, "Outputs"): each rank writes STEM_pK.vtu with its
  // local points and the triangles it decides (lowest corner owned), and the springs it decides
  // (node i owned), so that every triangle and spring is in exactly one piece; rank 0 writes
  // STEM.pvtu, which lists the pieces. A point on the cut is in several pieces, with the same
  // values: the ghosts' velocities and damage fractions come from their owners.
  auto write_pieces = [&](const std::string& lattice_stem, const std::string& springs_stem) {
    const auto& nodes = lat.nodes;
    for (int c = 0; c < 3; ++c) piece_velocity[c] = sim.velocity(c);
    const std::vector<double>* local_weights = fractures ? &fracture->triangle_weights() : nullptr;
    piece_velocity[3] =
        triangle_fields(local_tris, nodes, nodes.u.data(), nodes.v.data(), fractures, local_weights)
            .point_damage;
    std::array<double*, 4> exchanged{};
    for (int c = 0; c < 4; ++c) exchanged[c] = piece_velocity[c].data();
    halo.exchange(exchanged);
    if (local_weights)
      for (std::size_t t = 0; t < piece_tri_index.size(); ++t)
        piece_weights[t] = (*local_weights)[piece_tri_index[t]];
    const LatticeFrame f{.lattice = &lat,
                         .triangles = &piece_tris,
                         .u = nodes.u.data(),
                         .v = nodes.v.data(),
                         .phi = nodes.phi.data(),
                         .vu = piece_velocity[0].data(),
                         .vv = piece_velocity[1].data(),
                         .vphi = piece_velocity[2].data(),
                         .corotated = fractures,
                         .triangle_weight = local_weights ? &piece_weights : nullptr,
                         .point_damage = piece_velocity[3].data()};
    const std::string piece = "_p" + std::to_string(rank) + ".vtu";
    const std::string lattice_piece = lattice_vtu(f, out.vtu_format, out.vtu_precision);
    const std::string springs_piece =
        springs_vtu(lat, nodes.u.data(), nodes.v.data(), nodes.phi.data(), out.vtu_format,
                    out.vtu_precision, &piece_springs);
    // A piece that cannot be written is this rank's error alone: it ends the job (the others
    // would wait at the barrier).
    try {
      write_file_atomically((dir / (lattice_stem + piece)).string(), lattice_piece);
      write_file_atomically((dir / (springs_stem + piece)).string(), springs_piece);
    } catch (...) {
      const ErrorReport e = report_error(std::current_exception());
      std::cerr << "rank " << rank << ": " << e.message << std::endl;
      MpiSession::abort_all(e.exit_code);
    }
    // Every piece is written before rank 0 lists them.
    MPI_Barrier(comm);
    if (!root) return;
    auto pieces_of = [&](const std::string& stem) {
      std::vector<std::string> files;
      const std::string name = fs::path(stem).filename().string();
      for (int q = 0; q < ranks; ++q) files.push_back(name + "_p" + std::to_string(q) + ".vtu");
      return files;
    };
    write_file_atomically((dir / (lattice_stem + ".pvtu")).string(),
                          pvtu_index(lattice_piece, pieces_of(lattice_stem)));
    write_file_atomically((dir / (springs_stem + ".pvtu")).string(),
                          pvtu_index(springs_piece, pieces_of(springs_stem)));
  };
  auto summary = [&] {
    r.steps = sim.step_count();
    r.end_time = sim.time();
    r.energy = energy;
    r.probes = probe_values;
    r.frames = static_cast<long>(frame_steps.size());
    r.seconds = seconds_since(t_start);
    nlohmann::json j = run_summary(p, r, sim, shadow ? &*shadow : nullptr, walls, ranks);
    if (!rank_stats.empty())
      j["distributed"] =
          distributed_json(rank_stats, ranks, exchanged_arrays, shadow_steps, damage_steps);
    write_file_atomically((dir / "summary.json").string(), j.dump(2) + "\n");
  };
  // breaks.csv up to date with the shadow's log (rank 0).
  auto flush_breaks = [&] {
    if (!breaks_csv) return;
    const auto& log = shadow->log();
    const std::vector<BreakEvent> fresh(log.begin() + static_cast<std::ptrdiff_t>(breaks_written),
                                        log.end());
    if (!fresh.empty()) {
      const std::string text = break_log_csv(fresh);
      breaks_csv->add(std::string_view(text).substr(text.find('\n') + 1));  // no header
    }
    breaks_written = log.size();
    breaks_csv->flush();
  };
  // With a rate law the shadow's pass reads the velocities at the start of the step, as one
  // process's does: each rank keeps its owned points' before the step, and in a step with
  // damage rank 0 gathers them (start_velocity, per point of the whole lattice).
  std::vector<double> start_send;  // owned vu, then owned vv
  std::array<std::vector<double>, 2> start_velocity;
  std::vector<int> start_counts(ranks), start_displs(ranks, 0);
  std::vector<double> start_received;
  if (rate_law && root) {
    for (auto& a : start_velocity) a.assign(n, 0.0);
    for (int q = 0; q < ranks; ++q) {
      start_counts[q] = 2 * static_cast<int>(all_owned.global_of[q].size());
      if (q > 0) start_displs[q] = start_displs[q - 1] + start_counts[q - 1];
    }
    start_received.resize(2 * static_cast<std::size_t>(n));
  }
  auto keep_start_velocities = [&] {
    start_send.clear();
    for (int c = 0; c < 2; ++c)
      for (int l : owned_local) start_send.push_back(sim.velocity(c)[l]);
  };
  auto gather_start_velocities = [&] {
    MPI_Gatherv(start_send.data(), static_cast<int>(start_send.size()), MPI_DOUBLE,
                start_received.data(), start_counts.data(), start_displs.data(), MPI_DOUBLE, 0,
                comm);
    if (!root) return;
    for (int q = 0; q < ranks; ++q) {
      const double* in = start_received.data() + start_displs[q];
      for (int c = 0; c < 2; ++c)
        for (int a : all_owned.global_of[q]) start_velocity[c][a] = *in++;
    }
  };
  // The first break_in rule that a log entry of the shadow from `first` on falls in (-1: none).
  auto break_in_rule = [&](std::size_t first) {
    const auto& log = shadow->log();
    for (std::size_t s = 0; s < stops.size(); ++s) {
      if (stops[s].criterion != StopCriterion::break_in) continue;
      const auto& b = p.stop_boxes[s];
      for (std::size_t k = first; k < log.size(); ++k)
        if (log[k].x >= b[0] && log[k].x <= b[2] && log[k].y >= b[1] && log[k].y <= b[3])
          return static_cast<int>(s);
    }
    return -1;
  };
  // A step in which `count` springs broke by their strain and `damaged` softening triangles
  // grew in damage (on some rank): rank 0 runs the whole lattice's pass on the gathered
  // positions, as ExplicitDynamics::step runs it, and adds to the fracture term the released
  // triangles' energy and to the softening term the damaged ones', each in their order, as
  // the step adds them. Returns the first break_in rule a new log entry falls in (-1: none).
  auto break_step = [&](int count, int damaged) {
    const auto& nodes = p.lattice.nodes;
    const std::size_t first = shadow->log().size();
    shadow->break_pass(p.lattice, nodes.u.data(), nodes.v.data(), nodes.phi.data(), sim.time(),
                       sim.step_count(), rate_law ? start_velocity[0].data() : nullptr,
                       rate_law ? start_velocity[1].data() : nullptr);
    LSMA_REQUIRE(shadow->last_broken() == count &&
                     static_cast<int>(shadow->last_damaged().size()) == damaged,
                 "distributed run: the ranks broke " + std::to_string(count) + " springs and " +
                     "damaged " + std::to_string(damaged) + " triangles, the whole lattice " +
                     std::to_string(shadow->last_broken()) + " and " +
                     std::to_string(shadow->last_damaged().size()));
    auto energy_of = [&](int e) {
      return ledger_triangle_energy(p.lattice, sim.triangle_energy(), e, nodes.u.data(),
                                    nodes.v.data(), nodes.phi.data());
    };
    for (const auto& [e, weight] : shadow->last_released())
      fracture_dissipation += weight * energy_of(e);
    for (const DamageStep& d : shadow->last_damaged())
      softening_dissipation += (d.after - d.before) * energy_of(d.triangle);
    return break_in_rule(first);
  };
  // A step in which triangles grew in damage and no spring broke (see records_suffice): each
  // rank sends rank 0 what its decided triangles became (a record each), and the shadow takes
  // those steps, merged in increasing triangle id as one process's update lists them, instead
  // of running the update on the whole lattice; the positions it reads are those of the
  // released triangles' corners, which come along. The softening term adds the deciders' terms
  // in that order. Nothing of the size of the lattice is gathered.
  constexpr int record_size = 18;  // id, before, after, the state (5), term, 3 corners' u v phi
  // Not with a rate law (the shadow's update reads every triangle's rate), nor with cst's
  // principal measure (the log's strain of a released spring reads both its triangles, whose
  // far corners the records do not carry).
  const bool records_suffice = !rate_law && !principal_measure_of_cst(p);
  std::vector<double> damage_send, damage_received;
  std::vector<int> damage_counts(ranks), damage_displs(ranks, 0);
  auto gather_damage = [&] {
    damage_send.clear();
    const auto& nodes = lat.nodes;
    for (const DamageStep& d : fracture->last_damaged()) {
      if (!decides_triangle[d.triangle]) continue;
      const TriangleSofteningState st = fracture->softening()->state(d.triangle);
      const double term = (d.after - d.before) *
                          ledger_triangle_energy(lat, sim.triangle_energy(), d.triangle,
                                                 nodes.u.data(), nodes.v.data(), nodes.phi.data());
      damage_send.insert(damage_send.end(),
                         {static_cast<double>(mine.triangles[d.triangle]), d.before, d.after,
                          st.kappa, st.omega, st.width, st.eps_f, st.onset, term});
      for (int a : lat.elements.tri[d.triangle])
        damage_send.insert(damage_send.end(), {nodes.u[a], nodes.v[a], nodes.phi[a]});
    }
    const int my_count = static_cast<int>(damage_send.size());
    MPI_Gather(&my_count, 1, MPI_INT, damage_counts.data(), 1, MPI_INT, 0, comm);
    if (root) {
      for (int q = 1; q < ranks; ++q)
        damage_displs[q] = damage_displs[q - 1] + damage_counts[q - 1];
      damage_received.resize(
          static_cast<std::size_t>(damage_displs[ranks - 1] + damage_counts[ranks - 1]));
    }
    MPI_Gatherv(damage_send.data(), my_count, MPI_DOUBLE, damage_received.data(),
                damage_counts.data(), damage_displs.data(), MPI_DOUBLE, 0, comm);
  };
  auto damage_step = [&](int damaged) {
    const int records = static_cast<int>(damage_received.size()) / record_size;
    LSMA_REQUIRE(records == damaged, "distributed run: " + std::to_string(damaged) +
                                         " triangles damaged, " + std::to_string(records) +
                                         " records received");
    std::vector<int> order(records);
    for (int r = 0; r < records; ++r) order[r] = r;
    auto id = [&](int r) { return damage_received[static_cast<std::size_t>(record_size) * r]; };
    std::sort(order.begin(), order.end(), [&](int a, int b) { return id(a) < id(b); });
    std::vector<DamageStep> steps;
    std::vector<TriangleSofteningState> states;
    std::vector<double> terms;
    auto& nodes = p.lattice.nodes;
    for (int r : order) {
      const double* x = damage_received.data() + static_cast<std::size_t>(record_size) * r;
      const int e = static_cast<int>(x[0]);
      steps.push_back({e, x[1], x[2]});
      states.push_back({x[3], x[4], x[5], x[6], x[7]});
      terms.push_back(x[8]);
      const auto& corners = p.lattice.elements.tri[e];
      for (int c = 0; c < 3; ++c) {
        nodes.u[corners[c]] = x[9 + 3 * c];
        nodes.v[corners[c]] = x[10 + 3 * c];
        nodes.phi[corners[c]] = x[11 + 3 * c];
      }
    }
    const std::size_t first = shadow->log().size();
    shadow->apply_damage(p.lattice, steps, states, nodes.u.data(), nodes.v.data(), nodes.phi.data(),
                         sim.time(), sim.step_count());
    for (double t : terms) softening_dissipation += t;
    return break_in_rule(first);
  };
  // A row of timeseries.csv (rank 0): the ledger's checks, the guard, the probe rules. Returns
  // the first probe rule that holds (-1: none).
  auto row = [&](long step) {
    if (step == 0) initial_total = energy.initial_total = energy.total();
    // The points' rule only where some rank's points failed it: the arrays are then gathered.
    const auto& nodes = p.lattice.nodes;
    const bool rot = p.lattice.has_rotation(), arrays = points_failed;
    auto at = [&](const double* a, bool read = true) { return arrays && read ? a : nullptr; };
    if (auto trip = guard->check(step, energy, at(nodes.u.data()), at(nodes.v.data()),
                                 at(nodes.phi.data(), rot), at(velocity[0].data()),
                                 at(velocity[1].data()), at(velocity[2].data(), rot)))
      throw RunFailure(trip->message());
    r.ledger_check.observe(energy);
    if (r.ledger_check.scale() > 0)
      balance_ratio = std::abs(energy.balance()) / r.ledger_check.scale();
    probe_values = probes_now();
    if (csv) {
      csv->add(time_series_row(step, energy, probe_values));
      csv->flush();
    }
    flush_breaks();
    int rule = -1;
    for (std::size_t s = 0; s < stops.size(); ++s) {
      if (stops[s].criterion != StopCriterion::probe_peak) continue;
      const double x = std::abs(probe_values[stops[s].probe_index].value);
      peak[s] = std::max(peak[s], x);
      rows_below[s] = x < stops[s].below_fraction_of_peak * peak[s] ? rows_below[s] + 1 : 0;
      if (rows_below[s] >= stops[s].rows_below && rule < 0) rule = static_cast<int>(s);
    }
    return rule;
  };
  // A frame of the series (every rank): the pieces, and on rank 0 the .pvtu files and the
  // .pvd indexes, which list the .pvtu files.
  auto stem = [](const std::string& vtu) { return vtu.substr(0, vtu.size() - 4); };
  auto frame = [&](long step) {
    write_pieces(stem(frame_name("lattice", step)), stem(frame_name("springs", step)));
    frame_steps.push_back(step);
    frame_times.push_back(sim.time());
    if (!root) return;
    std::vector<std::pair<double, std::string>> lattice_frames, spring_frames;
    for (std::size_t f = 0; f < frame_steps.size(); ++f) {
      lattice_frames.emplace_back(
          frame_times[f], frame_in_dir(dir, stem(frame_name("lattice", frame_steps[f])) + ".pvtu"));
      spring_frames.emplace_back(
          frame_times[f], frame_in_dir(dir, stem(frame_name("springs", frame_steps[f])) + ".pvtu"));
    }
    write_file_atomically((dir / "lattice.pvd").string(), pvd_index(lattice_frames));
    write_file_atomically((dir / "springs.pvd").string(), pvd_index(spring_frames));
  };
  // A failure on rank 0 leaves the folder as one process leaves it: the rows so far, summary
  // "failed".
  auto on_root = [&](const std::function<int()>& fn) {
    return agree_on_root([&] {
      try {
        return fn();
      } catch (const std::exception& e) {
        r.status = "failed";
        r.reason = e.what();
        if (files) {
          try {
            if (csv) csv->flush();
            flush_breaks();
            probe_values = probes_now();  // at the step it failed, as one process's summary
            summary();
          } catch (...) {  // the first error is the one to report
          }
        }
        throw;
      }
    });
  };

  // The checkpoint after step k (run/checkpoint.hpp): the file one process writes, the
  // streamed files flushed first and the external work added up to the step.
  long last_row = resumed.step;
  auto write_checkpoint = [&](long k) {
    gather_work(k - last_row);
    last_row = k;
    RunRecords now;
    on_root([&] {
      if (csv) csv->flush();
      flush_breaks();
      now = {.step = k,
             .logged = shadow ? static_cast<long>(shadow->log().size()) : 0L,
             .broken = broken,
             .breaks_written = static_cast<long>(breaks_written),
             .balance_ratio = balance_ratio,
             .guard_max_work = guard->max_work(),
             .peak = peak,
             .rows_below = rows_below,
             .frame_steps = frame_steps,
             .frame_times = frame_times,
             .timeseries_bytes = static_cast<long>(csv->bytes()),
             .timeseries_crc = static_cast<long>(csv->crc()),
             .breaks_bytes = breaks_csv ? static_cast<long>(breaks_csv->bytes()) : 0L,
             .breaks_crc = breaks_csv ? static_cast<long>(breaks_csv->crc()) : 0L};
      return 0;
    });
    const std::string bytes =
        distributed_checkpoint(piece, p.deck, p.lattice,
                               {.external_work = external_work,
                                .fracture_dissipation = fracture_dissipation,
                                .softening_dissipation = softening_dissipation,
                                .initial_total = initial_total},
                               root ? &r.ledger_check : nullptr, root ? &now : nullptr);
    on_root([&] {
      write_file_atomically((dir / checkpoint_file_name).string(), bytes);
      summary();  // still "running": it names the checkpoint's step
      return 0;
    });
  };

  const auto t_loop = std::chrono::steady_clock::now();
  auto t_report = t_loop;
  collect_row();
  if (resume) {  // its folder has the row and frame of step 0
    on_root([&] {
      probe_values = probes_now();
      return 0;
    });
  } else {
    on_root([&] { return row(0), 0; });
    if (series) frame(0);
  }
  on_root([&] {
    if (files) summary();
    return 0;
  });
  long k = resumed.step;
  const long first = k;
  std::size_t seen = 0;  // entries of the local fracture's log counted
  for (bool last = k >= total; !last;) {
    if (rate_law) keep_start_velocities();
    sim.step();
    ++k;
    // Breaks and damage: each rank counts those it decides (the springs whose node i it
    // owns, the softening triangles whose lowest corner it owns), and in a step where the
    // ranks' sum is > 0 rank 0 steps the shadow on the gathered positions.
    int break_rule = -1;
    if (fractures) {
      std::array<int, 2> decided = {0, 0}, count = {0, 0};  // springs broken, triangles damaged
      for (const auto& log = fracture->log(); seen < log.size(); ++seen)
        if (log[seen].mode != BreakMode::released && part[sp.i[springs[log[seen].spring]]] == rank)
          ++decided[0];
      for (const DamageStep& d : fracture->last_damaged())
        decided[1] += decides_triangle[d.triangle];
      MPI_Allreduce(decided.data(), count.data(), 2, MPI_INT, MPI_SUM, comm);
      if (count[0] == 0 && count[1] > 0 && records_suffice) {
        ++damage_steps;
        gather_damage();
        break_rule = on_root([&] { return damage_step(count[1]); });
      } else if (count[0] + count[1] > 0) {
        broken += count[0];
        ++shadow_steps;
        gather_state(3, all_owned);
        if (rate_law) gather_start_velocities();
        break_rule = on_root([&] { return break_step(count[0], count[1]); });
      }
    }
    // The rules every rank decides alike, and rank 0's break_in rules: the first that holds.
    int rule = -1;
    for (std::size_t s = 0; s < stops.size() && rule < 0; ++s)
      if (static_cast<int>(s) == break_rule ||
          (stops[s].criterion == StopCriterion::broken_at_least &&
           broken >= stops[s].broken_at_least) ||
          (stops[s].criterion == StopCriterion::at_time &&
           k >= static_cast<long>(std::ceil(stops[s].at_time / dt - 1e-9))))
        rule = static_cast<int>(s);
    const bool is_row = k % out.csv_interval == 0 || rule >= 0 || k == total;
    if (is_row) {
      gather_work(k - last_row);  // the row's external work, before its ledger
      last_row = k;
      collect_row();
      // The first rule that holds, in deck order: those decided here, or a probe rule at the row.
      const int probe_rule = on_root([&] { return row(k); });
      if (probe_rule >= 0 && (rule < 0 || probe_rule < rule)) rule = probe_rule;
    }
    if (rule >= 0) {
      r.stop_rule = rule;
      r.stopped_by = stops[rule].name;
    }
    last = rule >= 0 || k == total;
    if (series && (k % out.vtu_interval == 0 || last)) frame(k);
    // SIGINT / SIGTERM (run/interrupt.hpp) on some rank: every rank learns it at the next row
    // (the row's MPI_Allreduce), and the run ends there, resumable, as one process ends it
    // after its step.
    if (is_row && !last && agreed_signal != 0) {
      r.signal = agreed_signal;
      r.status = "interrupted";
      r.reason = std::string(r.signal == SIGINT ? "SIGINT" : "SIGTERM") + " received; stopped " +
                 "after step " + std::to_string(k) + " with a checkpoint (lsma run --resume)";
      r.stopped_by = "interrupt";
      p.times.solve = seconds_since(t_loop);
      if (files) write_checkpoint(k);  // and summary.json, "interrupted"
      r.steps = k;
      r.end_time = sim.time();
      on_root([&] {
        r.energy = energy;
        r.probes = probe_values;
        if (shadow) r.breaks = shadow->log();
        return 0;
      });
      return r;
    }
    if (files && out.checkpoint_interval > 0 && k % out.checkpoint_interval == 0 && !last)
      write_checkpoint(k);
    if (root && progress && (seconds_since(t_report) > 0.5 || last)) {
      t_report = std::chrono::steady_clock::now();
      const double rate = (k - first) / std::max(1e-9, seconds_since(t_loop));
      progress({k, total, rate, (total - k) / std::max(rate, 1e-9), fractures ? broken : -1,
                balance_ratio, last});
    }
  }
  p.times.solve = seconds_since(t_loop);
  r.status = "completed";
  r.reason = r.stopped_by == "end_time" ? "reached end_time" : "stop rule " + r.stopped_by;
  r.steps = k;
  r.end_time = sim.time();
  if (files && out.vtu && !series) write_pieces("lattice", "springs");
  {  // what each rank held and sent (summary.json "distributed")
    double sent = 0, received = 0;
    for (const auto& link : halo.pattern().links) {
      sent += static_cast<double>(link.send.size());
      received += static_cast<double>(link.recv.size());
    }
    const std::array<double, stat_count> mine_stats = {
        static_cast<double>(mine.owned.size()),
        static_cast<double>(mine.ghosts.size()),
        static_cast<double>(halo.pattern().links.size()),
        static_cast<double>(springs.size()),
        sent,
        received,
        halo_wait,
        p.times.solve};
    if (root) rank_stats.resize(static_cast<std::size_t>(stat_count) * ranks);
    MPI_Gather(mine_stats.data(), stat_count, MPI_DOUBLE, rank_stats.data(), stat_count, MPI_DOUBLE,
               0, comm);
  }
  on_root([&] {
    r.energy = energy;
    r.probes = probe_values;
    r.frames = static_cast<long>(frame_steps.size());
    r.seconds = seconds_since(t_start);
    if (shadow) r.breaks = shadow->log();
    if (files) summary();
    return 0;
  });
  return r;
}

}  // namespace lsma

#include "lsma/verify/rotation_study.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "lsma/core/error.hpp"
#include "lsma/forces/linear_kernel.hpp"
#include "lsma/forces/node_frame_forces.hpp"
#include "lsma/io/deck.hpp"
#include "lsma/mapping/born_model.hpp"
#include "lsma/run/problem.hpp"
#include "lsma/verify/data_dir.hpp"
#include "lsma/verify/format.hpp"
#include "lsma/verify/plot_script.hpp"

namespace lsma {

namespace {

template <class Kernel>
double spurious(Kernel& kernel, const Lattice& lat, double theta, bool rotate_phi) {
  const int n = lat.n_nodes();
  std::vector<double> u(n), v(n), phi(n, rotate_phi ? theta : 0.0), fu(n), fv(n), fp(n);
  for (int a = 0; a < n; ++a) {
    const double x = lat.nodes.x0[a], y = lat.nodes.y0[a];
    u[a] = std::cos(theta) * x - std::sin(theta) * y - x;
    v[a] = std::sin(theta) * x + std::cos(theta) * y - y;
  }
  kernel.compute(lat, u.data(), v.data(), phi.data(), fu.data(), fv.data(), fp.data());
  double w = 0;
  for (int a = 0; a < n; ++a) w = std::max({w, std::abs(fu[a]), std::abs(fv[a]), std::abs(fp[a])});
  return w / spring_force_scale(lat);
}

}  // namespace

StudyReport rotation_study() {
  // The scene is the committed deck; the study changes only the element it maps. The report
  // describes the plate from the deck, which must be one generated rectangle of one material.
  const std::string path = data_dir() + "/examples/rotation/rotation.toml";
  Deck deck = read_deck(path);
  if (deck.mesh.kind != MeshKind::rectangle || deck.materials.size() != 1)
    throw InputError(path + ": the rotation study needs a rectangle [mesh] and one [[material]]");
  const auto lattice_of = [&deck](ElementModel model) {
    deck.model = model;
    return build_problem(deck).lattice;
  };
  const Lattice lsma = lattice_of(ElementModel::lsma);
  const Lattice opt = lattice_of(ElementModel::opt);
  const Lattice born = born_lattice(lattice_of(ElementModel::cst));
  const std::vector<double> degrees = {0.01, 0.1, 1, 5, 10, 30, 60, 90, 120, 150, 180};
  const RectangleMeshSpec& r = deck.mesh.rectangle;
  const MaterialSpec& m = deck.materials[0];
  const std::string cells = std::to_string(r.nx) + " x " + std::to_string(r.ny);

  nlohmann::json j;
  j["case"] = "rigid rotation of a " + cells + " lattice (paper Fig. 1, docs/model.md §8)";
  j["measure"] = "max nodal force / (|S| L0 of the stiffest spring)";
  std::string md = "## Rigid rotation: spurious forces (paper Fig. 1, docs/model.md §8)\n\n";
  md += "A " + fmt("%g", r.lx) + " m x " + fmt("%g", r.ly) + " m lattice (" + cells + " cells, " +
        to_string(r.diagonal) + " diagonals, plane " + to_string(deck.plane) +
        ", E = " + fmt("%g", m.E / 1e9) + " GPa, nu = " + fmt("%g", m.nu) +
        ") turned rigidly by theta (u = (R - I) X; phi = theta where the model has phi). Entry: "
        "the largest nodal force over |S| L0 of the stiffest spring (the force of a unit "
        "strain). Broken: 10 % of the springs, at random (seed 7).\n\n";
  md +=
      "| theta [deg] | Born | LSMA, global differences | LSMA node frame (phi) | LSMA node frame "
      "(chords) | "
      "Born, broken | LSMA global, broken | node frame (chords), broken | OPT linear | OPT linear, "
      "broken | "
      "OPT node frame (chords), broken |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (bool broken : {false, true}) {
    Lattice L = lsma, B = born, O = opt;
    if (broken) {
      std::mt19937 rng(7);
      std::uniform_real_distribution<double> uni(0, 1);
      for (int s = 0; s < L.n_springs(); ++s)
        if (uni(rng) < 0.1)
          L.springs.state[s] = B.springs.state[s] = O.springs.state[s] = SpringState::broken;
    }
    for (double deg : degrees) {
      const double t = deg * M_PI / 180;
      SpringForceKernel linear;
      NodeFrameForceKernel by_phi(NodeFrame::phi), by_chords(NodeFrame::chords);
      j[broken ? "broken" : "intact"].push_back(
          {{"theta_deg", deg},
           {"born", spurious(linear, B, t, false)},
           {"lsma_global", spurious(linear, L, t, true)},
           {"node_frame_phi", spurious(by_phi, L, t, true)},
           {"node_frame_chords", spurious(by_chords, L, t, true)},
           {"opt_linear", spurious(linear, O, t, true)},
           {"opt_node_frame_chords", spurious(by_chords, O, t, true)}});
    }
  }
  for (std::size_t k = 0; k < degrees.size(); ++k) {
    const auto& a = j["intact"][k];
    const auto& b = j["broken"][k];
    md += "| " + fmt("%g", degrees[k]) + " | " + fmt("%.2e", a["born"].get<double>()) + " | " +
          fmt("%.2e", a["lsma_global"].get<double>()) + " | " +
          fmt("%.1e", a["node_frame_phi"].get<double>()) + " | " +
          fmt("%.1e", a["node_frame_chords"].get<double>()) + " | " +
          fmt("%.2e", b["born"].get<double>()) + " | " +
          fmt("%.2e", b["lsma_global"].get<double>()) + " | " +
          fmt("%.1e", b["node_frame_chords"].get<double>()) + " | " +
          fmt("%.2e", a["opt_linear"].get<double>()) + " | " +
          fmt("%.2e", b["opt_linear"].get<double>()) + " | " +
          fmt("%.1e", b["opt_node_frame_chords"].get<double>()) + " |\n";
  }
  md +=
      "\nThe Born model's spurious shear grows like theta from the smallest angle (Fig. 1: a shear "
      "spring cannot "
      "tell a rotation from a shear); the linear LSMA springs are rotation invariant to first "
      "order in an intact "
      "lattice (their error grows like theta^2) but not once springs are broken; the node-frame "
      "forces stay at "
      "round-off at every angle, intact or broken. OPT's linear springs are the linearized "
      "node-frame form "
      "(docs/opt.md): rotation invariant to first order intact and broken alike (error like "
      "theta^2).";
  md += " Figure: rotation.png.\n";
  return {"rotation", j.dump(1) + "\n", md, {}};
}

std::string rotation_after_write(const std::string& dir) {
  return run_plot_script("plot_rotation.py", dir, "rotation.png");
}

}  // namespace lsma

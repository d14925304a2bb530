#include "lsma/verify/follower_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <utility>

#include "lsma/core/error.hpp"
#include "lsma/run/problem.hpp"
#include "lsma/run/static_run.hpp"
#include "lsma/verify/data_dir.hpp"
#include "lsma/verify/elastica.hpp"
#include "lsma/verify/format.hpp"
#include "lsma/verify/plot_script.hpp"

namespace lsma {

namespace {

// §6.2 data: l = 10 m, h = 0.1 m, b = 1 m, E = 1.2e6 Pa, nu = 0.
constexpr double l = 10.0, h = 0.1, b = 1.0, E = 1.2e6, nu = 0.0;
constexpr double EI = E * b * h * h * h / 12.0;

}  // namespace

Deck follower_deck(const FollowerCase& c) {
  // The scene is the committed deck; a case changes only the model, the cells, the diagonal
  // pattern and the load levels (the deck's q0 = 10 in ten steps becomes q0_max in
  // load_steps steps).
  Deck d = read_deck(data_dir() + "/examples/follower_cantilever/follower_cantilever.toml");
  d.model = c.model;
  d.mesh.rectangle.nx = c.nx;
  d.mesh.rectangle.ny = c.ny;
  d.mesh.rectangle.diagonal = c.diagonal;
  d.mesh.count_reading = "cells";
  d.analysis.nonlinear.load_steps = c.load_steps;
  for (auto& load : d.loads)
    if (load.kind == LoadSpec::Kind::follower) load.q = c.q0_max * EI / (l * l * l);
  return d;
}

FollowerResult run_follower(const FollowerCase& c) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> levels;  // as run_static's load factors k / load_steps, times q0_max
  for (int k = 1; k <= c.load_steps; ++k) levels.push_back(c.q0_max * k / c.load_steps);
  Problem p = build_problem(follower_deck(c));
  std::vector<int> axis;  // the mid-line row (ny even) or the bottom row
  for (int i = 0; i <= c.nx; ++i) axis.push_back((c.ny % 2 == 0 ? c.ny / 2 : 0) * (c.nx + 1) + i);

  const std::vector<ElasticaPoint> ref = follower_elastica(levels);
  FollowerResult out;
  out.nodes = p.lattice.n_nodes();
  out.springs = p.lattice.n_springs();
  const auto on_level = [&](const Problem& P, const LoadLevel& level) {
    auto probe = [&](const char* name) {
      for (const auto& v : level.probes)
        if (v.name == name) return v.value;
      throw InputError(P.deck.path + ": the follower study needs a probe named '" + name + "'");
    };
    const std::size_t k = out.rows.size();
    FollowerRow r;
    r.q0 = levels[k];
    r.ux_over_l = probe("tip_u") / l;
    r.uy_over_l = probe("tip_v") / l;
    r.tip_phi = probe("tip_phi");
    r.tip_rotation = probe("tip_rotation");  // finite, continuous from level to level
    r.ref_ux_over_l = ref[k].tip_x - 1.0;
    r.ref_uy_over_l = ref[k].tip_y;
    r.ref_tip_rotation = ref[k].tip_rotation;
    r.error_percent_of_l = 100 * std::max(std::abs(r.ux_over_l - r.ref_ux_over_l),
                                          std::abs(r.uy_over_l - r.ref_uy_over_l));
    r.newton_iterations = level.newton_iterations;
    r.newton_residual = level.relative_residual;
    const auto& nd = P.lattice.nodes;
    for (int a : axis) {
      r.axis_x.push_back((nd.x0[a] + nd.u[a]) / l);
      r.axis_y.push_back((nd.y0[a] + nd.v[a] - h / 2) / l);
    }
    out.rows.push_back(std::move(r));
  };
  run_static(p, on_level);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::string follower_after_write(const std::string& dir) {
  return run_plot_script("plot_follower.py", dir, "follower.png");
}

StudyReport follower_study() {
  FollowerCase c;
  const FollowerResult res = run_follower(c);
  // Felippa's OPT in the same lattice, and on a lattice sixteen times coarser (issue 6).
  FollowerCase opt_same = c, opt_coarse = c;
  opt_same.model = opt_coarse.model = ElementModel::opt;
  opt_coarse.nx = 200;
  opt_coarse.ny = 2;
  const std::vector<std::pair<FollowerCase, FollowerResult>> others = {
      {opt_same, run_follower(opt_same)}, {opt_coarse, run_follower(opt_coarse)}};
  std::vector<double> levels;
  for (const auto& r : res.rows) levels.push_back(r.q0);
  const std::vector<ElasticaPoint> ref = follower_elastica(levels, 2000, 0.25, 101);
  auto max_error = [](const FollowerResult& fr) {
    double worst = 0;
    for (const auto& r : fr.rows) worst = std::max(worst, r.error_percent_of_l);
    return worst;
  };
  auto cells = [](const FollowerCase& fc) {
    return std::to_string(fc.nx) + " x " + std::to_string(fc.ny);
  };
  nlohmann::json j;
  j["case"] = "follower-load cantilever (paper 6.2)";
  j["setup"] = {{"l", l},
                {"h", h},
                {"b", b},
                {"E", E},
                {"nu", nu},
                {"plane", "stress"},
                {"model", "lsma"},
                {"cells", {c.nx, c.ny}},
                {"diagonal", to_string(c.diagonal)},
                {"nodes", res.nodes},
                {"springs", res.springs},
                {"spring_forces", "element co-rotated (objective)"},
                {"solver", "Newton per load level, coloured complex-step tangent, SparseLU"},
                {"newton_tolerance", 1e-10},
                {"seconds", res.seconds}};
  const double worst = max_error(res);
  for (std::size_t k = 0; k < res.rows.size(); ++k) {
    const auto& r = res.rows[k];
    nlohmann::json row = {{"q0", r.q0},
                          {"ux_over_l", r.ux_over_l},
                          {"uy_over_l", r.uy_over_l},
                          {"tip_rotation", r.tip_rotation},
                          {"tip_phi", r.tip_phi},
                          {"elastica_ux_over_l", r.ref_ux_over_l},
                          {"elastica_uy_over_l", r.ref_uy_over_l},
                          {"elastica_tip_rotation", r.ref_tip_rotation},
                          {"error_percent_of_l", r.error_percent_of_l},
                          {"newton_iterations", r.newton_iterations},
                          {"newton_relative_residual", r.newton_residual}};
    if (static_cast<int>(r.q0) % 5 == 0 && r.q0 == std::floor(r.q0)) {
      row["axis_x"] = r.axis_x;
      row["axis_y"] = r.axis_y;
      row["elastica_axis_x"] = ref[k].x;
      row["elastica_axis_y"] = ref[k].y;
    }
    j["rows"].push_back(row);
  }
  j["max_error_percent_of_l"] = worst;
  for (const auto& [oc, orr] : others) {
    nlohmann::json o = {{"model", to_string(oc.model)}, {"cells", {oc.nx, oc.ny}},
                        {"nodes", orr.nodes},           {"springs", orr.springs},
                        {"seconds", orr.seconds},       {"max_error_percent_of_l", max_error(orr)}};
    for (const auto& r : orr.rows)
      o["rows"].push_back({{"q0", r.q0},
                           {"ux_over_l", r.ux_over_l},
                           {"uy_over_l", r.uy_over_l},
                           {"tip_rotation", r.tip_rotation},
                           {"tip_phi", r.tip_phi},
                           {"error_percent_of_l", r.error_percent_of_l},
                           {"newton_iterations", r.newton_iterations}});
    j["other_models"].push_back(o);
  }

  std::string md = "## Follower-load cantilever, large deflection (paper §6.2, Fig. 8)\n\n";
  md +=
      "l = 10 m, h = 0.1 m, b = 1 m, E = 1.2e6 Pa, nu = 0, plane stress; q = q0 EI/l^3 per unit "
      "length "
      "on the top face, normal to it as it deforms; left end fixed in u, v, phi. Lattice: lsma, " +
      cells(c) + " cells (" + to_string(c.diagonal) + "), " + std::to_string(res.nodes) +
      " points, " + std::to_string(res.springs) +
      " springs, element co-rotated spring forces. Newton per level to a relative force residual "
      "of 1e-10. The deck is examples/follower_cantilever/follower_cantilever.toml with these "
      "cells and " +
      std::to_string(c.load_steps) + " equal load steps to q0 = " + fmt("%.0f", c.q0_max) +
      ", run as `lsma run` runs it. "
      "Reference: the inextensible elastica solved here by shooting (`verify/elastica.cpp`). Tip "
      "displacement = mean over the free end's lattice points; tip rotation = the rotation of "
      "the best rigid fit of the end section's points (the deck's section_rotation probe; the "
      "mean nodal phi, in the JSON as tip_phi, overshoots it: Allman's phi is a vertex "
      "rotation).\n\n";
  md +=
      "| q0 | ux/l | elastica | uy/l | elastica | tip rotation [rad] | elastica theta | error [% "
      "of l] | Newton its | residual |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : res.rows)
    md += "| " + fmt("%.0f", r.q0) + " | " + fmt("%.4f", r.ux_over_l) + " | " +
          fmt("%.4f", r.ref_ux_over_l) + " | " + fmt("%.4f", r.uy_over_l) + " | " +
          fmt("%.4f", r.ref_uy_over_l) + " | " + fmt("%.4f", r.tip_rotation) + " | " +
          fmt("%.4f", r.ref_tip_rotation) + " | " + fmt("%.3f", r.error_percent_of_l) + " | " +
          std::to_string(r.newton_iterations) + " | " + fmt("%.1e", r.newton_residual) + " |\n";
  md += "\nLargest error over all levels: " + fmt("%.3f", worst) +
        " % of l (target: 1 %). Study time " + fmt("%.1f", res.seconds) +
        " s. Figure: follower.png.\n";

  md +=
      "\nThe three models side by side (opt: Felippa's optimal ANDES triangle, same springs and "
      "element "
      "co-rotation; docs/opt.md). Error [% of l] = max(|ux - elastica|, |uy - elastica|) / l; tip "
      "rotation "
      "from the end section, with the mean nodal phi in brackets. The cst lattice has no phi and "
      "is not "
      "run here.\n\n";
  md += "| q0 | elastica theta | lsma " + cells(c) + ": error | rotation (phi) |";
  for (const auto& [oc, orr] : others)
    md.append(" opt ").append(cells(oc)).append(": error | rotation (phi) |");
  md += "\n|---|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < res.rows.size(); ++k) {
    const auto& r = res.rows[k];
    if (static_cast<int>(r.q0) % 5 != 0 && r.q0 != 1) continue;
    md += "| " + fmt("%.0f", r.q0) + " | " + fmt("%.4f", r.ref_tip_rotation) + " | " +
          fmt("%.3f", r.error_percent_of_l) + " | " + fmt("%.4f", r.tip_rotation) + " (" +
          fmt("%.4f", r.tip_phi) + ") |";
    for (const auto& [oc, orr] : others) {
      const auto& o = orr.rows[k];
      md.append(" ")
          .append(fmt("%.3f", o.error_percent_of_l))
          .append(" | ")
          .append(fmt("%.4f", o.tip_rotation));
      md.append(" (").append(fmt("%.4f", o.tip_phi)).append(") |");
    }
    md += "\n";
  }
  md += "\nLargest error over all 40 levels [% of l]: lsma " + cells(c) + " " + fmt("%.3f", worst);
  for (const auto& [oc, orr] : others)
    md.append(", opt ")
        .append(cells(oc))
        .append(" ")
        .append(fmt("%.3f", max_error(orr)))
        .append(" (")
        .append(fmt("%.1f", orr.seconds))
        .append(" s)");
  md += ".\n";
  return {"follower", j.dump(1) + "\n", md, {}};
}

}  // namespace lsma

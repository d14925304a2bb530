#include "lsma/verify/follower_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <utility>

#include "lsma/bc/follower_load.hpp"
#include "lsma/core/error.hpp"
#include "lsma/forces/element_corotated_forces.hpp"
#include "lsma/mapping/element_blocks.hpp"
#include "lsma/mapping/spring_mapping.hpp"
#include "lsma/mesh/structured_mesh.hpp"
#include "lsma/statics/load_stepping.hpp"
#include "lsma/statics/newton_solver.hpp"
#include "lsma/verify/elastica.hpp"
#include "lsma/verify/format.hpp"
#include "lsma/verify/plot_script.hpp"

namespace lsma {

namespace {

// §6.2 data: l = 10 m, h = 0.1 m, b = 1 m, E = 1.2e6 Pa, nu = 0.
constexpr double l = 10.0, h = 0.1, b = 1.0, E = 1.2e6, nu = 0.0;
constexpr double EI = E * b * h * h * h / 12.0;

}  // namespace

FollowerResult run_follower(const FollowerCase& c) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> levels = c.q0_levels;
  if (levels.empty())
    for (int k = 1; k <= 40; ++k) levels.push_back(k);
  RectangleSpec rs;
  rs.lx = l;
  rs.ly = h;
  rs.nx = c.nx;
  rs.ny = c.ny;
  rs.diagonal = c.diagonal;
  const TriMesh mesh = rectangle_mesh(rs);
  FeModel fe;
  fe.model = c.model;
  fe.plane = PlaneState::stress;
  fe.thickness = b;
  fe.region_material = {Material{"beam", E, nu, 1.0}};
  Lattice lat = map_fe_to_springs(mesh, fe).lattice;
  const ElementBlocks elements = element_blocks(mesh, fe, lat);
  BoundaryConditions clamp(mesh.n_nodes());
  for (int d = 0; d < 3; ++d) add_support(clamp, mesh.node_groups.at("left"), d, 0.0);
  FollowerLoad load = follower_load_on(mesh, lat, mesh.node_groups.at("top"), EI / (l * l * l));
  const auto& tip = mesh.node_groups.at("right");
  std::vector<int> axis;  // the mid-line row (ny even) or the bottom row
  for (int i = 0; i <= c.nx; ++i) axis.push_back((c.ny % 2 == 0 ? c.ny / 2 : 0) * (c.nx + 1) + i);

  const std::vector<ElasticaPoint> ref = follower_elastica(levels);
  FollowerResult out;
  out.nodes = lat.n_nodes();
  out.springs = lat.n_springs();
  double q_done = 0, previous_theta = 0;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const double q0 = levels[k];
    // Newton from the previous level; a level that does not converge is split in halves.
    const LoadsAtFactor loads_at = [&](double scale) -> ExternalForces {
      return [&load, scale](const Lattice& L, const Complex* u, const Complex* v, Complex* fx,
                            Complex* fy, Complex* m) {
        add_follower_forces(load, L.nodes, u, v, scale, fx, fy, m);
      };
    };
    NewtonOptions opt;
    opt.tolerance = 1e-10;
    opt.max_iterations = 25;
    opt.elements = &elements;
    const LoadStepResult step =
        step_load_factor(lat, clamp.prescribed, loads_at, q_done, q0, opt, 1e-3);
    const NewtonResult& nr = step.last;
    const int total_iterations = step.iterations;
    q_done = q0;
    FollowerRow r;
    r.q0 = q0;
    for (int a : tip) {
      r.ux_over_l += lat.nodes.u[a] / l / tip.size();
      r.uy_over_l += lat.nodes.v[a] / l / tip.size();
      r.tip_phi += lat.nodes.phi[a] / tip.size();
    }
    {  // the end section's rotation from positions: its bottom-to-top vector turned by -90 deg
      const int bot = tip.front(), top = tip.back();
      const double tx = lat.nodes.x0[top] + lat.nodes.u[top] - lat.nodes.x0[bot] - lat.nodes.u[bot];
      const double ty = lat.nodes.y0[top] + lat.nodes.v[top] - lat.nodes.y0[bot] - lat.nodes.v[bot];
      double theta = std::atan2(-tx, ty);
      theta += 2 * M_PI * std::round((previous_theta - theta) / (2 * M_PI));  // continuous past pi
      r.tip_rotation = previous_theta = theta;
    }
    r.ref_ux_over_l = ref[k].tip_x - 1.0;
    r.ref_uy_over_l = ref[k].tip_y;
    r.ref_tip_rotation = ref[k].tip_rotation;
    r.error_percent_of_l = 100 * std::max(std::abs(r.ux_over_l - r.ref_ux_over_l),
                                          std::abs(r.uy_over_l - r.ref_uy_over_l));
    r.newton_iterations = total_iterations;
    r.newton_residual = nr.relative_residual;
    for (int a : axis) {
      r.axis_x.push_back((lat.nodes.x0[a] + lat.nodes.u[a]) / l);
      r.axis_y.push_back((lat.nodes.y0[a] + lat.nodes.v[a] - h / 2) / l);
    }
    out.rows.push_back(std::move(r));
  }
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
                {"solver", "Newton per load level, coloured finite-difference tangent, SparseLU"},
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
      "of 1e-10. "
      "Reference: the inextensible elastica solved here by shooting (`verify/elastica.cpp`). Tip "
      "displacement = "
      "mean over the free end's lattice points; tip rotation = the end section's rotation from its "
      "corner "
      "positions (the mean nodal phi, in the JSON as tip_phi, overshoots it: Allman's phi is a "
      "vertex "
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

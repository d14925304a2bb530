#include "lsma/verify/cantilever_study.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "lsma/run/problem.hpp"
#include "lsma/run/static_run.hpp"
#include "lsma/verify/data_dir.hpp"
#include "lsma/verify/format.hpp"
#include "lsma/verify/paper_tables.hpp"

namespace lsma {

namespace {

const int table1_lattices[5][2] = {{20, 2}, {100, 2}, {200, 2}, {200, 4}, {400, 4}};
// The paper's model, its baseline, and Felippa's OPT mapped into the same lattice (issue 6).
const ElementModel study_models[3] = {ElementModel::lsma, ElementModel::cst, ElementModel::opt};

std::string lattice_name(int mx, int my) { return std::to_string(mx) + "x" + std::to_string(my); }

}  // namespace

Deck cantilever_deck(const CantileverCase& c) {
  // The scene is the committed deck; a case changes only the model, the counts and how they
  // are read, and the diagonal pattern (the deck itself is the lsma 400 x 4 points case).
  Deck d = read_deck(data_dir() + "/examples/cantilever/cantilever.toml");
  d.model = c.model;
  const bool points = c.reading == "points";
  d.mesh.rectangle.nx = points ? c.mx - 1 : c.mx;
  d.mesh.rectangle.ny = points ? c.my - 1 : c.my;
  d.mesh.rectangle.diagonal = c.diagonal;
  d.mesh.count_reading = c.reading;
  return d;
}

CantileverRow run_cantilever(const CantileverCase& c) {
  const CantileverData beam;
  Problem p = build_problem(cantilever_deck(c));
  const StaticRun run = run_static(p);
  CantileverRow r;
  r.c = c;
  r.nodes = p.lattice.n_nodes();
  r.springs = p.lattice.n_springs();
  r.tip_deflection = run.probes[0].value;
  r.tip_rotation_section = run.probes[1].value;
  r.tip_rotation_phi = run.probes[2].value;
  r.error_percent =
      100.0 * std::abs(r.tip_deflection - beam.theory_deflection()) / beam.theory_deflection();
  r.rotation_error_percent =
      100.0 * std::abs(r.tip_rotation_section - beam.theory_rotation()) / beam.theory_rotation();
  return r;
}

StudyReport cantilever_study() {
  const CantileverData beam;
  std::vector<CantileverRow> rows;
  for (ElementModel model : study_models)
    for (const char* reading : {"points", "cells"})
      for (DiagonalPattern diag :
           {DiagonalPattern::alternating, DiagonalPattern::one_way, DiagonalPattern::crossed})
        for (const auto& l : table1_lattices)
          rows.push_back(run_cantilever({model, l[0], l[1], reading, diag}));
  // Convergence: LSMA on finer lattices (cells reading, alternating diagonals).
  std::vector<CantileverRow> conv;
  for (ElementModel model : study_models)
    for (const auto& l : {std::array<int, 2>{800, 8}, std::array<int, 2>{1600, 16}})
      conv.push_back(run_cantilever({model, l[0], l[1], "cells", DiagonalPattern::alternating}));

  nlohmann::json j;
  j["case"] = "cantilever (paper 6.1)";
  j["theory"] = {{"tip_deflection", beam.theory_deflection()},
                 {"tip_rotation", beam.theory_rotation()}};
  j["setup"] = {{"l", beam.l},   {"h", beam.h}, {"b", beam.b},      {"E", beam.E},
                {"nu", beam.nu}, {"F", beam.F}, {"plane", "stress"}};
  auto to_json = [](const CantileverRow& r, bool convergence) {
    return nlohmann::json{{"model", to_string(r.c.model)},
                          {"lattice", lattice_name(r.c.mx, r.c.my)},
                          {"reading", r.c.reading},
                          {"diagonal", to_string(r.c.diagonal)},
                          {"nodes", r.nodes},
                          {"springs", r.springs},
                          {"tip_deflection", r.tip_deflection},
                          {"tip_rotation_section", r.tip_rotation_section},
                          {"tip_rotation_phi", r.tip_rotation_phi},
                          {"error_percent", r.error_percent},
                          {"rotation_error_percent", r.rotation_error_percent},
                          {"convergence_row", convergence}};
  };
  for (const auto& r : rows) j["rows"].push_back(to_json(r, false));
  for (const auto& r : conv) j["rows"].push_back(to_json(r, true));

  // The markdown table beside the paper's Table 1.
  const auto& paper = paper_tables()["table1_cantilever"]["rows"];
  auto find = [&](ElementModel m, int mx, int my, const char* reading, DiagonalPattern d) {
    for (const auto& r : rows)
      if (r.c.model == m && r.c.mx == mx && r.c.my == my && r.c.reading == reading &&
          r.c.diagonal == d)
        return r;
    return CantileverRow{};
  };
  std::string md = "## Cantilever, small deflection (paper §6.1, Table 1)\n\n";
  md +=
      "l = 1 m, h = b = 0.01 m, E = 200 GPa, nu = 0.22, F = 10 N, plane stress, left end fixed in "
      "u, v, phi, F split equally over the right end's lattice points. Theory (Euler-Bernoulli): "
      "tip deflection " +
      fmt("%.4f", beam.theory_deflection()) + " m, tip rotation " +
      fmt("%.4f", beam.theory_rotation()) + " rad.\n\n";
  md +=
      "Deflection [m] (error %), alternating diagonals. \"points\": mx x my lattice points; "
      "\"cells\": mx x my cells.\n\n";
  md +=
      "| lattice | paper LSMA | lsma, points | lsma, cells | paper without angle spring | cst, "
      "points | cst, cells | "
      "opt, points | opt, cells |\n";
  md += "|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < 5; ++k) {
    const int mx = table1_lattices[k][0], my = table1_lattices[k][1];
    const auto& pr = paper[k];
    auto cell = [&](ElementModel m, const char* reading) {
      const auto r = find(m, mx, my, reading, DiagonalPattern::alternating);
      return fmt("%.5f", r.tip_deflection) + " (" + fmt("%.1f", r.error_percent) + ")";
    };
    md += "| " + lattice_name(mx, my) + " | " + fmt("%.3f", pr["lsma_deflection"].get<double>()) +
          " (" + fmt("%.1f", pr["lsma_error_percent"].get<double>()) + ") | " +
          cell(ElementModel::lsma, "points") + " | " + cell(ElementModel::lsma, "cells") + " | " +
          fmt("%.4f", pr["no_angle_deflection"].get<double>()) + " (" +
          fmt("%.1f", pr["no_angle_error_percent"].get<double>()) + ") | " +
          cell(ElementModel::cst, "points") + " | " + cell(ElementModel::cst, "cells") + " | " +
          cell(ElementModel::opt, "points") + " | " + cell(ElementModel::opt, "cells") + " |\n";
  }
  md +=
      "\nTip rotation [rad], LSMA, alternating diagonals: section rotation -du/dy over the free "
      "end "
      "and mean phi there (they differ at a free end).\n\n";
  md +=
      "| lattice | paper LSMA | points: section | points: mean phi | cells: section | cells: mean "
      "phi |\n";
  md += "|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < 5; ++k) {
    const int mx = table1_lattices[k][0], my = table1_lattices[k][1];
    const auto a = find(ElementModel::lsma, mx, my, "points", DiagonalPattern::alternating);
    const auto b = find(ElementModel::lsma, mx, my, "cells", DiagonalPattern::alternating);
    md += "| " + lattice_name(mx, my) + " | " +
          fmt("%.3f", paper[k]["lsma_rotation"].get<double>()) + " | " +
          fmt("%.5f", a.tip_rotation_section) + " | " + fmt("%.5f", a.tip_rotation_phi) + " | " +
          fmt("%.5f", b.tip_rotation_section) + " | " + fmt("%.5f", b.tip_rotation_phi) + " |\n";
  }
  md += "\nDeflection error % by diagonal pattern (points reading / cells reading):\n\n";
  md += "| model | diagonal |";
  for (const auto& l : table1_lattices) md += " " + lattice_name(l[0], l[1]) + " |";
  md += "\n|---|---|---|---|---|---|---|\n";
  for (ElementModel m : study_models)
    for (DiagonalPattern d :
         {DiagonalPattern::alternating, DiagonalPattern::one_way, DiagonalPattern::crossed}) {
      md.append("| ").append(to_string(m)).append(" | ").append(to_string(d)).append(" |");
      for (const auto& l : table1_lattices)
        md.append(" ")
            .append(fmt("%.1f", find(m, l[0], l[1], "points", d).error_percent))
            .append(" / ")
            .append(fmt("%.1f", find(m, l[0], l[1], "cells", d).error_percent))
            .append(" |");
      md += "\n";
    }
  md += "\nConvergence on finer lattices (cells reading, alternating diagonals):\n\n";
  md +=
      "| model | cells | springs | deflection [m] | error % | section rotation [rad] | error % |\n";
  md += "|---|---|---|---|---|---|---|\n";
  for (const auto& r : conv)
    md += "| " + to_string(r.c.model) + " | " + lattice_name(r.c.mx, r.c.my) + " | " +
          std::to_string(r.springs) + " | " + fmt("%.6f", r.tip_deflection) + " | " +
          fmt("%.2f", r.error_percent) + " | " + fmt("%.6f", r.tip_rotation_section) + " | " +
          fmt("%.2f", r.rotation_error_percent) + " |\n";
  return {"cantilever", j.dump(2) + "\n", md, {}};
}

}  // namespace lsma

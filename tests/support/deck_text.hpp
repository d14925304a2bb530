// Deck text for the generated scenes of the tests and the benchmarks: a writer of the tables
// of a plate of one material (docs/deck.md), so that every such scene is read by parse_deck
// and built by build_problem, the pipeline of `lsma run` (tests/support/scenes.hpp).
// Numbers are written with %.17g, which reads back to the same double: the plate of this
// text is the plate of the same numbers, bit for bit. Only core/ is included, so that the
// benchmarks (bench/bench_util.hpp) write their plate with it too.
#pragma once

#include <cstdio>
#include <string>

#include "lsma/core/vocabulary.hpp"

namespace lsma::test {

/// x as a TOML number that reads back to the same double (%.17g; an integral value is
/// written as an integer, which the deck accepts wherever a number is expected).
inline std::string deck_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

/// One [[material]] without a region (the default material of a rectangle).
struct PlateMaterial {
  std::string name;
  double E = 0, nu = 0, density = 0, critical_strain = 0;  // [Pa], [-], [kg/m^3], [-]
};

/// A generated rectangle [x0, x0 + lx] x [y0, y0 + ly] of nx x ny cells and one material:
/// the deck's [model], [[material]] and [mesh] (kind = "rectangle", counts as cells).
struct PlateSpec {
  ElementModel model = ElementModel::lsma;
  PlaneState plane = PlaneState::stress;
  double thickness = 1.0;  // [m]
  PlateMaterial material;
  double x0 = 0, y0 = 0, lx = 1, ly = 1;  // [m]
  int nx = 1, ny = 1;
  DiagonalPattern diagonal = DiagonalPattern::alternating;
};

/// [a, b] as a TOML array of two numbers that read back to the same doubles.
inline std::string deck_pair(double a, double b) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "[%.17g, %.17g]", a, b);
  return buf;
}

/// The plate as deck text; more tables (supports, loads, [analysis], ...) may follow it.
/// (Built by appending: GCC 12 warns falsely on "literal" + std::string temporaries.)
inline std::string plate_deck(const PlateSpec& p, const std::string& title = "plate") {
  const PlateMaterial& m = p.material;
  std::string t;
  const auto line = [&t](const char* key, const std::string& value) {
    t.append(key).append(" = ").append(value).append("\n");
  };
  const auto quoted = [](const std::string& s) {
    return std::string(1, '"').append(s).append(1, '"');
  };
  line("title", quoted(title));
  t.append("[model]\n");
  line("element", quoted(to_string(p.model)));
  line("plane", quoted(to_string(p.plane)));
  line("thickness", deck_number(p.thickness));
  t.append("[[material]]\n");
  if (!m.name.empty()) line("name", quoted(m.name));
  line("E", deck_number(m.E));
  line("nu", deck_number(m.nu));
  line("density", deck_number(m.density));
  if (m.critical_strain != 0) line("critical_strain", deck_number(m.critical_strain));
  t.append("[mesh]\n");
  line("kind", quoted("rectangle"));
  line("origin", deck_pair(p.x0, p.y0));
  line("size", deck_pair(p.lx, p.ly));
  char cells[32];
  std::snprintf(cells, sizeof cells, "[%d, %d]", p.nx, p.ny);
  line("cells", cells);
  line("diagonal", quoted(to_string(p.diagonal)));
  return t;
}

}  // namespace lsma::test

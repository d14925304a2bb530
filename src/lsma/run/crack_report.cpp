#include "lsma/run/crack_report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lsma/core/error.hpp"
#include "lsma/fracture/break_log.hpp"
#include "lsma/io/atomic_file.hpp"
#include "lsma/io/deck.hpp"
#include "lsma/io/utf8.hpp"
#include "lsma/run/problem.hpp"

namespace lsma {
namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& p, const std::string& what) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw InputError(p.string() + ": missing (" + what + ")");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The line and column of byte `offset` (0-based) of `text`, 1-based.
SourcePos position_of(const std::string& file, const std::string& text, std::size_t offset) {
  SourcePos pos{file, 1, 1};
  for (std::size_t k = 0; k < std::min(offset, text.size()); ++k)
    if (text[k] == '\n')
      ++pos.line, pos.column = 1;
    else
      ++pos.column;
  return pos;
}

int count_of(const nlohmann::json& summary, const std::string& key, const std::string& file) {
  if (!summary.contains(key) || !summary[key].is_number_integer())
    throw InputError(file + ": no integer `" + key + "` (not the summary.json of `lsma run`)");
  return summary[key].get<int>();
}

}  // namespace

double rayleigh_speed(double E, double nu, double density, bool plane_strain) {
  const double cs2 = E / (2 * density * (1 + nu));
  const double cp2 = plane_strain ? E * (1 - nu) / (density * (1 + nu) * (1 - 2 * nu))
                                  : E / (density * (1 - nu * nu));
  const double k2 = cs2 / cp2;
  // g < 0 just above the trivial root 0 (g ~ -xi^2 (...)) and g(1) = 1 > 0: one sign change.
  const auto g = [&](double xi) {
    const double x2 = xi * xi;
    return (2 - x2) * (2 - x2) - 4 * std::sqrt(1 - x2 * k2) * std::sqrt(1 - x2);
  };
  double lo = 1e-3, hi = 1.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) * std::sqrt(cs2);
}

CrackReport crack_analysis(const Problem& p, const std::vector<BreakEvent>& events,
                           TrackerOptions options, const std::string& deck_label) {
  const TriMesh& mesh = p.mesh;
  const Lattice& lat = p.lattice;
  // The Rayleigh speed: given, or of the material the first break lies in.
  std::string rayleigh_from = "option";
  if (std::isnan(options.rayleigh_speed)) {
    int region = mesh.n_tris() > 0 ? mesh.tri_region[0] : 0;
    if (!events.empty()) {
      const int a = lat.springs.i[events.front().spring], b = lat.springs.j[events.front().spring];
      for (int e = 0; e < mesh.n_tris(); ++e) {
        const auto& t = mesh.tri[e];
        const bool has_a = t[0] == a || t[1] == a || t[2] == a;
        const bool has_b = t[0] == b || t[1] == b || t[2] == b;
        if (has_a && has_b) {
          region = mesh.tri_region[e];
          break;
        }
      }
    }
    const Material& m = p.fe.region_material.at(region);
    if (!(m.E > 0 && m.density > 0))
      throw InputError(deck_label + ": material `" + m.name +
                       "` has no density: give --rayleigh-speed");
    options.rayleigh_speed = rayleigh_speed(m.E, m.nu, m.density, p.fe.plane == PlaneState::strain);
    rayleigh_from = "material " + (m.name.empty() ? mesh.region_names.at(region) : m.name);
  }

  CrackReport r;
  r.track = track_crack(mesh, lat, events, options);
  r.json = r.track.to_json();
  r.json["rayleigh_speed_from"] = rayleigh_from;
  r.json["run"] = {
      {"breaks", static_cast<int>(events.size())},
      {"notch_tip", options.notch_tip ? nlohmann::json(*options.notch_tip) : nlohmann::json()},
      {"direction_given", options.direction.has_value()}};
  return r;
}

CrackReport crack_report(const std::string& dir, TrackerOptions options) {
  const fs::path d(dir);
  if (!fs::is_directory(d))
    throw InputError(dir + ": no such folder (give the output folder of `lsma run`)");

  // The run: summary.json names the deck; the deck rebuilds the lattice.
  const fs::path summary_path = d / "summary.json";
  const std::string summary_text = read_file(summary_path, "the run's summary");
  nlohmann::json summary;
  try {
    summary = nlohmann::json::parse(summary_text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(position_of(summary_path.string(), summary_text, e.byte > 0 ? e.byte - 1 : 0),
                     "not JSON");
  }
  if (!summary.is_object() || !summary.contains("deck_file") || !summary["deck_file"].is_string())
    throw InputError(summary_path.string() +
                     ": no string `deck_file` (written by `lsma run` since the crack tracker)");
  const std::string deck_file = summary["deck_file"].get<std::string>();
  // The run's --set options, so that the lattice is the run's (absent before they existed).
  std::vector<std::string> overrides;
  if (summary.contains("overrides")) {
    if (!summary["overrides"].is_array())
      throw InputError(summary_path.string() + ": `overrides` is not an array of strings");
    for (const auto& o : summary["overrides"]) {
      if (!o.is_string())
        throw InputError(summary_path.string() + ": `overrides` is not an array of strings");
      overrides.push_back(o.get<std::string>());
    }
  }
  const Problem p = build_problem(read_deck(deck_file, overrides));
  const Lattice& lat = p.lattice;
  const int nodes = count_of(summary, "nodes", summary_path.string());
  const int springs = count_of(summary, "springs", summary_path.string());
  if (nodes != lat.n_nodes() || springs != lat.n_springs())
    throw InputError(summary_path.string() + ": the run had " + std::to_string(nodes) +
                     " nodes and " + std::to_string(springs) + " springs, its deck " + deck_file +
                     " now gives " + std::to_string(lat.n_nodes()) + " and " +
                     std::to_string(lat.n_springs()) + " (the deck or its mesh changed)");

  // The broken springs, each checked against the lattice: its midpoint is the row's x, y
  // (written with 9 significant digits).
  const fs::path breaks_path = d / "breaks.csv";
  const std::string breaks_text = read_file(breaks_path, "the broken springs of a [fracture] run");
  std::vector<std::size_t> lines;
  const std::vector<BreakEvent> events =
      read_break_log_csv(breaks_text, breaks_path.string(), &lines);
  double extent = 0;
  for (int a = 0; a < lat.n_nodes(); ++a)
    extent = std::max({extent, std::abs(lat.nodes.x0[a]), std::abs(lat.nodes.y0[a])});
  for (std::size_t k = 0; k < events.size(); ++k) {
    const BreakEvent& e = events[k];
    if (e.spring >= lat.n_springs())
      throw InputError(SourcePos{breaks_path.string(), lines[k], 0},
                       "spring: " + std::to_string(e.spring) + ", the lattice has " +
                           std::to_string(lat.n_springs()) + " springs");
    const int a = lat.springs.i[e.spring], b = lat.springs.j[e.spring];
    const double mx = 0.5 * (lat.nodes.x0[a] + lat.nodes.x0[b]),
                 my = 0.5 * (lat.nodes.y0[a] + lat.nodes.y0[b]);
    if (std::hypot(e.x - mx, e.y - my) > 1e-7 * extent)
      throw InputError(SourcePos{breaks_path.string(), lines[k], 0},
                       "x, y: not the midpoint of spring " + std::to_string(e.spring) +
                           " of the deck's lattice (the deck or its mesh changed since the run)");
  }

  CrackReport r = crack_analysis(p, events, options, deck_file);
  r.json["run"]["dir"] = valid_utf8(dir);  // a path: any bytes (io/utf8.hpp)
  r.json["run"]["deck_file"] = deck_file;
  write_file_atomically((d / "crack.json").string(), r.json.dump(1) + "\n");
  return r;
}

}  // namespace lsma

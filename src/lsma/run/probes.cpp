#include "lsma/run/probes.hpp"

#include <algorithm>
#include <limits>

#include "lsma/core/error.hpp"

namespace lsma {

double evaluate_probe(const ProbeSpec& probe, const std::vector<int>& nodes, const TriMesh& mesh,
                      const double* u, const double* v, const double* phi) {
  if (probe.quantity == ProbeSpec::Quantity::section_rotation) {
    // theta = -slope of u(y): fit u = c - theta y through the set's points.
    double ym = 0, um = 0;
    for (int a : nodes) {
      ym += mesh.y[a];
      um += u[a];
    }
    ym /= nodes.size();
    um /= nodes.size();
    double syy = 0, syu = 0;
    for (int a : nodes) {
      syy += (mesh.y[a] - ym) * (mesh.y[a] - ym);
      syu += (mesh.y[a] - ym) * (u[a] - um);
    }
    if (syy <= 0)
      throw InputError(probe.set.pos, "probe '" + probe.name + "': section_rotation needs points at "
                                      "two different y in set \"" + probe.set.name + "\"");
    return -syu / syy;
  }
  const double* f = probe.quantity == ProbeSpec::Quantity::u   ? u
                    : probe.quantity == ProbeSpec::Quantity::v ? v
                                                               : phi;
  double acc = probe.stat == ProbeSpec::Stat::mean  ? 0.0
               : probe.stat == ProbeSpec::Stat::min ? std::numeric_limits<double>::infinity()
                                                    : -std::numeric_limits<double>::infinity();
  for (int a : nodes) {
    if (probe.stat == ProbeSpec::Stat::mean) acc += f[a];
    if (probe.stat == ProbeSpec::Stat::min) acc = std::min(acc, f[a]);
    if (probe.stat == ProbeSpec::Stat::max) acc = std::max(acc, f[a]);
  }
  return probe.stat == ProbeSpec::Stat::mean ? acc / nodes.size() : acc;
}

std::vector<ProbeValue> evaluate_probes(const Problem& p) {
  std::vector<ProbeValue> out;
  const auto& nd = p.lattice.nodes;
  for (const auto& probe : p.deck.probes)
    out.push_back({probe.name, evaluate_probe(probe, p.sets.at(probe.set.name), p.mesh, nd.u.data(),
                                              nd.v.data(), nd.phi.data())});
  return out;
}

}  // namespace lsma

// Named probes of a run: a statistic of u, v or phi over a node set, or the rotation of a
// cross-section from its displacements.
#pragma once

#include <string>
#include <vector>

#include "lsma/run/problem.hpp"

namespace lsma {

struct ProbeValue {
  std::string name;
  double value;
};

/// Mean/min/max of u, v or phi over the set; section_rotation is the least-squares
/// rotation of the set's points from displacements alone, theta = -du/dy (the set should
/// be a cross-section x = const). u, v, phi: node arrays.
double evaluate_probe(const ProbeSpec& probe, const std::vector<int>& nodes, const TriMesh& mesh,
                      const double* u, const double* v, const double* phi);

/// The rotation [rad, in (-pi, pi]] of the best rigid fit of the set's current points to
/// their reference points (2D Procrustes); -du/dy of the fit above in the small limit.
double finite_section_rotation(const std::vector<int>& nodes, const TriMesh& mesh, const double* u,
                               const double* v);

/// Every probe of the deck, at the lattice's current state. In a nonlinear analysis
/// section_rotation is the finite rotation (finite_section_rotation).
std::vector<ProbeValue> evaluate_probes(const Problem& p);

}  // namespace lsma

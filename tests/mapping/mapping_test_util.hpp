// Meshes and FE descriptions shared by the mapping and statics tests.
#pragma once

#include <random>

#include "lsma/fem/fe_assembly.hpp"
#include "lsma/mesh/structured_mesh.hpp"

namespace lsma::test {

inline FeModel fe_model(ElementModel m, PlaneState p = PlaneState::stress) {
  FeModel fe;
  fe.model = m;
  fe.plane = p;
  fe.thickness = 0.02;
  fe.region_material = {Material{"concrete", 36e9, 0.18, 2400},
                        Material{"steel", 210e9, 0.3, 7800}};
  return fe;
}

// A structured rectangle whose interior points are moved at random (a general,
// non-uniform triangulation) and whose right half is a second material.
inline TriMesh distorted_two_material_mesh(unsigned seed) {
  RectangleSpec s;
  s.lx = 2.0;
  s.ly = 1.0;
  s.nx = 8;
  s.ny = 5;
  s.diagonal = DiagonalPattern::alternating;
  TriMesh m = rectangle_mesh(s);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  for (int a = 0; a < m.n_nodes(); ++a) {
    if (m.x[a] <= 0 || m.x[a] >= 2.0 || m.y[a] <= 0 || m.y[a] >= 1.0) continue;
    m.x[a] += jitter(rng) * 0.25;
    m.y[a] += jitter(rng) * 0.2;
  }
  m.region_names = {"concrete", "steel"};
  for (int e = 0; e < m.n_tris(); ++e) {
    const auto& t = m.tri[e];
    m.tri_region[e] = (m.x[t[0]] + m.x[t[1]] + m.x[t[2]]) / 3.0 > 1.0 ? 1 : 0;
  }
  return m;
}

}  // namespace lsma::test

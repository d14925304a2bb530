// Small lattices for the dynamics tests.
#pragma once

#include "lsma/dynamics/explicit_dynamics.hpp"
#include "lsma/mapping/spring_mapping.hpp"
#include "lsma/mesh/structured_mesh.hpp"

namespace lsma::test {

struct SmallLattice {
  TriMesh mesh;
  Lattice lattice;
};

/// The FE model of the steel plates below: plane stress, thickness 0.01 m, one material.
inline FeModel steel_fe(ElementModel model) {
  FeModel fe;
  fe.model = model;
  fe.plane = PlaneState::stress;
  fe.thickness = 0.01;
  fe.region_material = {Material{"steel", 210e9, 0.3, 7800}};
  return fe;
}

/// A steel plate lx x ly with nx x ny cells, lsma or cst, plane stress, thickness 0.01 m.
inline SmallLattice steel_plate(ElementModel model, double lx, double ly, int nx, int ny,
                                DiagonalPattern d = DiagonalPattern::alternating) {
  RectangleSpec s;
  s.lx = lx;
  s.ly = ly;
  s.nx = nx;
  s.ny = ny;
  s.diagonal = d;
  SmallLattice out;
  out.mesh = rectangle_mesh(s);
  out.lattice = map_fe_to_springs(out.mesh, steel_fe(model)).lattice;
  return out;
}

/// Clamps (u, v, phi = 0) on a node set, as prescribed motions.
inline std::vector<PrescribedMotion> clamp(const std::vector<int>& nodes) {
  std::vector<PrescribedMotion> m;
  for (int dof = 0; dof < 3; ++dof)
    m.push_back({PrescribedMotion::Kind::displacement, nodes, dof, 0.0, {}});
  return m;
}

}  // namespace lsma::test

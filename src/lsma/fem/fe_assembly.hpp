// Global finite-element stiffness of a mesh, assembled the textbook way (element by element
// into a sparse matrix). This is the reference the lattice is checked against: the spring
// network must reproduce K*delta (docs/model.md §4).
#pragma once

#include <Eigen/Sparse>
#include <vector>

#include "lsma/fem/element_model.hpp"
#include "lsma/fem/material.hpp"
#include "lsma/mesh/tri_mesh.hpp"

namespace lsma {

/// The FE description of a mesh: element model, plane state, thickness [m] and one material
/// per mesh region (region_material[r] for region r).
struct FeModel {
  ElementModel model = ElementModel::lsma;
  PlaneState plane = PlaneState::stress;
  double thickness = 1.0;
  std::vector<Material> region_material;
};

/// Corners of triangle e, counter-clockwise.
Corners triangle_corners(const TriMesh& mesh, int e);

/// Stiffness of triangle e in the lattice's uniform layout of 3 DOFs per corner (u, v, phi;
/// zero phi rows and columns for cst): the one place where the mapping evaluates the
/// constitutive law (mapping/spring_mapping.cpp and mapping/element_blocks.cpp; the textbook
/// assembly below forms its own, as the independent reference).
Matrix9d triangle_stiffness_3dof(const TriMesh& mesh, const FeModel& fe, int e);

/// K of size dofs_per_node(model) * n_nodes, node-major DOF order.
Eigen::SparseMatrix<double> assemble_fe_stiffness(const TriMesh& mesh, const FeModel& fe);

}  // namespace lsma

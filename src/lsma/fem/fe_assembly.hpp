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

/// K of size dofs_per_node(model) * n_nodes, node-major DOF order.
Eigen::SparseMatrix<double> assemble_fe_stiffness(const TriMesh& mesh, const FeModel& fe);

}  // namespace lsma

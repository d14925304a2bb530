// `lsma audit`: does the spring network reproduce the FE model? For a random delta,
// compares the lattice's internal forces with K*delta of the independently assembled FE
// stiffness (docs/model.md §4), and summarises the spring stiffnesses in their own frames.
#pragma once

#include <string>

#include "lsma/fem/fe_assembly.hpp"
#include "lsma/lattice/lattice.hpp"
#include "lsma/mapping/spring_mapping.hpp"
#include "lsma/mesh/tri_mesh.hpp"

namespace lsma {

struct MappingAudit {
  int nodes = 0, springs = 0, triangles = 0;
  double force_residual = 0;         // |f_lattice + K delta| / |K delta|
  double stiffness_residual = 0;     // |K_lattice - K|_F / |K|_F, K_lattice from the springs
  double max_block_row_sum = 0;      // from the mapping (Eq. 19; not round-off for opt)
  double max_diagonal_identity = 0;  // from the mapping (any model; see MappingResult)
  double k_n_min = 0, k_n_max = 0, k_s_min = 0, k_s_max = 0, k_r_min = 0, k_r_max = 0;
};

/// Force residual |f_lattice + K delta| / |K delta| for a random delta (uniform in [-1, 1]
/// per active DOF, seeded).
double lattice_force_residual(const TriMesh& mesh, const FeModel& fe, const Lattice& lat,
                              unsigned seed);

/// |K_lattice - K|_F / |K|_F: the lattice stiffness read off the springs
/// (forces/stiffness_entries.hpp, the static solve's and the time step's K) against the
/// textbook FE assembly, in the model's active DOFs.
double lattice_stiffness_residual(const TriMesh& mesh, const FeModel& fe, const Lattice& lat);

/// max_diagonal_identity comes from mapping the mesh again (the audit checks the mapping).
MappingAudit audit_mapping(const TriMesh& mesh, const FeModel& fe, const Lattice& lat,
                           double max_block_row_sum, unsigned seed = 1);

/// Human-readable report of an audit, one item per line.
std::string to_text(const MappingAudit& a, ElementModel model);

}  // namespace lsma

// The paper's second verification case (§6.2, docs/model.md §9): a slender cantilever under a
// uniform follower load q = q0 EI / l^3, q0 = 1 ... 40, against the elastica solved by
// the project (verify/elastica.hpp). Quasi-static load stepping, Newton per level.
#pragma once

#include <string>
#include <vector>

#include "lsma/verify/cantilever_study.hpp"

namespace lsma {

struct FollowerCase {
  int nx = 800, ny = 8;  // cells along and across the beam
  DiagonalPattern diagonal = DiagonalPattern::alternating;
  std::vector<double> q0_levels;            // default: 1, 2, ..., 40
  ElementModel model = ElementModel::lsma;  // lsma or opt (the study runs both)
};

struct FollowerRow {
  double q0 = 0;
  double ux_over_l = 0, uy_over_l = 0;  // lattice: mean over the free end
  double tip_rotation = 0;  // the end section's rotation from its corner positions [rad]
  double tip_phi = 0;       // mean nodal phi at the free end [rad]
  double ref_ux_over_l = 0, ref_uy_over_l = 0, ref_tip_rotation = 0;
  double error_percent_of_l = 0;  // max(|ux - ref|, |uy - ref|) / l * 100
  int newton_iterations = 0;
  double newton_residual = 0;
  std::vector<double> axis_x, axis_y;  // deformed mid-line / l (lattice)
};

struct FollowerResult {
  std::vector<FollowerRow> rows;
  int nodes = 0, springs = 0;
  double seconds = 0;
};

FollowerResult run_follower(const FollowerCase& c);

StudyReport follower_study();
std::string follower_after_write(const std::string& dir);

}  // namespace lsma

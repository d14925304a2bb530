// The paper's second verification case (§6.2, docs/model.md §9): a slender cantilever under a
// uniform follower load q = q0 EI / l^3, q0 = 1 ... 40, against the elastica solved by
// the project (verify/elastica.hpp). The committed deck examples/follower_cantilever through
// `lsma run`'s pipeline: quasi-static load stepping, Newton per level.
#pragma once

#include <string>
#include <vector>

#include "lsma/io/deck.hpp"
#include "lsma/verify/cantilever_study.hpp"

namespace lsma {

struct FollowerCase {
  int nx = 800, ny = 8;  // cells along and across the beam
  DiagonalPattern diagonal = DiagonalPattern::alternating;
  int load_steps = 40;  // the deck's equal load steps: q0 = q0_max k / load_steps, k = 1...
  double q0_max = 40.0;
  ElementModel model = ElementModel::lsma;  // lsma or opt (the study runs both)
};

struct FollowerRow {
  double q0 = 0;
  double ux_over_l = 0, uy_over_l = 0;  // lattice: mean over the free end
  double tip_rotation = 0;  // the end section's finite rotation (rigid fit of its points) [rad]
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

/// The deck of one case: <data>/examples/follower_cantilever/follower_cantilever.toml
/// (data_dir()) with the case's model, cells, diagonal pattern, load steps and
/// q = q0_max EI / l^3.
Deck follower_deck(const FollowerCase& c);

/// The case's deck through build_problem and run_static (Newton over the deck's load
/// levels); each level's row from the run's probes (tip_u, tip_v, tip_rotation, tip_phi)
/// and its lattice (the mid-line).
FollowerResult run_follower(const FollowerCase& c);

StudyReport follower_study();
std::string follower_after_write(const std::string& dir);

}  // namespace lsma

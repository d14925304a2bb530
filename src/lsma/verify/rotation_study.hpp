// The paper's Fig. 1 contrast, measured (docs/model.md §8): spurious spring forces under a rigid
// rotation of the whole lattice, against the angle, for the Born model, the linear LSMA
// springs on global displacement differences, and the objective node-frame forces, intact
// and with 10 % of the springs broken.
#pragma once

#include "lsma/verify/cantilever_study.hpp"

namespace lsma {

StudyReport rotation_study();
std::string rotation_after_write(const std::string& dir);

}  // namespace lsma

// lsma.studies() and lsma.verify(name): the verification studies of `lsma verify`
// (verify/studies.hpp), their rows returned as lists of dicts (verify/studies.hpp study_rows:
// the keys of DIR/<name>.json), with the files of `lsma verify NAME --out DIR` when out is
// given. The GIL is released while a study runs.
#pragma once

#include <pybind11/pybind11.h>

namespace lsma::python {

void bind_verify(pybind11::module_& m);

}  // namespace lsma::python

// lsma.crack(dir_or_sim): the causal crack-tip tracker of `lsma crack` (run/crack_report.hpp)
// on the output folder of a fracture run (writing DIR/crack.json, as the CLI does) or on an
// lsma.Simulation after its run (its mesh, lattice and break log in memory, no files). Both
// return crack.json's content as a dict; the options are those of `lsma crack`, with its
// checks and messages (keyword names for the option names).
#pragma once

#include <pybind11/pybind11.h>

namespace lsma::python {

void bind_crack(pybind11::module_& m);

}  // namespace lsma::python

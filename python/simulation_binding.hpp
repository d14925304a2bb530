// lsma.Simulation: a deck's problem (run/problem.hpp) and one run of it. run() is `lsma run`:
// the dynamic loop (run/dynamic_run.hpp) or the static analysis (run/static_run.hpp), with
// the files of DIR when out is given, returning the summary as a dict. The state is read as
// numpy arrays that are views of the lattice's vectors (no copies), kept alive by the
// Simulation. The GIL is released while it runs; SIGINT and SIGTERM are lsma's during a
// dynamic run (run/interrupt.hpp: it ends after its step, with a checkpoint when it writes
// files) and Python's again afterwards, when an interrupted run raises KeyboardInterrupt.
#pragma once

#include <pybind11/pybind11.h>

namespace lsma::python {

void bind_simulation(pybind11::module_& m);

}  // namespace lsma::python

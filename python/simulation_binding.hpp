// lsma.Simulation: a deck's problem (run/problem.hpp) and one run of it. run() is `lsma run`:
// the dynamic loop (run/dynamic_run.hpp) or the static analysis (run/static_run.hpp), with
// the files of DIR when out is given, returning the summary as a dict. step(n) advances a
// dynamic run (a DynamicRun) by n steps, calling back at the rows of the time series; the
// pieces make the files and results of one run. The state is read as numpy arrays that are
// views of the lattice's vectors (no copies), kept alive by the Simulation. The GIL is
// released while it steps; SIGINT and SIGTERM are lsma's while it steps (run/interrupt.hpp:
// the run ends after its step, with a checkpoint when it writes files) and Python's again
// afterwards, when an interrupted run raises KeyboardInterrupt.
#pragma once

#include <pybind11/pybind11.h>

#include <optional>
#include <vector>

#include "lsma/fracture/break_event.hpp"
#include "lsma/run/problem.hpp"

namespace lsma::python {

void bind_simulation(pybind11::module_& m);

/// What the module's functions that read a run (lsma.crack) see of an lsma.Simulation: its
/// problem (mesh, lattice, deck) and its break log so far. nullopt when obj is not one.
struct SimulationState {
  const Problem* problem = nullptr;
  std::vector<BreakEvent> breaks;
};
std::optional<SimulationState> simulation_state(const pybind11::handle& obj);

}  // namespace lsma::python

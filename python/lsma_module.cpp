// The Python module `lsma` (docs/python.md): decks (deck_binding.hpp), runs
// (simulation_binding.hpp), the studies (verify_binding.hpp) and the crack tracker
// (crack_binding.hpp). lsma's errors are Python exceptions of the same names:
// InputError (a ValueError: the deck, mesh or option is wrong, the message as `lsma run`
// prints it), SolveError and RunFailure (RuntimeErrors); an InternalError stays a bug report.
#include <omp.h>
#include <pybind11/pybind11.h>

#include <string>

#include "crack_binding.hpp"
#include "deck_binding.hpp"
#include "lsma/core/error.hpp"
#include "lsma/run/thread_tuner.hpp"
#include "simulation_binding.hpp"
#include "verify_binding.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_lsma, m) {
  m.doc() = "lsma: the lattice-spring model of Wang et al. (2020) from Python (docs/python.md)";
  // `lsma run --threads N`: the OpenMP threads of the runs that follow.
  m.def(
      "set_threads",
      [](int n, bool tune) {
        if (n < 1 || n > omp_get_thread_limit())
          throw lsma::InputError("lsma.set_threads: " + std::to_string(n) +
                                 " is not an integer >= 1 and <= the OpenMP thread limit " +
                                 std::to_string(omp_get_thread_limit()));
        omp_set_num_threads(n);
        lsma::set_thread_tuning(tune);
      },
      py::arg("n"), py::arg("tune") = true,
      "The OpenMP threads of the runs that follow (as `lsma run --threads N`); tune=False: "
      "always all of them (`--fixed-threads`), else a dynamic run uses one thread while one "
      "steps faster (run/thread_tuner.hpp; the same results either way).");
  m.def(
      "threads", [] { return omp_get_max_threads(); },
      "The OpenMP threads a run uses (OMP_NUM_THREADS, or set_threads, or one per core).");
  m.attr("__version__") = LSMA_VERSION;
  py::register_exception<lsma::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<lsma::SolveError>(m, "SolveError", PyExc_RuntimeError);
  py::register_exception<lsma::RunFailure>(m, "RunFailure", PyExc_RuntimeError);
  lsma::python::bind_deck(m);
  lsma::python::bind_simulation(m);
  lsma::python::bind_verify(m);
  lsma::python::bind_crack(m);
}

#include "lsma/statics/load_stepping.hpp"

#include <cstdio>
#include <string>

#include "lsma/core/error.hpp"

namespace lsma {

LoadStepResult step_load_factor(Lattice& lat, const std::vector<PrescribedDof>& prescribed,
                                const LoadsAtFactor& loads_at, double from, double to,
                                const NewtonOptions& options, double min_step) {
  LoadStepResult out;
  double target = to;
  Lattice saved = lat;  // the last equilibrium reached
  std::vector<PrescribedDof> at = prescribed;
  NewtonResult first_failure;  // the first attempt at `to`, for the message
  bool failed_once = false;
  while (true) {
    for (std::size_t r = 0; r < at.size(); ++r) at[r].value = target * prescribed[r].value;
    out.last = solve_nonlinear_static(lat, at, loads_at(target), options);
    out.iterations += out.last.iterations;
    if (out.last.converged && target == to) return out;
    if (out.last.converged) {  // an intermediate factor: on to the target from here
      from = target;
      saved = lat;
      target = to;
      continue;
    }
    if (!failed_once) first_failure = out.last, failed_once = true;
    lat = saved;  // back off
    target = 0.5 * (from + target);
    ++out.cuts;
    if (target - from < min_step) {
      char buf[300];
      std::snprintf(
          buf, sizeof buf,
          "Newton failed to go beyond load factor %.6g on the way to %.6g (the first attempt ended "
          "at "
          "relative residual %.3g after %d iterations; %d halvings of the step did not help)",
          from, to, first_failure.relative_residual, first_failure.iterations, out.cuts);
      throw SolveError(buf);
    }
  }
}

}  // namespace lsma

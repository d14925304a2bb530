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
    lat = saved;  // back off
    target = 0.5 * (from + target);
    ++out.cuts;
    if (target - from < min_step) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "Newton failed to go beyond load factor %.6g on the way to %.6g (relative residual %.3g "
                    "after %d iterations)",
                    from, to, out.last.relative_residual, out.last.iterations);
      throw SolveError(buf);
    }
  }
}

}  // namespace lsma

// A dynamic analysis of a problem (analysis type "dynamic"): Beeman time stepping to
// end_time with the deck's loads, supports and motions, and its outputs:
//   DIR/timeseries.csv   energies, balance and probes every csv_interval steps
//   DIR/frames/*.vtu     lattice states every vtu_interval steps, indexed by DIR/lattice.pvd
//                        (vtu_interval = 0: only the final state, as DIR/lattice.vtu)
//   DIR/summary.json     counts, resolved deck, time step and its limit, final energies,
//                        probes, timings
// Every file is written to a temporary name and renamed, so none ever looks whole when it
// is not. The directory is created only after the run could be set up.
#pragma once

#include <functional>
#include <string>

#include "lsma/dynamics/explicit_dynamics.hpp"
#include "lsma/run/probes.hpp"
#include "lsma/run/problem.hpp"

namespace lsma {

struct ProgressInfo {
  long step = 0, total_steps = 0;
  double steps_per_second = 0, seconds_left = 0;
};
/// Called about twice a second of wall time, and once at the end.
using ProgressFn = std::function<void(const ProgressInfo&)>;

struct DynamicRunResult {
  long steps = 0;
  double dt = 0, dt_limit = 0;
  EnergyLedger energy;
  std::vector<ProbeValue> probes;
  long frames = 0;
  double seconds = 0;
};

DynamicRunResult run_dynamic(Problem& problem, const std::string& out_dir,
                             const ProgressFn& progress);

}  // namespace lsma

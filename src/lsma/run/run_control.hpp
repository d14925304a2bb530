// Run control of a program that steps the lattice with OpenMP threads: how its idle threads
// wait, and how many there are (`lsma run --threads N`, docs/deck.md "Running: threads, overrides,
// progress").
//
// Why a wait policy: at a barrier libgomp lets a thread spin GOMP_SPINCOUNT = 300 000 times
// before it sleeps. A dynamic step has a few barriers; when another process keeps the cores
// busy, the partner a thread waits for is often descheduled, and the spinning thread burns
// the time slice the partner needs: two threads on a busy 2-core machine ran a dynamic run more
// than 30 times slower than one. OMP_WAIT_POLICY=passive (spin count 0: sleep on a futex at
// once) removes that, at the price of a futex wake per barrier on an idle machine.
//
// Why a re-execution: libgomp reads OMP_WAIT_POLICY and GOMP_SPINCOUNT once, in the constructor
// that runs when the library is loaded, before main(); a setenv() from main() changes nothing
// (OMP_DISPLAY_ENV=verbose shows GOMP_SPINCOUNT = '300000' either way). So the program sets the
// variable and executes itself again, once, before it has started a thread.
#pragma once

#include <string>

namespace lsma {

/// When the user has set neither OMP_WAIT_POLICY nor GOMP_SPINCOUNT: sets
/// OMP_WAIT_POLICY=passive (and LSMA_WAIT_POLICY=passive, the mark that lsma chose it) and
/// replaces the process by the same executable with the same arguments (execv of
/// /proc/self/exe), whose OpenMP runtime then starts passive. Returns without doing anything
/// when the user chose (or this is the re-executed process), and returns after undoing the
/// variables when the execution fails (libgomp's default stands). Call first in main().
void passive_wait_by_default(char** argv);

/// The wait policy the OpenMP runtime of this process started with, for the record:
/// "passive (lsma's default)", "OMP_WAIT_POLICY=active" or "GOMP_SPINCOUNT=1000" (the user's,
/// as set), or "runtime default" (the re-execution failed or was not asked for).
std::string wait_policy();

/// The value of --threads: an integer N >= 1, or an InputError naming the option
/// ("--threads: `0` is not an integer >= 1").
int parse_threads(const std::string& text);

}  // namespace lsma

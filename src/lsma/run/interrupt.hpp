// SIGINT and SIGTERM during a dynamic run: the handler only notes the signal; the run loop
// (run/dynamic_run.cpp) reads the note after every step and ends the run there, with a
// checkpoint and status "interrupted". A second signal 2 s or more after the first ends the
// program at once (the signal's default action), for a run that does not react; one sooner
// is the same request delivered twice (timeout(1) signals the command and its process group).
#pragma once

namespace lsma {

/// Installs the handlers (sigaction with SA_RESTART, so that no write is cut short).
void install_interrupt_handlers();
/// The signal received since the handlers were installed (0: none).
int interrupt_signal();
/// As if `signal` had been received (tests, and studies that stop a run from an observer);
/// 0 clears the note.
void request_interrupt(int signal);

}  // namespace lsma

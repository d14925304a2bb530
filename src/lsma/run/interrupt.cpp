#include "lsma/run/interrupt.hpp"

#include <csignal>
#include <ctime>

namespace lsma {

namespace {

volatile std::sig_atomic_t received = 0;
volatile std::sig_atomic_t first_second = 0;  // CLOCK_MONOTONIC seconds of the first signal

long now_seconds() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);  // async-signal-safe (POSIX)
  return static_cast<long>(t.tv_sec);
}

extern "C" void note_signal(int signal) {
  if (received == 0) {
    received = signal;
    first_second = static_cast<std::sig_atomic_t>(now_seconds());
    return;
  }
  // The same request delivered twice (timeout(1) signals the command and then its process
  // group; a batch system may signal every process of the job): within 2 s it is ignored.
  // A later one is the user's "now": the default action ends the process.
  if (now_seconds() - first_second < 2) return;
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  sigaction(signal, &dfl, nullptr);
  raise(signal);
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = note_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int interrupt_signal() { return received; }

void request_interrupt(int signal) { received = signal; }

}  // namespace lsma

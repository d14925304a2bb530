// The thread count of a dynamic run, chosen as it goes: its N threads (the OpenMP count it
// started with: --threads, OMP_NUM_THREADS or one per core) or one, whichever steps faster now.
//
// Why: a step's parallel loops meet at barriers, and a thread that waits at one sleeps on a
// futex (the passive wait, run/run_control.hpp) and costs a wake. On a small lattice the wakes
// cost as much as the work shared (1e4 points: 2 threads 1.8 times slower than one on this
// 2-core host), and beside a busy process the partner a barrier waits for is often
// descheduled (2.2 times slower); on a large lattice two threads are faster, also beside a
// busy process (docs/performance.md, "Threads beside a busy process"). Which way a run goes
// depends on its size and on the machine's load at the time, so it is measured, not guessed.
// Every result is the same bits for any thread count (docs/architecture.md), so switching
// counts between steps changes no number of the run, only its speed.
//
// How: windows of W consecutive steps, each step timed by wall clock (the step alone: not the
// output a run writes between steps, nor a caller's work between DynamicRun::advance calls).
// W follows the cost of a step: doubled while a window lasts less than 10 ms, halved while it
// lasts more than 100 ms. A trial times two windows with N threads and two with one,
// alternately (begun again when W changes at its first window); the faster count (the smaller
// of each count's best window; N on a tie) then runs for a hold of 30 windows, doubled each
// time the next trial confirms it (up to 480 windows: 5 to 50 s), back to 30 when it changes.
// The loser's two trial windows are the price: at most 2 / 32 of the run at the slower count,
// 2 / 482 once a choice has held.
#pragma once

#include <functional>

namespace lsma {

/// Off (every step on the run's N threads, nothing measured) when thread tuning is off
/// (set_thread_tuning, `lsma run --fixed-threads`) or N is 1.
class ThreadTuner {
 public:
  using Clock = std::function<double()>;  // wall-clock seconds
  /// max_threads: N. The clock is steady_clock unless given (tests give their own).
  explicit ThreadTuner(int max_threads, Clock clock = {});
  /// Gives the OpenMP count back to N.
  ~ThreadTuner();
  ThreadTuner(const ThreadTuner&) = delete;
  ThreadTuner& operator=(const ThreadTuner&) = delete;

  /// Before a step: sets the OpenMP count for it (omp_set_num_threads when it changes).
  void before_step();
  /// After the step.
  void after_step();
  /// Between the steps of a caller that does other work (the end of DynamicRun::advance):
  /// the OpenMP count back to N until the next step.
  void pause();

  bool active() const { return active_; }
  int max_threads() const { return max_; }
  int threads() const { return current_; }  // the count of the next (or current) step
  /// Wall-clock seconds of the timed steps with one and with N threads.
  double seconds_one() const { return seconds_[0]; }
  double seconds_max() const { return seconds_[1]; }

 private:
  void set(int threads);
  void start_trial();

  Clock clock_;
  int max_ = 1;
  bool active_ = false;
  int current_ = 1;              // the count the tuner wants
  int applied_ = 1;              // the count OpenMP has (omp_set_num_threads)
  long window_ = 4;              // W: steps per window
  long in_window_ = 0;           // steps of the current window done
  double step_start_ = 0;        // the clock at the start of the step
  double window_seconds_ = 0;    // the time of the window's steps so far
  int trial_window_ = -1;        // 0..3 during a trial (N, 1, N, 1), -1 while holding
  double best_[2] = {0, 0};      // per count (0: one, 1: N), the best per-step time of the trial
  long hold_ = 30, held_ = 0;    // windows of the hold, and done
  int current_hold_choice_ = 0;  // the count the last trial chose (0: none yet)
  double seconds_[2] = {0, 0};
};

/// Process-wide: the clock of the tuners that DynamicRun makes (empty: steady_clock). For
/// tests that script which count looks faster.
void set_tuner_clock(ThreadTuner::Clock clock);
ThreadTuner::Clock tuner_clock();

/// Process-wide: whether dynamic runs tune their thread count (on by default).
void set_thread_tuning(bool on);
bool thread_tuning();

}  // namespace lsma

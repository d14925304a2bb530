#include "lsma/run/thread_tuner.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>

namespace lsma {

namespace {

std::atomic<bool> tuning{true};

constexpr double min_window_seconds = 0.01, max_window_seconds = 0.1;
constexpr long max_window_steps = 1L << 20;
constexpr long first_hold = 30, longest_hold = 480;

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

ThreadTuner::Clock& clock_for_runs() {
  static ThreadTuner::Clock clock;
  return clock;
}

}  // namespace

void set_tuner_clock(ThreadTuner::Clock clock) { clock_for_runs() = std::move(clock); }
ThreadTuner::Clock tuner_clock() { return clock_for_runs(); }

void set_thread_tuning(bool on) { tuning = on; }
bool thread_tuning() { return tuning; }

ThreadTuner::ThreadTuner(int max_threads, Clock clock)
    : clock_(clock ? std::move(clock) : Clock(steady_seconds)),
      max_(std::max(1, max_threads)),
      active_(tuning && max_ > 1),
      current_(max_),
      applied_(omp_get_max_threads()) {
  if (active_) start_trial();
}

ThreadTuner::~ThreadTuner() { pause(); }

void ThreadTuner::pause() {
  if (applied_ != max_) omp_set_num_threads(max_);
  applied_ = max_;
}

void ThreadTuner::set(int threads) { current_ = threads; }

void ThreadTuner::start_trial() {
  trial_window_ = 0;
  best_[0] = best_[1] = 0;
  set(max_);
}

void ThreadTuner::before_step() {
  if (!active_) return;
  if (applied_ != current_) omp_set_num_threads(current_);
  applied_ = current_;
  step_start_ = clock_();
}

void ThreadTuner::after_step() {
  if (!active_) return;
  window_seconds_ += clock_() - step_start_;
  if (++in_window_ < window_) return;
  const double seconds = window_seconds_;
  window_seconds_ = 0;
  in_window_ = 0;
  seconds_[current_ == max_ ? 1 : 0] += seconds;
  // The window's length follows the step's cost (the lattice cracks, the load changes): at
  // least 10 ms to be timed, at most 100 ms so that a trial stays short. Resized while holding
  // and at a trial's first window only, so that a trial's counts are timed over equal windows.
  const bool may_resize = trial_window_ <= 0;
  bool resized = false;
  if (may_resize && seconds < min_window_seconds && window_ < max_window_steps) {
    window_ *= 2;
    resized = true;
  } else if (may_resize && seconds > max_window_seconds && window_ > 1) {
    window_ /= 2;
    resized = true;
  }
  if (trial_window_ < 0) {  // holding
    if (++held_ >= hold_) {
      held_ = 0;
      start_trial();
    }
    return;
  }
  if (resized) {  // the trial again, with the new windows
    start_trial();
    return;
  }
  const int k = current_ == max_ ? 1 : 0;
  const double per_step = seconds / static_cast<double>(window_);
  if (best_[k] == 0 || per_step < best_[k]) best_[k] = per_step;
  if (++trial_window_ < 4) {
    set(trial_window_ % 2 == 0 ? max_ : 1);
    return;
  }
  // The trial's verdict: N unless one thread was faster.
  const int chosen = best_[0] < best_[1] ? 1 : max_;
  const bool kept = chosen == current_hold_choice_;
  hold_ = kept ? std::min(2 * hold_, longest_hold) : first_hold;
  current_hold_choice_ = chosen;
  trial_window_ = -1;
  held_ = 0;
  set(chosen);
}

}  // namespace lsma

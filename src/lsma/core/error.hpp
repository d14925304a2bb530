// Errors of lsma. Three kinds, as in MFEM's verify/assert split:
//  - InputError: the user's deck, mesh or option is wrong. Its message already starts with
//    "file:line:col:" (or "file:" when no position is known) and names the key. The CLI
//    prints it once and exits 2. Library code never prints or exits.
//  - SolveError: the input is well formed but the problem cannot be solved as posed
//    (e.g. a singular stiffness). The message names the likely cause. Exit 3.
//  - RunFailure: a run that started went wrong on its way (a dynamic run whose values turned
//    non-finite or ran away, run/run_guard.hpp). The message names the step, the time, the
//    point and the quantity. Exit 3, as an unsolvable problem: the input was well formed.
//  - InternalError: a bug in lsma. An invariant that no deck, mesh or option can break
//    (arrays of different lengths, a call in the wrong order, a case the function does not
//    handle) was broken. Thrown by the two check macros below; the CLI reports it as
//    "lsma: internal error: ..." and exits 4.
//
//    LSMA_REQUIRE(cond, msg)  always on, also in Release: for cheap checks at the entry of a
//                             function, once per call, never per spring in a step.
//    LSMA_ASSERT(cond)        Debug only (compiled out when NDEBUG is defined, like assert):
//                             for checks on hot paths. The condition is not evaluated in
//                             Release, so it must have no side effects.
// Both throw InternalError with "file:line: check `cond` failed" (and msg).
#pragma once

#include <cstddef>
#include <exception>
#include <stdexcept>
#include <string>

namespace lsma {

/// Where in an input file something was found. line/column are 1-based; 0 = unknown.
struct SourcePos {
  std::string file;
  std::size_t line = 0;
  std::size_t column = 0;

  /// "file:line:col" (parts that are unknown are left out).
  std::string str() const;
};

class InputError : public std::runtime_error {
 public:
  /// message = "<pos>: <what>"; `what` should name the key or item at fault.
  InputError(const SourcePos& pos, const std::string& what);
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

class SolveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run that failed on its way (run/run_guard.hpp): not an InputError (the deck was read and
/// accepted) and not a SolveError, so that the run loop can tell it apart and record the
/// failure (its status, the last good state) before it reaches the program.
class RunFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A broken invariant of the code, not of the input. Not derived from InputError or
/// SolveError, so that no handler of those (which may add a deck position) catches it.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// What the program does with an error that reached it: the exit code and the one line it
/// prints on stderr. 2: InputError (the message as is), 3: SolveError ("error: ...") and
/// RunFailure ("error: run failed: ..."), 4: InternalError or any other exception ("lsma: internal
/// error: ..."). apps/lsma_main.cpp is its only user; it is here so that the mapping is tested.
struct ErrorReport {
  int exit_code = 4;
  std::string message;
};
ErrorReport report_error(const std::exception_ptr& error);

/// True when this library was compiled with LSMA_ASSERT active (NDEBUG not defined).
bool assertions_enabled();

namespace detail {
/// Throws InternalError("file:line: check `condition` failed[: message]").
[[noreturn]] void fail_check(const char* file, int line, const char* condition,
                             const std::string& message);
}  // namespace detail

}  // namespace lsma

/// Always-on invariant check; msg (anything convertible to std::string) is only built when
/// the check fails.
#define LSMA_REQUIRE(cond, msg)                                     \
  do {                                                              \
    if (!(cond)) [[unlikely]]                                       \
      ::lsma::detail::fail_check(__FILE__, __LINE__, #cond, (msg)); \
  } while (false)

#ifdef NDEBUG
/// Release: compiled out; the condition is not evaluated (sizeof keeps it type-checked).
#define LSMA_ASSERT(cond)  \
  do {                     \
    (void)sizeof(!(cond)); \
  } while (false)
#else
/// Debug: as LSMA_REQUIRE without a message.
#define LSMA_ASSERT(cond)                                                   \
  do {                                                                      \
    if (!(cond)) [[unlikely]]                                               \
      ::lsma::detail::fail_check(__FILE__, __LINE__, #cond, std::string()); \
  } while (false)
#endif

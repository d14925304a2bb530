// Errors of lsma. Two kinds, as in MFEM's verify/assert split:
//  - InputError: the user's deck, mesh or option is wrong. Its message already starts with
//    "file:line:col:" (or "file:" when no position is known) and names the key. The CLI
//    prints it once and exits non-zero. Library code never prints or exits.
//  - SolveError: the input is well formed but the problem cannot be solved as posed
//    (e.g. a singular stiffness). The message names the likely cause.
// Internal invariants are plain asserts.
#pragma once

#include <cstddef>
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

}  // namespace lsma

// The rules of a run's output folder (docs/deck.md, "Outputs"):
//  - fresh: DIR must not exist or be empty; a non-empty DIR is refused (its files could be
//    mistaken for this run's), unless
//  - overwrite (lsma run --overwrite): DIR's contents are removed first;
//  - resume (lsma run --resume DIR): DIR holds the run being continued.
// DIR that is not a directory, or that holds the working directory, is refused.
#pragma once

#include <string>

namespace lsma {

enum class OutputMode { fresh, overwrite, resume };

/// Checks DIR against the mode's rule without changing anything (InputError naming DIR).
void check_output_dir(const std::string& dir, OutputMode mode);
/// check_output_dir, then creates DIR (and its parents); overwrite: removes its contents.
void prepare_output_dir(const std::string& dir, OutputMode mode);
/// Removes temporary files ("*.tmp-*") that a killed run may have left in DIR and DIR/frames.
void remove_stale_temporaries(const std::string& dir);

}  // namespace lsma

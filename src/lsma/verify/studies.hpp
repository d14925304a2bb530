// The registry of verification studies that `lsma verify` runs.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "lsma/verify/cantilever_study.hpp"

namespace lsma {

struct Study {
  std::string name;
  std::string summary;
  std::function<StudyReport()> run;
  // Optional: run once DIR holds the study's files (e.g. to draw a figure from its JSON).
  // Returns "" or one line saying what could not be made; run_studies() appends that line
  // to DIR/<name>.md and DIR/report.md and passes it to `progress`.
  std::function<std::string(const std::string& dir)> after_write;
};

const std::vector<Study>& studies();

/// Runs the named studies (all when `names` is empty) and writes DIR/<name>.json,
/// DIR/<name>.md and DIR/report.md, then runs the studies' after_write hooks. Unknown names throw
/// InputError before anything runs. `progress` receives one line per study started and finished
/// (the library never prints).
void run_studies(const std::vector<std::string>& names, const std::string& out_dir,
                 const std::function<void(const std::string&)>& progress);

}  // namespace lsma

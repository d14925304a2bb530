// The registry of verification studies that `lsma verify` runs.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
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
  // Its tables: the JSON pointers, in DIR/<name>.json, of the arrays of rows (one object
  // per row), e.g. "/rows" or "/dispersion/curves".
  std::vector<std::string> tables;
};

const std::vector<Study>& studies();

/// The study of that name; InputError naming the studies for any other.
const Study& find_study(const std::string& name);

/// A study's rows from its JSON (StudyReport::json): the array of its one table, or, for a
/// study with several, an object {path: array} whose keys are the tables' places in the JSON
/// with dots ("rows", "dispersion.curves"). The rows keep the JSON's own keys.
nlohmann::json study_rows(const Study& study, const nlohmann::json& study_json);

/// Runs one study: its report, with a progress line when it starts and one when it is done
/// ("done in N s", N with one decimal); *seconds, when given, is its time.
StudyReport run_study(const Study& study, const std::function<void(const std::string&)>& progress,
                      double* seconds = nullptr);

/// Runs the named studies (all when `names` is empty) and writes DIR/<name>.json,
/// DIR/<name>.md and DIR/report.md, then runs the studies' after_write hooks. Unknown names throw
/// InputError before anything runs. `progress` receives one line per study started and finished
/// (the library never prints). Returns the studies' reports, in the order they ran.
std::vector<StudyReport> run_studies(const std::vector<std::string>& names,
                                     const std::string& out_dir,
                                     const std::function<void(const std::string&)>& progress);

}  // namespace lsma

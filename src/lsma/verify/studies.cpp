#include "lsma/verify/studies.hpp"

#include <algorithm>
#include <chrono>

#include "lsma/core/error.hpp"
#include "lsma/io/atomic_file.hpp"
#include "lsma/verify/ct_study.hpp"
#include "lsma/verify/data_dir.hpp"
#include "lsma/verify/follower_study.hpp"
#include "lsma/verify/format.hpp"
#include "lsma/verify/fracture_energy_study.hpp"
#include "lsma/verify/fracture_study.hpp"
#include "lsma/verify/rotation_study.hpp"
#include "lsma/verify/waves_study.hpp"

namespace lsma {

const std::vector<Study>& studies() {
  static const std::vector<Study> list = {
      {"cantilever",
       "small-deflection cantilever, paper §6.1, Table 1",
       cantilever_study,
       nullptr,
       {"/rows"}},
      {"waves",
       "P- and S-wave speeds and dispersion, paper §6.3, Table 2",
       waves_study,
       waves_after_write,
       {"/rows", "/convergence", "/dispersion/curves", "/dispersion/points",
        "/dispersion/at_pulse"}},
      {"rotation",
       "spurious forces under rigid rotation, paper Fig. 1, docs/model.md §8",
       rotation_study,
       rotation_after_write,
       {"/intact", "/broken"}},
      {"follower",
       "large-deflection cantilever under a follower load, paper §6.2, Fig. 8",
       follower_study,
       follower_after_write,
       {"/rows", "/other_models"}},
      {"ct",
       "dynamic compact tension at three loading rates, paper §6.4, Fig. 10",
       ct_study,
       ct_after_write,
       {"/runs"}},
      {"fracture-energy",
       "fracture energy per crack area at three spacings, two mesh generators, two solvers "
       "(issue 13)",
       fracture_energy_study,
       fracture_energy_after_write,
       {"/rows", "/checks"}},
      {"fracture",
       "Kalthoff-Winkler crack angle on three lattices and the Brazilian disc's splitting "
       "strength (issue 14)",
       fracture_study,
       fracture_after_write,
       {"/kalthoff_winkler", "/brazilian_disc", "/checks"}},
  };
  return list;
}

const Study& find_study(const std::string& name) {
  for (const auto& s : studies())
    if (s.name == name) return s;
  std::string list;
  for (const auto& s : studies()) list += (list.empty() ? "" : ", ") + s.name;
  throw InputError("verify: unknown study \"" + name + "\" (studies: " + list + ")");
}

nlohmann::json study_rows(const Study& study, const nlohmann::json& study_json) {
  nlohmann::json tables = nlohmann::json::object();
  for (const std::string& pointer : study.tables) {
    const nlohmann::json::json_pointer at(pointer);
    if (!study_json.contains(at) || !study_json.at(at).is_array())
      throw InternalError(study.name + ".json: no array at " + pointer + " (the study's table)");
    std::string key = pointer.substr(1);
    std::replace(key.begin(), key.end(), '/', '.');
    tables[key] = study_json.at(at);
  }
  if (tables.size() == 1) return tables.begin().value();
  return tables;
}

StudyReport run_study(const Study& study, const std::function<void(const std::string&)>& progress,
                      double* seconds) {
  progress("verify: " + study.name + " (" + study.summary + ") ...");
  const auto t0 = std::chrono::steady_clock::now();
  StudyReport r = study.run();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress("verify: " + study.name + " done in " + fmt("%.1f", secs) + " s");
  if (seconds) *seconds = secs;
  return r;
}

std::vector<StudyReport> run_studies(const std::vector<std::string>& names,
                                     const std::string& out_dir,
                                     const std::function<void(const std::string&)>& progress) {
  std::vector<const Study*> chosen;
  for (const auto& name : names) chosen.push_back(&find_study(name));
  if (chosen.empty())
    for (const auto& s : studies()) chosen.push_back(&s);
  data_dir();  // the studies' decks, meshes and figure scripts: refused before anything runs

  OutputDir out(out_dir);
  std::vector<std::pair<const Study*, StudyReport>> done;  // for the after_write hooks
  std::string report =
      "# lsma verification report\n\nlsma " LSMA_VERSION ". Produced by `lsma verify`.\n\n";
  for (const Study* s : chosen) {
    double secs = 0;
    const StudyReport r = run_study(*s, progress, &secs);
    out.add(r.name + ".json", r.json);
    out.add(r.name + ".md", r.markdown);
    for (const auto& [file, content] : r.files) out.add(file, content);
    report += r.markdown + "\n(" + r.name + ": " + fmt("%.1f", secs) + " s)\n\n";
    done.emplace_back(s, r);
  }
  out.add("report.md", report);
  out.commit();
  std::string notes;
  for (const auto& [s, r] : done) {
    if (!s->after_write) continue;
    const std::string note = s->after_write(out_dir);
    if (note.empty()) continue;
    progress("verify: " + s->name + ": " + note);
    write_file_atomically(out_dir + "/" + r.name + ".md", r.markdown + "\n" + note + "\n");
    notes += note + "\n";
  }
  if (!notes.empty()) write_file_atomically(out_dir + "/report.md", report + notes);
  std::vector<StudyReport> reports;
  for (auto& [s, r] : done) reports.push_back(std::move(r));
  return reports;
}

}  // namespace lsma

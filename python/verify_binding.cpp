#include "verify_binding.hpp"

#include <omp.h>
#include <pybind11/stl.h>

#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "json_object.hpp"
#include "lsma/core/error.hpp"
#include "lsma/run/run_control.hpp"
#include "lsma/verify/data_dir.hpp"
#include "lsma/verify/studies.hpp"

namespace py = pybind11;

namespace lsma::python {

namespace {

// `--threads N` for the duration of a study: OpenMP's team size of this thread, restored
// afterwards (the next Simulation or study of the interpreter gets the default again).
class ThreadsScope {
 public:
  explicit ThreadsScope(std::optional<int> n) : old_(omp_get_max_threads()), set_(n.has_value()) {
    if (set_) omp_set_num_threads(*n);
  }
  ~ThreadsScope() {
    if (set_) omp_set_num_threads(old_);
  }
  ThreadsScope(const ThreadsScope&) = delete;
  ThreadsScope& operator=(const ThreadsScope&) = delete;

 private:
  int old_;
  bool set_;
};

py::object verify(const std::string& name, const py::object& out_folder, const py::object& progress,
                  const py::object& threads) {
  const Study& study = find_study(name);  // the CLI's message for an unknown name
  std::optional<int> n;
  // As --threads takes it: the text of the value ("4"), with its message for anything else.
  if (!threads.is_none()) n = parse_threads(py::str(threads));
  std::optional<std::string> out;  // a str or os.PathLike
  if (!out_folder.is_none())
    out = py::str(py::module_::import("os").attr("fsdecode")(out_folder)).cast<std::string>();
  if (out && out->empty()) throw InputError(std::string("lsma.verify: out names no folder"));

  // The progress lines of `lsma verify` (without --quiet): on stderr, or to a callable, called
  // with the GIL; the callable's exception is raised once the study has ended.
  std::optional<py::error_already_set> callback_error;
  std::function<void(const std::string&)> report = [](const std::string&) {};
  if (py::isinstance<py::bool_>(progress) || progress.is_none()) {
    if (progress.cast<bool>())
      report = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  } else {
    report = [&progress, &callback_error](const std::string& line) {
      py::gil_scoped_acquire gil;
      if (callback_error) return;
      try {
        progress(line);
      } catch (py::error_already_set& e) {
        callback_error.emplace(std::move(e));
      }
    };
  }

  nlohmann::json rows;
  {
    py::gil_scoped_release nogil;
    const ThreadsScope scope(n);
    StudyReport r;
    if (out) {
      r = std::move(run_studies({name}, *out, report).front());
    } else {
      data_dir();  // the studies' data: refused before the study runs, as by run_studies
      r = run_study(study, report);
    }
    rows = study_rows(study, nlohmann::json::parse(r.json));
  }
  if (callback_error) throw std::move(*callback_error);
  return to_python(rows);
}

}  // namespace

void bind_verify(py::module_& m) {
  m.def(
      "studies",
      [] {
        std::vector<std::pair<std::string, std::string>> list;
        for (const Study& s : lsma::studies()) list.emplace_back(s.name, s.summary);
        return list;
      },
      "The verification studies of `lsma verify`: a list of (name, summary).");
  m.def("verify", &verify, py::arg("name"), py::arg("out") = py::none(),
        py::arg("progress") = false, py::arg("threads") = py::none(),
        R"(Runs the verification study `name` (lsma.studies()) as `lsma verify NAME` does.

Returns its rows, each a dict with the keys of NAME.json: a list for a study with one table
(cantilever: rows; ct: runs), else a dict of lists keyed by the table's place in NAME.json
(waves: rows, convergence, dispersion.curves, dispersion.points, dispersion.at_pulse;
rotation: intact, broken; follower: rows, other_models; fracture-energy: rows, checks;
fracture: kalthoff_winkler, brazilian_disc, checks). out: a folder (str or os.PathLike) for the files of
`lsma verify NAME --out DIR` (None: no files). progress: True prints the CLI's progress lines
on stderr, a callable is called with each line. threads: as --threads (None: OMP_NUM_THREADS,
else one per core). An unknown name raises lsma.InputError.)");
}

}  // namespace lsma::python

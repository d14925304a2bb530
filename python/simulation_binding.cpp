#include "simulation_binding.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <array>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "deck_binding.hpp"
#include "json_object.hpp"
#include "lsma/core/error.hpp"
#include "lsma/fracture/fracture.hpp"
#include "lsma/lattice/spring_measures.hpp"
#include "lsma/run/dynamic_run.hpp"
#include "lsma/run/interrupt.hpp"
#include "lsma/run/output_dir.hpp"
#include "lsma/run/problem.hpp"
#include "lsma/run/static_run.hpp"

namespace py = pybind11;

namespace lsma::python {

namespace {

// lsma's SIGINT/SIGTERM handlers for the duration of a run, Python's (or whatever was there)
// restored afterwards. Python's own handler only sets a flag that the interpreter reads when
// it holds the GIL, which a run without it never gives back: lsma's note is read after every
// step (run/interrupt.hpp).
class InterruptScope {
 public:
  InterruptScope() {
    sigaction(SIGINT, nullptr, &old_int_);
    sigaction(SIGTERM, nullptr, &old_term_);
    request_interrupt(0);  // a note of an earlier run is not this one's
    install_interrupt_handlers();
  }
  ~InterruptScope() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

// The progress argument of run() and step(): True prints a line on stderr every tenth of the
// run, a callable is called with a dict about twice a second (with the GIL; its exception
// ends the run, as an interrupt would, and is raised once the run has ended).
class Progress {
 public:
  explicit Progress(const py::object& progress) {
    if (py::isinstance<py::bool_>(progress) || progress.is_none()) {
      if (!progress.is_none() && progress.cast<bool>()) report_ = line_printer();
      return;
    }
    report_ = [this, progress](const ProgressInfo& p) {
      py::gil_scoped_acquire gil;
      if (error_) return;
      try {
        progress(py::dict(py::arg("step") = p.step, py::arg("total_steps") = p.total_steps,
                          py::arg("steps_per_second") = p.steps_per_second,
                          py::arg("seconds_left") = p.seconds_left, py::arg("broken") = p.broken,
                          py::arg("balance_ratio") = p.balance_ratio, py::arg("last") = p.last));
      } catch (py::error_already_set& e) {
        error_.emplace(std::move(e));
        request_interrupt(SIGINT);
      }
    };
  }
  const ProgressFn& report() const { return report_; }
  bool failed() const { return error_.has_value(); }
  /// Raises the callable's exception, if it raised one.
  void raise() {
    if (error_) throw std::move(*error_);
  }

 private:
  // Progress lines on stderr as `lsma run` writes them to a file: one per tenth of the run.
  static ProgressFn line_printer() {
    auto tenth = std::make_shared<long>(-1);
    return [tenth](const ProgressInfo& p) {
      const double pct = 100.0 * p.step / std::max(1L, p.total_steps);
      if (static_cast<long>(pct / 10.0) <= *tenth && !p.last) return;
      *tenth = static_cast<long>(pct / 10.0);
      std::fprintf(stderr, "[%5.1f%%] step %ld/%ld  %.3g steps/s  %.0f s left\n", pct, p.step,
                   p.total_steps, p.steps_per_second, p.seconds_left);
    };
  }
  ProgressFn report_;
  std::optional<py::error_already_set> error_;
};

// The ledger's terms as summary.json names them.
py::dict energy_dict(const EnergyLedger& e) {
  return py::dict(py::arg("time") = e.time,
                  py::arg("kinetic_translational") = e.kinetic_translational,
                  py::arg("kinetic_rotational") = e.kinetic_rotational,
                  py::arg("elastic") = e.elastic, py::arg("external_work") = e.external_work,
                  py::arg("damping_dissipation") = e.damping_dissipation,
                  py::arg("fracture_dissipation") = e.fracture_dissipation,
                  py::arg("softening_dissipation") = e.softening_dissipation,
                  py::arg("contact_energy") = e.contact_energy,
                  py::arg("friction_dissipation") = e.friction_dissipation,
                  py::arg("wall_kinetic") = e.wall_kinetic, py::arg("wall_spring") = e.wall_spring,
                  py::arg("wall_work") = e.wall_work, py::arg("initial_total") = e.initial_total,
                  py::arg("balance") = e.balance(), py::arg("total") = e.total());
}

py::dict probes_dict(const std::vector<ProbeValue>& probes) {
  py::dict d;
  for (const ProbeValue& p : probes) d[py::str(p.name)] = p.value;
  return d;
}

class PySimulation {
 public:
  PySimulation(const PyDeck& deck, bool timeseries)
      : problem_(std::make_unique<Problem>(build_problem(deck.deck()))), timeseries_(timeseries) {
    for (auto& v : velocity_) v.assign(problem_->lattice.n_nodes(), 0.0);
  }

  Problem& problem() { return *problem_; }
  const Problem& problem() const { return *problem_; }
  const DynamicRun* dynamic_run() const { return run_.get(); }
  const std::array<std::vector<double>, 3>& velocity() const { return velocity_; }
  const py::object& summary() const { return summary_; }
  const py::object& breaks() const { return breaks_; }
  const std::vector<BreakEvent>& break_events() const { return break_events_; }
  bool dynamic() const { return problem_->deck.analysis.kind == AnalysisSpec::Kind::dynamic; }
  bool done() const { return run_ ? run_->ended() : ran_; }

  py::object run(const std::optional<std::string>& out, const py::object& progress, bool overwrite,
                 bool resume) {
    if (done())
      throw std::runtime_error(
          "this Simulation has run: its lattice holds the final state; make a new one");
    if (!dynamic()) {
      if (resume)
        throw InputError("lsma.Simulation.run: resume: a static analysis has no checkpoint");
      const OutputMode mode = overwrite ? OutputMode::overwrite : OutputMode::fresh;
      if (out) check_out(*out, mode);
      ran_ = true;
      return run_static_analysis(out, mode);
    }
    start(out, overwrite, resume);
    advance(std::numeric_limits<long>::max(), progress, py::none());
    return summary_;
  }

  // Steps n more steps (fewer when the run ends); callback(sim) after every row of the time
  // series (every csv_interval steps, the row of step 0 and the last one included).
  bool step(long n, const py::object& callback, const std::optional<std::string>& out,
            const py::object& progress, bool overwrite, bool resume) {
    if (!dynamic())
      throw InputError("lsma.Simulation.step: the deck's analysis is " +
                       std::string(to_string(problem_->deck.analysis.kind)) +
                       ", not dynamic: use run()");
    if (n < 0)
      throw InputError("lsma.Simulation.step: n must be >= 0 (got " + std::to_string(n) + ")");
    if (run_ && run_->ended()) return true;
    start(out, overwrite, resume);
    advance(n, progress, callback);
    return run_->ended();
  }

  double time() const { return run_ ? run_->integrator().time() : 0.0; }
  long step_count() const { return run_ ? run_->step() : 0; }
  py::object energy() const { return run_ ? py::object(energy_dict(run_->energy())) : py::none(); }
  py::object probes() const {
    if (run_) return probes_dict(run_->probes());
    if (!dynamic() && ran_) return summary_["probes"];
    return py::none();
  }

  // The rows of timeseries.csv recorded so far, column by column.
  py::dict timeseries() const {
    py::dict d;
    if (!run_) return d;
    const std::vector<std::string> cols = run_->series_columns();
    const std::vector<double>& rows = run_->series();
    const std::size_t n = rows.size() / cols.size();
    for (std::size_t c = 0; c < cols.size(); ++c) {
      py::array_t<double> a(static_cast<py::ssize_t>(n));
      double* x = a.mutable_data();
      for (std::size_t r = 0; r < n; ++r) x[r] = rows[r * cols.size() + c];
      d[py::str(cols[c])] = c == 1 ? py::object(a.attr("astype")("int64")) : py::object(a);
    }
    return d;
  }

  // Per spring: the normal and shear strains the springs' VTU holds, and with [fracture] the
  // breaking criterion's measure and its threshold.
  py::dict spring_strains() const {
    const Lattice& lat = problem_->lattice;
    const auto& nd = lat.nodes;
    const SpringMeasures sm = spring_measures(lat, nd.u.data(), nd.v.data(), nd.phi.data());
    py::dict d(
        py::arg("normal") = py::array_t<double>(sm.normal_strain.size(), sm.normal_strain.data()),
        py::arg("shear") = py::array_t<double>(sm.shear_strain.size(), sm.shear_strain.data()));
    if (const Fracture* f = run_ ? run_->fracture() : nullptr) {
      const BreakPass& pass = f->pass();
      py::array_t<double> measure(lat.n_springs());
      double* x = measure.mutable_data();
      for (int s = 0; s < lat.n_springs(); ++s)
        x[s] = pass.strain(lat, s, nd.u.data(), nd.v.data(), nd.phi.data(), pass.measure());
      d["criterion"] = measure;
      d["critical"] =
          py::array_t<double>(pass.critical_strain().size(), pass.critical_strain().data());
      d["measure"] = to_string(pass.measure());
    }
    return d;
  }

 private:
  void check_out(const std::string& out, OutputMode mode) const {
    if (out.empty()) throw InputError(std::string("lsma.Simulation: out names no folder"));
    check_output_dir(out, mode);  // a refused folder costs no run, as in `lsma run`
  }

  // The dynamic run, set up at the first run() or step(): out, overwrite and resume are its
  // (a later call may repeat them or leave them out).
  void start(const std::optional<std::string>& out, bool overwrite, bool resume) {
    const OutputMode mode = resume      ? OutputMode::resume
                            : overwrite ? OutputMode::overwrite
                                        : OutputMode::fresh;
    if (run_) {
      if ((out && out != out_) || (out && mode != mode_))
        throw InputError("lsma.Simulation: the run was started " +
                         (out_ ? "into '" + *out_ + "'" : std::string("without files")) +
                         "; a later step() or run() cannot change out, overwrite or resume");
      return;
    }
    if (overwrite && resume)
      throw InputError(std::string("lsma.Simulation: overwrite and resume exclude each other"));
    if (resume && !out)
      throw InputError(std::string("lsma.Simulation: resume needs out (the folder)"));
    if (out) check_out(*out, mode);
    {
      py::gil_scoped_release nogil;
      run_ = std::make_unique<DynamicRun>(*problem_, out ? RunOutput(*out, mode) : RunOutput());
    }
    run_->record_series(timeseries_);
    out_ = out;
    mode_ = mode;
  }

  // Advances the run by n steps, in pieces that end at the rows when there is a callback.
  void advance(long n, const py::object& progress, const py::object& callback) {
    Progress report(progress);
    const long every = run_->output_interval();
    const bool calls = !callback.is_none();
    auto run_steps = [&](long k) {
      bool ended = false;
      {
        InterruptScope interrupts;
        py::gil_scoped_release nogil;
        ended = run_->advance(k, report.report());
      }
      fetch_velocity();
      return ended;
    };
    if (calls && run_->step() == 0 && run_->result().resumed_from < 0 && !started_) {
      run_steps(0);  // the first row, step 0's
      started_ = true;
      callback(py::cast(this, py::return_value_policy::reference));
    }
    started_ = true;
    for (long left = n; left > 0 && !run_->ended();) {
      const long k = calls ? std::min(left, every - run_->step() % every) : left;
      const long before = run_->step();
      const bool ended = run_steps(k);
      left -= run_->step() - before;
      if (report.failed()) break;
      if (calls && (ended || run_->step() % every == 0))
        callback(py::cast(this, py::return_value_policy::reference));
      if (ended) break;
    }
    if (n == 0 && !run_->ended()) run_steps(0);
    if (run_->ended()) finish();
    report.raise();
    if (run_->ended() && run_->result().status == "interrupted") {
      PyErr_SetString(PyExc_KeyboardInterrupt, run_->result().reason.c_str());
      throw py::error_already_set();
    }
  }

  // The velocities of the last step, into vectors of fixed size, so that views stay valid.
  void fetch_velocity() {
    for (int k = 0; k < 3; ++k) {
      const std::vector<double>& v = run_->integrator().velocity(k);
      if (v.size() == velocity_[k].size()) std::copy(v.begin(), v.end(), velocity_[k].begin());
    }
  }

  void finish() {
    const DynamicRunResult& r = run_->result();
    breaks_ = make_breaks(r.breaks);
    break_events_ = r.breaks;
    if (out_) {
      std::ifstream in(*out_ + "/summary.json");
      summary_ = to_python(nlohmann::json::parse(in));
    } else {
      summary_ = to_python(run_->summary());  // summary.json's content, without the file
    }
  }

  py::object run_static_analysis(const std::optional<std::string>& out, OutputMode mode) {
    nlohmann::json summary;
    {
      py::gil_scoped_release nogil;
      const StaticRun run = run_static(*problem_);
      if (out) {
        prepare_output_dir(*out, mode);  // only now: a failed solve leaves DIR as it was
        write_static_outputs(*out, *problem_, run);
      }
      summary = run_summary(*problem_, run);
    }
    summary_ = to_python(summary);
    breaks_ = make_breaks({});
    return summary_;
  }

  // The break log as a numpy structured array, the columns of breaks.csv.
  static py::object make_breaks(const std::vector<BreakEvent>& breaks) {
    py::module_ np = py::module_::import("numpy");
    py::list fields;
    for (const char* f : {"time", "x", "y", "strain", "threshold"})
      fields.append(py::make_tuple(f, "f8"));
    fields.insert(1, py::make_tuple("step", "i8"));
    fields.insert(2, py::make_tuple("spring", "i4"));
    fields.append(py::make_tuple("mode", "U9"));
    py::list rows;
    for (const BreakEvent& b : breaks)
      rows.append(py::make_tuple(b.time, b.step, b.spring, b.x, b.y, b.strain, b.threshold,
                                 to_string(b.mode)));
    return np.attr("array")(rows, py::arg("dtype") = np.attr("dtype")(fields));
  }

  std::unique_ptr<Problem> problem_;
  const bool timeseries_;
  std::unique_ptr<DynamicRun> run_;  // the dynamic run, from the first run() or step()
  std::optional<std::string> out_;
  OutputMode mode_ = OutputMode::fresh;
  std::array<std::vector<double>, 3> velocity_;
  std::vector<BreakEvent> break_events_;
  bool ran_ = false;      // a static analysis has run
  bool started_ = false;  // step 0's row has been reported to a callback
  py::object summary_ = py::none(), breaks_ = py::none();
};

// A read-only numpy view of a vector the Simulation owns (base: the Simulation, which the
// array keeps alive). The lattice's vectors keep their size after build_problem, so the
// view's pointer stays valid.
template <class T>
py::array view(const T* data, std::size_t n, const py::object& owner, py::dtype dtype) {
  py::array a(dtype, {n}, {sizeof(T)}, data, owner);
  a.attr("flags").attr("writeable") = false;
  return a;
}
template <class T>
py::array view(const std::vector<T>& v, const py::object& owner) {
  return view(v.data(), v.size(), owner, py::dtype::of<T>());
}

PySimulation& self(const py::object& o) { return o.cast<PySimulation&>(); }

}  // namespace

std::optional<SimulationState> simulation_state(const py::handle& obj) {
  if (!py::isinstance<PySimulation>(obj)) return std::nullopt;
  const PySimulation& sim = obj.cast<const PySimulation&>();
  return SimulationState{&sim.problem(), sim.break_events()};
}

void bind_simulation(py::module_& m) {
  py::class_<PySimulation>(m, "Simulation", R"(A deck's problem and one run of it.

Simulation(deck, timeseries=True) builds the mesh, the lattice and the boundary conditions
(the checks that need the mesh raise lsma.InputError here). run(out=None) runs the deck's
analysis, as `lsma run` does, and returns the summary (summary.json's content when out is
given); step(n) advances a dynamic run by n steps. The state (positions, u, v, phi,
velocities, springs) is read as read-only numpy views; timeseries holds the rows of
timeseries.csv (recorded in memory when timeseries is True, also without files).)")
      .def(py::init<const PyDeck&, bool>(), py::arg("deck"), py::arg("timeseries") = true)
      .def("run", &PySimulation::run, py::arg("out") = std::nullopt, py::arg("progress") = true,
           py::arg("overwrite") = false, py::arg("resume") = false,
           R"(Runs the analysis to its end; returns its summary as a dict.

out: a folder for the files of `lsma run --out` (None: no files). progress: True prints a
line on stderr every tenth of a dynamic run, a callable is called with a dict about twice a
second (its exception ends the run and is raised). overwrite: `--overwrite`; resume: continue
the run whose checkpoint is in out (`lsma run --resume out`). After step() calls, run()
continues the same run to its end (out, overwrite and resume are the first call's). Ctrl-C
ends a dynamic run after its step (with a checkpoint in out) and raises KeyboardInterrupt;
sim.summary then holds the interrupted run's summary.)")
      .def(
          "step", &PySimulation::step, py::arg("n"), py::arg("callback") = py::none(),
          py::arg("out") = std::nullopt, py::arg("progress") = false, py::arg("overwrite") = false,
          py::arg("resume") = false,
          R"(Advances a dynamic run by n steps (fewer when it ends); returns True once it has ended.

callback(sim) is called after every row of the time series: every [output] csv_interval
steps, step 0's row (on the first call) and the last row included; its exception is raised
at once and the run can be stepped on. out, progress, overwrite and resume as in run() (out,
overwrite and resume take effect at the first call). Stepping in pieces writes the files and
gives the results of one run(), bit for bit. The run ends at end_time or a [[stop]] rule: the
files are completed and sim.summary is set.)")
      .def_property_readonly("done", &PySimulation::done,
                             "Whether the analysis has run to its end.")
      .def_property_readonly("time", &PySimulation::time,
                             "The time of a dynamic run now [s] (0 before its first step).")
      .def_property_readonly("step_count", &PySimulation::step_count,
                             "The steps a dynamic run has taken.")
      .def_property_readonly("energy", &PySimulation::energy,
                             "The energy ledger now as a dict (summary.json's terms, with time "
                             "and total); None before a dynamic run starts.")
      .def_property_readonly("probes", &PySimulation::probes,
                             "The deck's probes now, name: value; None before the run.")
      .def_property_readonly("timeseries", &PySimulation::timeseries,
                             "The rows of timeseries.csv recorded so far: a dict of numpy "
                             "arrays, one per column (time, step, the ledger's terms, "
                             "energy_balance, the probes).")
      .def("spring_strains", &PySimulation::spring_strains,
           R"(The springs' strains now, each a numpy array of shape (m,) (copies).

normal and shear: as the springs' VTU writes them (docs/deck.md, "Outputs"); with [fracture] also
criterion (the breaking criterion's measure, named by measure: "normal" or "principal") and
critical (each spring's critical strain; inf where it never breaks).)")
      .def_property_readonly("summary", &PySimulation::summary,
                             "The last run's summary (None before a run).")
      .def_property_readonly("breaks", &PySimulation::breaks,
                             "The broken springs of the run (breaks.csv's columns), a numpy "
                             "structured array; None before a run.")
      .def_property_readonly(
          "n_nodes", [](const py::object& o) { return self(o).problem().lattice.n_nodes(); })
      .def_property_readonly(
          "n_springs", [](const py::object& o) { return self(o).problem().lattice.n_springs(); })
      .def_property_readonly(
          "positions",
          [](const py::object& o) {
            const NodeArrays& nd = self(o).problem().lattice.nodes;
            py::array_t<double> a({static_cast<py::ssize_t>(nd.x0.size()), py::ssize_t{2}});
            auto x = a.mutable_unchecked<2>();
            for (std::size_t k = 0; k < nd.x0.size(); ++k) {
              x(k, 0) = nd.x0[k] + nd.u[k];
              x(k, 1) = nd.y0[k] + nd.v[k];
            }
            return a;
          },
          "Current positions (x0 + u, y0 + v) [m], shape (n, 2) (a copy, formed when read).")
      .def_property_readonly(
          "x0", [](const py::object& o) { return view(self(o).problem().lattice.nodes.x0, o); },
          "Reference x of the lattice points [m], shape (n,).")
      .def_property_readonly(
          "y0", [](const py::object& o) { return view(self(o).problem().lattice.nodes.y0, o); },
          "Reference y of the lattice points [m], shape (n,).")
      .def_property_readonly(
          "u", [](const py::object& o) { return view(self(o).problem().lattice.nodes.u, o); },
          "Displacement along x [m], shape (n,).")
      .def_property_readonly(
          "v", [](const py::object& o) { return view(self(o).problem().lattice.nodes.v, o); },
          "Displacement along y [m], shape (n,).")
      .def_property_readonly(
          "phi", [](const py::object& o) { return view(self(o).problem().lattice.nodes.phi, o); },
          "Rotation [rad], counter-clockwise, shape (n,).")
      .def_property_readonly(
          "mass", [](const py::object& o) { return view(self(o).problem().lattice.nodes.mass, o); },
          "Lumped mass [kg], shape (n,).")
      .def_property_readonly(
          "velocity",
          [](const py::object& o) {
            const auto& v = self(o).velocity();
            return py::make_tuple(view(v[0], o), view(v[1], o), view(v[2], o));
          },
          "(du/dt, dv/dt, dphi/dt) after the last step of a dynamic run, each shape (n,) "
          "(zeros before a run and for static analyses).")
      .def_property_readonly(
          "spring_nodes",
          [](const py::object& o) {
            const SpringArrays& s = self(o).problem().lattice.springs;
            return py::make_tuple(view(s.i, o), view(s.j, o));
          },
          "(i, j): the end points of the springs, i < j, each shape (m,).")
      .def_property_readonly(
          "spring_length0",
          [](const py::object& o) { return view(self(o).problem().lattice.springs.length0, o); },
          "Reference length of the springs [m], shape (m,).")
      .def_property_readonly(
          "broken",
          [](const py::object& o) {
            const auto& st = self(o).problem().lattice.springs.state;
            static_assert(sizeof(SpringState) == 1);
            // SpringState is a byte, 0 intact and 1 broken: numpy's bool, viewed in place.
            return view(reinterpret_cast<const std::uint8_t*>(st.data()), st.size(), o,
                        py::dtype("bool"));
          },
          "Whether each spring is broken, shape (m,).");
}

}  // namespace lsma::python

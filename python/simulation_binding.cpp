#include "simulation_binding.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <array>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "deck_binding.hpp"
#include "json_object.hpp"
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

class PySimulation {
 public:
  explicit PySimulation(const PyDeck& deck)
      : problem_(std::make_unique<Problem>(build_problem(deck.deck()))) {
    for (auto& v : velocity_) v.assign(problem_->lattice.n_nodes(), 0.0);
  }

  Problem& problem() { return *problem_; }
  const Problem& problem() const { return *problem_; }
  const std::array<std::vector<double>, 3>& velocity() const { return velocity_; }
  const py::object& summary() const { return summary_; }
  const py::object& breaks() const { return breaks_; }
  const std::vector<BreakEvent>& break_events() const { return break_events_; }

  py::object run(const std::optional<std::string>& out, const py::object& progress,
                 bool overwrite) {
    if (ran_)
      throw std::runtime_error(
          "this Simulation has run: its lattice holds the final state; make a new one");
    const OutputMode mode = overwrite ? OutputMode::overwrite : OutputMode::fresh;
    if (out) {
      if (out->empty()) throw InputError(std::string("lsma.Simulation.run: out names no folder"));
      check_output_dir(*out, mode);  // a refused folder costs no run, as in `lsma run`
    }
    ran_ = true;
    if (problem_->deck.analysis.kind == AnalysisSpec::Kind::dynamic)
      return run_dynamic_analysis(out, mode, progress);
    return run_static_analysis(out, mode);
  }

 private:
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

  py::object run_dynamic_analysis(const std::optional<std::string>& out, OutputMode mode,
                                  const py::object& progress) {
    std::optional<py::error_already_set> callback_error;
    ProgressFn report;
    if (py::isinstance<py::bool_>(progress) || progress.is_none()) {
      if (progress.cast<bool>()) report = line_printer();
    } else {
      // Called with the GIL; an exception of the callback ends the run (as an interrupt
      // would) and is raised once the run has ended.
      report = [&progress, &callback_error](const ProgressInfo& p) {
        py::gil_scoped_acquire gil;
        if (callback_error) return;
        try {
          progress(py::dict(py::arg("step") = p.step, py::arg("total_steps") = p.total_steps,
                            py::arg("steps_per_second") = p.steps_per_second,
                            py::arg("seconds_left") = p.seconds_left, py::arg("broken") = p.broken,
                            py::arg("balance_ratio") = p.balance_ratio, py::arg("last") = p.last));
        } catch (py::error_already_set& e) {
          callback_error.emplace(std::move(e));
          request_interrupt(SIGINT);
        }
      };
    }
    // The velocities of the last step (the integrator is the run's own): fetched after
    // every step, into vectors of fixed size, so that views of them stay valid.
    const StepObserver keep_velocity = [this](const ExplicitDynamics& d) {
      for (int k = 0; k < 3; ++k) {
        const std::vector<double>& v = d.velocity(k);
        if (v.size() == velocity_[k].size()) std::copy(v.begin(), v.end(), velocity_[k].begin());
      }
    };
    DynamicRunResult r;
    {
      InterruptScope interrupts;
      py::gil_scoped_release nogil;
      r = run_dynamic(*problem_, out ? RunOutput(*out, mode) : RunOutput(), report, keep_velocity);
    }
    breaks_ = make_breaks(r.breaks);
    break_events_ = r.breaks;
    if (out) {
      std::ifstream in(*out + "/summary.json");
      summary_ = to_python(nlohmann::json::parse(in));
    } else {
      summary_ = result_dict(r);
    }
    if (callback_error) throw std::move(*callback_error);
    if (r.status == "interrupted") {
      PyErr_SetString(PyExc_KeyboardInterrupt, r.reason.c_str());
      throw py::error_already_set();
    }
    return summary_;
  }

  // What summary.json says of a dynamic run, for a run without files: its keys, where
  // summary.json has them, with the same values.
  py::dict result_dict(const DynamicRunResult& r) const {
    const EnergyLedger& e = r.energy;
    py::dict energy(py::arg("kinetic_translational") = e.kinetic_translational,
                    py::arg("kinetic_rotational") = e.kinetic_rotational,
                    py::arg("elastic") = e.elastic, py::arg("external_work") = e.external_work,
                    py::arg("damping_dissipation") = e.damping_dissipation,
                    py::arg("fracture_dissipation") = e.fracture_dissipation,
                    py::arg("softening_dissipation") = e.softening_dissipation,
                    py::arg("contact_energy") = e.contact_energy,
                    py::arg("friction_dissipation") = e.friction_dissipation,
                    py::arg("wall_kinetic") = e.wall_kinetic,
                    py::arg("wall_spring") = e.wall_spring, py::arg("wall_work") = e.wall_work,
                    py::arg("initial_total") = e.initial_total, py::arg("balance") = e.balance(),
                    py::arg("total") = e.total(), py::arg("checks_ok") = r.ledger_check.ok());
    py::dict dynamics(py::arg("dt") = r.dt, py::arg("dt_limit") = r.dt_limit,
                      py::arg("end_time") = r.end_time, py::arg("frames") = r.frames,
                      py::arg("steps") = r.steps,
                      py::arg("stop_rule") = r.stop_rule < 0 ? py::object(py::none())
                                                             : py::object(py::int_(r.stop_rule)),
                      py::arg("stopped_by") = r.stopped_by);
    py::dict probes;
    for (const ProbeValue& p : r.probes) probes[py::str(p.name)] = p.value;
    const Lattice& lat = problem_->lattice;
    return py::dict(py::arg("status") = r.status, py::arg("reason") = r.reason,
                    py::arg("signal") = r.signal, py::arg("nodes") = lat.n_nodes(),
                    py::arg("springs") = lat.n_springs(), py::arg("dynamics") = dynamics,
                    py::arg("energy") = energy, py::arg("probes") = probes,
                    py::arg("broken") = r.breaks.size(),
                    py::arg("timings_seconds") = py::dict(py::arg("total_run") = r.seconds));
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

  std::unique_ptr<Problem> problem_;
  std::array<std::vector<double>, 3> velocity_;
  std::vector<BreakEvent> break_events_;
  bool ran_ = false;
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

Simulation(deck) builds the mesh, the lattice and the boundary conditions (the checks that
need the mesh raise lsma.InputError here). run(out=None) runs the deck's analysis once, as
`lsma run` does, and returns the summary (summary.json's content when out is given).
The state (positions, u, v, phi, velocities, springs) is read as read-only numpy views.)")
      .def(py::init<const PyDeck&>(), py::arg("deck"))
      .def("run", &PySimulation::run, py::arg("out") = std::nullopt, py::arg("progress") = true,
           py::arg("overwrite") = false,
           R"(Runs the analysis; returns its summary as a dict.

out: a folder for the files of `lsma run --out` (None: no files). progress: True prints a
line on stderr every tenth of a dynamic run, a callable is called with a dict about twice a
second (its exception ends the run and is raised). overwrite: `--overwrite`. Ctrl-C ends a
dynamic run after its step (with a checkpoint in out) and raises KeyboardInterrupt;
sim.summary then holds the interrupted run's summary.)")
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

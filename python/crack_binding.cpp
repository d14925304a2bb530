#include "crack_binding.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "json_object.hpp"
#include "lsma/core/error.hpp"
#include "lsma/fracture/break_log.hpp"
#include "lsma/run/crack_report.hpp"
#include "lsma/run/problem.hpp"
#include "simulation_binding.hpp"

namespace py = pybind11;

namespace lsma::python {

namespace {

std::string repr_of(const py::handle& v) { return py::repr(v).cast<std::string>(); }

/// `n` finite numbers of option `name` (a sequence), or the InputError of `lsma crack` for
/// its option: "NAME: `VALUE` is not N numbers FORM".
std::vector<double> numbers(const char* name, const py::handle& value, std::size_t n,
                            const char* form) {
  std::vector<double> v;
  const auto refused = [&] {
    return InputError(std::string(name) + ": `" + repr_of(value) + "` is not " + std::to_string(n) +
                      " numbers " + form);
  };
  if (py::isinstance<py::str>(value) || py::isinstance<py::bytes>(value) ||
      !PySequence_Check(value.ptr()))
    throw refused();
  for (const py::handle e : py::reinterpret_borrow<py::sequence>(value)) {
    if (py::isinstance<py::bool_>(e) || !PyNumber_Check(e.ptr()) || py::isinstance<py::str>(e))
      throw refused();
    const double x = PyFloat_AsDouble(e.ptr());
    if (PyErr_Occurred()) {
      PyErr_Clear();
      throw refused();
    }
    if (!std::isfinite(x)) throw refused();
    v.push_back(x);
  }
  if (v.size() != n) throw refused();
  return v;
}

/// A length, speed or time: None (the tracker's default) is NaN; given, it must be > 0
/// ("NAME: VALUE must be a finite number > 0", as `lsma crack` says).
double positive(const char* name, const py::object& value) {
  if (value.is_none()) return std::nan("");
  const auto refused = [&](const std::string& text) {
    return InputError(std::string(name) + ": " + text + " must be a finite number > 0");
  };
  if (py::isinstance<py::bool_>(value) || py::isinstance<py::str>(value) ||
      !PyNumber_Check(value.ptr()))
    throw refused("`" + repr_of(value) + "`");
  const double v = PyFloat_AsDouble(value.ptr());
  if (PyErr_Occurred()) {
    PyErr_Clear();
    throw refused("`" + repr_of(value) + "`");
  }
  if (!(v > 0) || !std::isfinite(v)) {
    char text[64];
    std::snprintf(text, sizeof text, "%g", v);
    throw refused(text);
  }
  return v;
}

TrackerOptions tracker_options(const py::object& notch_tip, const py::object& direction,
                               const py::object& depth, const py::object& gauges,
                               const py::object& rayleigh_speed, const py::object& window,
                               const py::object& min_advance, const py::object& max_step,
                               const py::object& root_tolerance) {
  TrackerOptions o;
  if (!notch_tip.is_none()) {
    const auto v = numbers("notch_tip", notch_tip, 2, "X,Y");
    o.notch_tip = std::array<double, 2>{v[0], v[1]};
  }
  if (!direction.is_none()) {
    const auto v = numbers("direction", direction, 2, "DX,DY");
    if (!(std::hypot(v[0], v[1]) > 0))
      throw InputError("direction: `" + repr_of(direction) + "` is the zero vector");
    o.direction = std::array<double, 2>{v[0], v[1]};
  }
  if (!gauges.is_none()) {
    if (py::isinstance<py::str>(gauges) || !PySequence_Check(gauges.ptr()))
      throw InputError("gauges: `" + repr_of(gauges) +
                       "` is not a list of gauge lines (X0, Y0, X1, Y1)");
    for (const py::handle g : py::reinterpret_borrow<py::sequence>(gauges)) {
      const auto v = numbers("gauges", g, 4, "X0,Y0,X1,Y1");
      if (!(std::hypot(v[2] - v[0], v[3] - v[1]) > 0))
        throw InputError("gauges: `" + repr_of(g) + "` has zero length");
      o.gauges.push_back({v[0], v[1], v[2], v[3]});
    }
  }
  const auto or_zero = [](double v) { return std::isnan(v) ? 0.0 : v; };
  o.depth = or_zero(positive("depth", depth));
  o.rayleigh_speed = positive("rayleigh_speed", rayleigh_speed);
  o.window = or_zero(positive("window", window));
  o.min_advance = or_zero(positive("min_advance", min_advance));
  o.max_step = or_zero(positive("max_step", max_step));
  o.root_tolerance = or_zero(positive("root_tolerance", root_tolerance));
  return o;
}

py::object crack(const py::object& source, const py::object& notch_tip, const py::object& direction,
                 const py::object& depth, const py::object& gauges,
                 const py::object& rayleigh_speed, const py::object& window,
                 const py::object& min_advance, const py::object& max_step,
                 const py::object& root_tolerance) {
  const TrackerOptions o = tracker_options(notch_tip, direction, depth, gauges, rayleigh_speed,
                                           window, min_advance, max_step, root_tolerance);
  nlohmann::json j;
  if (const auto state = simulation_state(source)) {
    // In memory: the Simulation's problem (its reference mesh and lattice; the tracker reads
    // no displacement) and its break log, as crack_report has them from DIR.
    // Its break log is the run's once the run has ended (run(), or step() until done).
    if (!source.attr("done").cast<bool>())
      throw InputError(std::string(
          "lsma.crack: the Simulation has not run to its end (call run(), or step() until done)"));
    const Problem& p = *state->problem;
    if (p.deck.analysis.kind != AnalysisSpec::Kind::dynamic || !p.deck.fracture)
      throw InputError("lsma.crack: " + p.deck.path +
                       ": not a dynamic [fracture] run (the tracker reads the broken springs "
                       "of one)");
    {
      py::gil_scoped_release nogil;
      // The break log as breaks.csv holds it (times and midpoints to 9 significant digits),
      // so that the figures are crack(DIR)'s for the same run, bit for bit: the tracker's
      // order of equal times and its least-squares speeds see the same numbers.
      const std::vector<BreakEvent> events =
          read_break_log_csv(break_log_csv(state->breaks), "<lsma.Simulation>");
      CrackReport r = crack_analysis(p, events, o, p.deck.path);
      r.json["run"]["dir"] = nullptr;  // no folder: an lsma.Simulation
      r.json["run"]["deck_file"] = p.deck.path;
      j = std::move(r.json);
    }
  } else {
    const py::module_ os = py::module_::import("os");
    if (!py::isinstance<py::str>(source) && !py::hasattr(source, "__fspath__"))
      throw py::type_error(
          "lsma.crack: give the output folder of a run (str or os.PathLike) or "
          "an lsma.Simulation, not " +
          py::str(source.get_type().attr("__name__")).cast<std::string>());
    const std::string dir = py::str(os.attr("fsdecode")(source));
    py::gil_scoped_release nogil;
    j = crack_report(dir, o).json;
  }
  // As crack.json reads (a NaN, if any, is JSON's null there).
  return to_python(nlohmann::json::parse(j.dump()));
}

}  // namespace

void bind_crack(py::module_& m) {
  m.def("crack", &crack, py::arg("dir_or_sim"), py::arg("notch_tip") = py::none(),
        py::arg("direction") = py::none(), py::arg("depth") = py::none(),
        py::arg("gauges") = py::none(), py::arg("rayleigh_speed") = py::none(),
        py::arg("window") = py::none(), py::arg("min_advance") = py::none(),
        py::arg("max_step") = py::none(), py::arg("root_tolerance") = py::none(),
        R"(The crack-tip tracker of `lsma crack` (docs/fracture.md, "Crack-tip tracking").

dir_or_sim: the output folder of a dynamic [fracture] run (str or os.PathLike): as
`lsma crack DIR --no-figure`, DIR/crack.json written; or an lsma.Simulation after its run:
the same analysis of its mesh, lattice and break log, without files. Returns crack.json's
content as a dict (run.dir is None for a Simulation). Options, None for the CLI's default:
notch_tip (x, y) [m], direction (dx, dy), depth [m], gauges [(x0, y0, x1, y1), ...] [m],
rayleigh_speed [m/s], window [s], min_advance [m], max_step [m], root_tolerance [m]; a
refused one raises lsma.InputError with the message of its CLI option.)");
}

}  // namespace lsma::python

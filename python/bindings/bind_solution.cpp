// Results cross without copying: each array is a read-only view on the Solution's own vectors, kept alive by the
// Python Solution object. simulate() converts its arguments with the GIL, integrates without it, and takes the GIL
// back for a moment about every kCancelPollSeconds to run the signal handlers (Ctrl-C) and read `cancel`.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>

#include "binders.hpp"
#include "fields_binder.hpp"
#include "vibrodrill/integrator.hpp"

namespace py = pybind11;

namespace vibrodrill::python {
namespace {

template <class T>
py::array view(std::vector<T>& v, std::size_t cols, const py::object& owner) {
  const std::size_t rows = cols ? v.size() / cols : 0;
  py::array a = cols == 1 ? py::array_t<T>({rows}, {sizeof(T)}, v.data(), owner)
                          : py::array_t<T>({rows, cols}, {cols * sizeof(T), sizeof(T)}, v.data(), owner);
  a.attr("flags").attr("writeable") = false;  // the result is frozen; a copy is the user's to write
  return a;
}

// What a run's cancellation hook reads: the signal handlers (main thread only: Python runs them nowhere else) and
// the `cancel` object's is_set(). Each poll takes the GIL briefly; a run in another thread without `cancel` has
// nothing to poll and never takes it, so threads keep running in parallel.
class CancelPoll {
 public:
  explicit CancelPoll(const py::object& cancel) {
    if (!cancel.is_none()) is_set_ = cancel.attr("is_set");
    const auto main = py::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>();
    main_thread_ = PyThread_get_thread_ident() == main;
  }

  /// The hook for the core, or none when there is nothing to poll.
  CancelHook hook() {
    if (!main_thread_ && !is_set_) return {};
    return [this] { return poll(); };
  }

  /// The exception that stopped the run (a signal handler's KeyboardInterrupt, what is_set() raised), or None.
  const py::object& pending() const { return pending_; }

 private:
  bool poll() {
    py::gil_scoped_acquire gil;
    if (main_thread_ && PyErr_CheckSignals() != 0) return stash();
    if (!is_set_) return false;
    PyObject* set = PyObject_CallNoArgs(is_set_.ptr());
    if (!set) return stash();
    const int truth = PyObject_IsTrue(set);
    Py_DECREF(set);
    if (truth < 0) return stash();
    return truth == 1;
  }

  // Take the pending Python exception out of the thread state (the core's loop carries on to its Interrupted).
  bool stash() {
    py::error_already_set e;
    pending_ = e.value();
    return true;
  }

  py::object is_set_;
  py::object pending_;
  bool main_thread_ = false;
};

using TimeArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The binding of vibrodrill::simulate: a Solution, or the Python exception of an early stop. An Interrupted from a
// signal handler's KeyboardInterrupt becomes _core.Interrupted caused by it; anything else a handler or is_set()
// raised is re-raised as it was.
py::object simulate_binding(const Params& p, const Options& o, double t_end, const State& y0, const TimeArray& t_eval,
                            const py::object& cancel) {
  if (t_eval.ndim() != 1)
    throw std::invalid_argument("t_eval = <array of " + std::to_string(t_eval.ndim()) +
                                " dimensions> is out of range: must be one-dimensional");
  const std::vector<double> times(t_eval.data(), t_eval.data() + t_eval.shape(0));
  CancelPoll poll(cancel);
  const CancelHook hook = poll.hook();
  std::optional<Solution> s;
  try {
    py::gil_scoped_release release;
    s.emplace(simulate(p, o, t_end, y0, times, hook));
  } catch (const Interrupted& e) {
    const py::object& pending = poll.pending();
    if (pending && !PyErr_GivenExceptionMatches(pending.ptr(), PyExc_KeyboardInterrupt)) {
      PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(pending.ptr())), pending.ptr());
      throw py::error_already_set();
    }
    raise_stopped(e, pending);
    throw py::error_already_set();
  }
  return py::cast(std::move(*s));
}

// A read-only attribute that views one of the Solution's vectors as a numpy array (rows x cols, or 1-D).
template <class Get>
void def_view(py::class_<Solution>& cls, const char* name, Get get, std::size_t cols, const char* doc) {
  cls.def_property_readonly(
      name, [get, cols](py::object self) { return view(get(self.cast<Solution&>()), cols, self); }, doc);
}

}  // namespace

void bind_solution(py::module_& m) {
  py::class_<Stats> stats(m, "Stats", "A run's counters; Solution.stats gives them as a dict of these fields.");
  def_fields<Stats, false>(stats);
  py::class_<Solution> cls(m, "Solution", "One run: samples, event log, counters and the settings used.");
  def_view(cls, "t", [](Solution& s) -> auto& { return s.t; }, 1, "sample times [s]");
  def_view(cls, "y", [](Solution& s) -> auto& { return s.y; }, 4, "(n, 4) states x1, x2 [m], x1', x2' [m/s]");
  def_view(cls, "x_abs", [](Solution& s) -> auto& { return s.x_abs; }, 1, "absolute bit displacement [m]");
  def_view(cls, "friction", [](Solution& s) -> auto& { return s.friction; }, 1, "friction force F of eq 3 [N]");
  def_view(cls, "contact_force", [](Solution& s) -> auto& { return s.contact_force; }, 1,
           "contact force I of eq 6 [N]");
  def_view(cls, "bit_mode", [](Solution& s) -> auto& { return s.bit_mode; }, 1, "bit mode at each sample");
  def_view(cls, "contact", [](Solution& s) -> auto& { return s.contact; }, 1, "contact mode at each sample");
  def_view(cls, "energy", [](Solution& s) -> auto& { return s.energy; }, kEnergyColumns,
           "(n, len(ENERGY_COLUMNS)) energy accounting [J] (Options.energy)");
  def_view(cls, "event_t", [](Solution& s) -> auto& { return s.events.t; }, 1, "event times [s]");
  def_view(cls, "event_kind", [](Solution& s) -> auto& { return s.events.kind; }, 1, "index into EVENT_KINDS");
  def_view(cls, "event_state", [](Solution& s) -> auto& { return s.events.state; }, 4,
           "(n, 4) state right after each reset");
  def_view(cls, "event_bit_mode", [](Solution& s) -> auto& { return s.events.bit_mode; }, 1,
           "bit mode after each event");
  def_view(cls, "event_contact", [](Solution& s) -> auto& { return s.events.contact; }, 1,
           "contact mode after each event");
  def_view(cls, "event_recovered", [](Solution& s) -> auto& { return s.events.recovered; }, 1,
           "1 where the event was found through a guard's extremum");
  def_view(cls, "event_phi", [](Solution& s) -> auto& { return s.events.phi; }, 16,
           "(n, 16) state-transition matrix after each event, row-major (Options.variational)");
  def_view(cls, "lyapunov_times", [](Solution& s) -> auto& { return s.lyapunov_times; }, 1,
           "times of the QR steps [s] (Options.lyapunov_interval)");
  def_view(cls, "lyapunov_trace", [](Solution& s) -> auto& { return s.lyapunov_trace; }, 4,
           "(n, 4) running Lyapunov exponents at lyapunov_times [1/s], in Q's column order (Options.lyapunov_interval)");
  cls.def_property_readonly("stats", [](const Solution& s) { return fields_dict(s.stats); },
                            "counters accumulated over all (re)initialisations, and the time per mode [s] (the "
                            "rows of Stats.fields())")
      .def_readonly("y_end", &Solution::y_end, "state at t_end")
      .def_property_readonly("bit_mode_end", [](const Solution& s) { return static_cast<int>(s.mode_end.bit); })
      .def_property_readonly("contact_end", [](const Solution& s) { return static_cast<int>(s.mode_end.contact); })
      .def_readonly("t_end", &Solution::t_end, "where the run ended [s]: t_requested, or where an early stop settled")
      .def_readonly("t_requested", &Solution::t_requested, "the end time asked for [s]")
      .def_readonly("complete", &Solution::complete, "whether the run reached t_requested")
      .def_property_readonly(
          "stop_reason", [](const Solution& s) { return enum_name(s.stop_reason); },
          "why the run ended: 'reached_t_end', or the early stop (one of STOP_REASONS)")
      .def_readonly("reintegrate_events", &Solution::reintegrate_events,
                    "whether event states were taken from real steps of the method (explicit pairs only)")
      .def_readonly("detect_grazing", &Solution::detect_grazing,
                    "whether each guard's extremum was tracked (located guards only)")
      .def_readonly("energy_end", &Solution::energy_end, "energy columns at t_end [J]")
      .def_readonly("phi_end", &Solution::phi_end, "state-transition matrix from 0 to t_end, row-major")
      .def_readonly("params", &Solution::params, "the parameters used")
      .def_readonly("options", &Solution::options, "the approximations used");

  py::tuple energy_columns(kEnergyColumns);
  for (int i = 0; i < kEnergyColumns; ++i) energy_columns[static_cast<std::size_t>(i)] = kEnergyColumnNames[i];
  m.attr("ENERGY_COLUMNS") = energy_columns;
  m.attr("EVENT_KINDS") = enum_names<EventKind>();
  m.attr("BIT_MODES") = enum_names<BitMode>();
  m.attr("STOP_REASONS") = enum_names<StopReason>();
  m.attr("STEPS_PER_SECOND") = kStepsPerSecond;
  m.attr("STEP_FLOOR") = kStepFloor;
  m.attr("MAX_SAMPLES") = kMaxSamples;
  m.attr("CANCEL_POLL_SECONDS") = kCancelPollSeconds;

  m.def("simulate", &simulate_binding, py::arg("params"), py::arg("options"), py::arg("t_end"), py::arg("y0"),
        py::arg("t_eval"), py::arg("cancel") = py::none(),
        "Integrate the hybrid system; the GIL is released while integrating, taken back briefly to honour "
        "signals (main thread) and cancel.is_set().");
  m.def("check_run", &check_run, py::arg("params"), py::arg("options"), py::arg("t_end"), py::arg("y0"),
        "Every check simulate makes before it integrates (ValueError as simulate raises it), without integrating.");
  m.def("sample_bytes", &sample_bytes, py::arg("n"), py::arg("options"),
        "The memory n samples take in a Solution with these options [bytes].");
  m.def("check_sample_count", &check_sample_count, py::arg("n"), py::arg("options"), py::arg("argument"),
        py::arg("how"), "Raise ValueError naming `argument` when n samples exceed options.max_samples.");
}

}  // namespace vibrodrill::python

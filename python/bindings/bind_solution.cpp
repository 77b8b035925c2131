// Results cross without copying: each array is a view on the Solution's own vectors, kept alive by the
// Python Solution object. simulate() converts its arguments with the GIL and integrates without it.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "binders.hpp"
#include "vibrodrill/integrator.hpp"

namespace py = pybind11;

namespace vibrodrill::python {
namespace {

template <class T>
py::array view(std::vector<T>& v, std::size_t cols, const py::object& owner) {
  const std::size_t rows = cols ? v.size() / cols : 0;
  if (cols == 1) return py::array_t<T>({rows}, {sizeof(T)}, v.data(), owner);
  return py::array_t<T>({rows, cols}, {cols * sizeof(T), sizeof(T)}, v.data(), owner);
}

py::dict stats_dict(const Stats& s) {
  py::dict d;
  d["steps"] = s.steps;
  d["rhs_evals"] = s.rhs_evals;
  d["jac_evals"] = s.jac_evals;
  d["root_evals"] = s.root_evals;
  d["nonlinear_iterations"] = s.nonlinear_iterations;
  d["nonlinear_convergence_failures"] = s.nonlinear_convergence_failures;
  d["error_test_failures"] = s.error_test_failures;
  d["linear_setups"] = s.linear_setups;
  d["reinits"] = s.reinits;
  d["events"] = s.events;
  d["recovered_events"] = s.recovered_events;
  d["extremum_roots"] = s.extremum_roots;
  d["root_restarts"] = s.root_restarts;
  d["grazing_saltations"] = s.grazing_saltations;
  d["time_stick"] = s.time_stick;
  d["time_slip_forward"] = s.time_slip_forward;
  d["time_slip_backward"] = s.time_slip_backward;
  d["time_touching"] = s.time_touching;
  return d;
}

// A read-only attribute that views one of the Solution's vectors as a numpy array (rows x cols, or 1-D).
template <class Get>
void def_view(py::class_<Solution>& cls, const char* name, Get get, std::size_t cols, const char* doc) {
  cls.def_property_readonly(
      name, [get, cols](py::object self) { return view(get(self.cast<Solution&>()), cols, self); }, doc);
}

}  // namespace

void bind_solution(py::module_& m) {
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
  cls.def_property_readonly("stats", [](const Solution& s) { return stats_dict(s.stats); },
                            "counters accumulated over all (re)initialisations, and the time per mode [s]")
      .def_readonly("y_end", &Solution::y_end, "state at t_end")
      .def_property_readonly("bit_mode_end", [](const Solution& s) { return static_cast<int>(s.mode_end.bit); })
      .def_property_readonly("contact_end", [](const Solution& s) { return static_cast<int>(s.mode_end.contact); })
      .def_readonly("t_end", &Solution::t_end, "[s]")
      .def_readonly("energy_end", &Solution::energy_end, "energy columns at t_end [J]")
      .def_readonly("phi_end", &Solution::phi_end, "state-transition matrix from 0 to t_end, row-major")
      .def_readonly("params", &Solution::params, "the parameters used")
      .def_readonly("options", &Solution::options, "the approximations used");

  m.attr("ENERGY_COLUMNS") = py::make_tuple("drive_work", "friction_dissipation", "damper_dissipation",
                                            "contact_dissipation", "external_work", "stored", "residual");
  m.attr("EVENT_KINDS") = py::make_tuple("stick", "slip", "reversal", "contact_on", "contact_off");
  m.attr("BIT_MODES") = py::make_tuple("stick", "slip_forward", "slip_backward");

  m.def("simulate", &simulate, py::arg("params"), py::arg("options"), py::arg("t_end"), py::arg("y0"),
        py::arg("t_eval"), py::call_guard<py::gil_scoped_release>(),
        "Integrate the hybrid system; the GIL is released while integrating.");
}

}  // namespace vibrodrill::python

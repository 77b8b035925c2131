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

}  // namespace

void bind_solution(py::module_& m) {
  py::class_<Solution>(m, "Solution")
      .def_property_readonly("t", [](py::object self) { return view(self.cast<Solution&>().t, 1, self); })
      .def_property_readonly("y", [](py::object self) { return view(self.cast<Solution&>().y, 4, self); })
      .def_property_readonly("x_abs", [](py::object self) { return view(self.cast<Solution&>().x_abs, 1, self); })
      .def_property_readonly("friction",
                             [](py::object self) { return view(self.cast<Solution&>().friction, 1, self); })
      .def_property_readonly("contact_force",
                             [](py::object self) { return view(self.cast<Solution&>().contact_force, 1, self); })
      .def_property_readonly("bit_mode",
                             [](py::object self) { return view(self.cast<Solution&>().bit_mode, 1, self); })
      .def_property_readonly("contact", [](py::object self) { return view(self.cast<Solution&>().contact, 1, self); })
      .def_property_readonly("energy",
                             [](py::object self) { return view(self.cast<Solution&>().energy, kEnergyColumns, self); })
      .def_property_readonly("event_t", [](py::object self) { return view(self.cast<Solution&>().events.t, 1, self); })
      .def_property_readonly("event_kind",
                             [](py::object self) { return view(self.cast<Solution&>().events.kind, 1, self); })
      .def_property_readonly("event_state",
                             [](py::object self) { return view(self.cast<Solution&>().events.state, 4, self); })
      .def_property_readonly("event_bit_mode",
                             [](py::object self) { return view(self.cast<Solution&>().events.bit_mode, 1, self); })
      .def_property_readonly("event_contact",
                             [](py::object self) { return view(self.cast<Solution&>().events.contact, 1, self); })
      .def_property_readonly("event_recovered",
                             [](py::object self) { return view(self.cast<Solution&>().events.recovered, 1, self); })
      .def_property_readonly("stats", [](const Solution& s) { return stats_dict(s.stats); })
      .def_readonly("y_end", &Solution::y_end)
      .def_property_readonly("bit_mode_end", [](const Solution& s) { return static_cast<int>(s.mode_end.bit); })
      .def_property_readonly("contact_end", [](const Solution& s) { return static_cast<int>(s.mode_end.contact); })
      .def_readonly("t_end", &Solution::t_end)
      .def_readonly("energy_end", &Solution::energy_end)
      .def_readonly("phi_end", &Solution::phi_end)
      .def_property_readonly("event_phi", [](py::object self) { return view(self.cast<Solution&>().events.phi, 16, self); })
      .def_readonly("params", &Solution::params)
      .def_readonly("options", &Solution::options);

  m.attr("ENERGY_COLUMNS") = py::make_tuple("drive_work", "friction_dissipation", "damper_dissipation",
                                            "contact_dissipation", "external_work", "stored", "residual");
  m.attr("EVENT_KINDS") = py::make_tuple("stick", "slip", "reversal", "contact_on", "contact_off");
  m.attr("BIT_MODES") = py::make_tuple("stick", "slip_forward", "slip_backward");

  m.def("simulate", &simulate, py::arg("params"), py::arg("options"), py::arg("t_end"), py::arg("y0"),
        py::arg("t_eval"), py::call_guard<py::gil_scoped_release>(),
        "Integrate the hybrid system; the GIL is released while integrating.");
}

}  // namespace vibrodrill::python

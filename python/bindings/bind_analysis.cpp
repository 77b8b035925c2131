#include <pybind11/stl.h>

#include "binders.hpp"
#include "vibrodrill/analysis.hpp"

namespace py = pybind11;

namespace vibrodrill::python {

void bind_analysis(py::module_& m) {
  py::class_<LinearAnalysis>(m, "LinearAnalysis")
      .def_readonly("omega1", &LinearAnalysis::omega1)
      .def_readonly("omega2", &LinearAnalysis::omega2)
      .def_readonly("ratio", &LinearAnalysis::ratio)
      .def_readonly("omega_bit_partial", &LinearAnalysis::omega_bit_partial)
      .def_readonly("undamped", &LinearAnalysis::undamped)
      .def_readonly("damped", &LinearAnalysis::damped)
      .def_readonly("damping_ratio", &LinearAnalysis::damping_ratio)
      .def_readonly("sliding_growth_rate", &LinearAnalysis::sliding_growth_rate)
      .def_readonly("sliding_frequency", &LinearAnalysis::sliding_frequency)
      .def_readonly("friction_slope", &LinearAnalysis::friction_slope);
  m.def("linear_analysis", &linear_analysis, py::arg("params"));
}

}  // namespace vibrodrill::python

#include <pybind11/stl.h>

#include "binders.hpp"
#include "vibrodrill/analysis.hpp"
#include "vibrodrill/model.hpp"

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
  m.def(
      "vector_field",
      [](const Params& p, const std::array<double, 4>& y, int bit_mode, bool touching) {
        if (bit_mode < 0 || bit_mode > 2)
          throw std::invalid_argument("bit_mode = " + std::to_string(bit_mode) + " is out of range: must be 0, 1 or 2");
        const Model model(p);
        std::array<double, 4> f{};
        model.rhs(y.data(), Mode{static_cast<BitMode>(bit_mode), touching ? ContactMode::Touching : ContactMode::Free},
                  f.data());
        return f;
      },
      py::arg("params"), py::arg("y"), py::arg("bit_mode"), py::arg("touching"),
      "dy/dt of eqs 2-6 in one discrete mode (switched friction).");
}

}  // namespace vibrodrill::python

#include <pybind11/stl.h>

#include "binders.hpp"
#include "fields_binder.hpp"
#include "vibrodrill/analysis.hpp"
#include "vibrodrill/model.hpp"

namespace py = pybind11;

namespace vibrodrill::python {

void bind_analysis(py::module_& m) {
  py::class_<LinearAnalysis> analysis(m, "LinearAnalysis", "Linear eigen-analysis of the no-impact system (eq 5).");
  def_fields<LinearAnalysis, false>(analysis);
  m.def("linear_analysis", &linear_analysis, py::arg("params"),
        "Natural frequencies of eq 5 and the linearisation about steady sliding (Eigen).");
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
  m.def(
      "jacobian",
      [](const Params& p, const std::array<double, 4>& y, int bit_mode, bool touching, Friction friction,
         double epsilon) {
        if (bit_mode < 0 || bit_mode > 2)
          throw std::invalid_argument("bit_mode = " + std::to_string(bit_mode) + " is out of range: must be 0, 1 or 2");
        const Model model(p, friction, epsilon);
        std::array<double, 16> J{};
        model.jacobian(y.data(), Mode{static_cast<BitMode>(bit_mode), touching ? ContactMode::Touching : ContactMode::Free},
                       J.data());
        return J;
      },
      py::arg("params"), py::arg("y"), py::arg("bit_mode"), py::arg("touching"), py::arg("friction"),
      py::arg("epsilon"),
      "d(dy/dt)/dy of eqs 2-6 in one discrete mode and friction formulation, row-major 4 x 4 (the integrator's "
      "analytic Jacobian): its eigenvalues decide how stiff a scene is.");
}

}  // namespace vibrodrill::python

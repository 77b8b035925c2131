#include <pybind11/stl.h>

#include <stdexcept>
#include <string>

#include "binders.hpp"
#include "fields_binder.hpp"
#include "vibrodrill/analysis.hpp"
#include "vibrodrill/model.hpp"

namespace py = pybind11;

namespace vibrodrill::python {
namespace {

// The discrete mode of a bit-mode code (one of EnumTable<BitMode>'s values) and a contact flag.
Mode mode_of(int bit_mode, bool touching) {
  const auto& values = EnumTable<BitMode>::values;
  if (bit_mode < 0 || bit_mode >= static_cast<int>(values.size())) {
    std::string codes;
    for (std::size_t i = 0; i < values.size(); ++i)
      codes += (i == 0 ? "" : i + 1 == values.size() ? " or " : ", ") + std::to_string(i);
    throw std::invalid_argument("bit_mode = " + std::to_string(bit_mode) + " is out of range: must be " + codes);
  }
  return Mode{static_cast<BitMode>(bit_mode), touching ? ContactMode::Touching : ContactMode::Free};
}

}  // namespace

void bind_analysis(py::module_& m) {
  py::class_<LinearAnalysis> analysis(m, "LinearAnalysis", "Linear eigen-analysis of the no-impact system (eq 5).");
  def_fields<LinearAnalysis, false>(analysis);
  m.def("linear_analysis", &linear_analysis, py::arg("params"),
        "Natural frequencies of eq 5 and the linearisation about steady sliding (Eigen).");
  m.def(
      "vector_field",
      [](const Params& p, const std::array<double, 4>& y, int bit_mode, bool touching) {
        const Mode mode = mode_of(bit_mode, touching);
        const Model model(p);
        std::array<double, 4> f{};
        model.rhs(y.data(), mode, f.data());
        return f;
      },
      py::arg("params"), py::arg("y"), py::arg("bit_mode"), py::arg("touching"),
      "dy/dt of eqs 2-6 in one discrete mode (switched friction).");
  m.def(
      "jacobian",
      [](const Params& p, const std::array<double, 4>& y, int bit_mode, bool touching, Friction friction,
         double epsilon) {
        const Mode mode = mode_of(bit_mode, touching);
        const Model model(p, friction, epsilon);
        std::array<double, 16> J{};
        model.jacobian(y.data(), mode, J.data());
        return J;
      },
      py::arg("params"), py::arg("y"), py::arg("bit_mode"), py::arg("touching"), py::arg("friction"),
      py::arg("epsilon"),
      "d(dy/dt)/dy of eqs 2-6 in one discrete mode and friction formulation, row-major 4 x 4 (the integrator's "
      "analytic Jacobian): its eigenvalues decide how stiff a scene is.");
}

}  // namespace vibrodrill::python

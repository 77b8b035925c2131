// Plain structs of scalars, bound from their field tables; validation lives in C++
// (std::invalid_argument -> ValueError).
#include "binders.hpp"
#include "fields_binder.hpp"
#include "vibrodrill/params.hpp"

namespace py = pybind11;

namespace vibrodrill::python {

void bind_params(py::module_& m) {
  bind_enum<AddedFriction>(m, "Reading of eq 4: the blow adds to the normal force, or pushes the bit (as printed).");
  bind_enum<Method>(m, "Integration method: CVODE BDF / Adams, ARKODE Dormand-Prince 5(4) / Verner 6(5) / Fehlberg 7(8).");
  bind_enum<Friction>(m, "Formulation of eq 3's dry friction: switched modes, tanh-regularised, or plain sign.");
  bind_enum<EventLocation>(m, "Where guards are checked: root finding, or the signs at step ends only.");

  py::class_<Params> params(m, "Params", "Physical parameters of eqs 1-6, SI units (the paper's case by default).");
  params.def(py::init<>());
  def_fields<Params, true>(params);
  params.def("validate", &Params::validate, "Raise ValueError naming a field out of its range.")
      .def("static_friction", &Params::static_friction, "f_st = mu m1 g [N] (eq 3).");

  py::class_<Options> options(m, "Options", "Everything that controls one integration.");
  options.def(py::init<>());
  def_fields<Options, true>(options);
  options.def("validate", &Options::validate, "Raise ValueError naming a field out of range (with combinations).");
}

}  // namespace vibrodrill::python

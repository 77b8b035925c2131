// Plain structs of scalars; validation lives in C++ (std::invalid_argument -> ValueError).
#include "binders.hpp"
#include "vibrodrill/params.hpp"

namespace py = pybind11;

namespace vibrodrill::python {

void bind_params(py::module_& m) {
  py::enum_<AddedFriction>(m, "AddedFriction")
      .value("NormalForce", AddedFriction::NormalForce)
      .value("Literal", AddedFriction::Literal);
  py::enum_<Method>(m, "Method")
      .value("Bdf", Method::Bdf)
      .value("Adams", Method::Adams)
      .value("DormandPrince", Method::DormandPrince)
      .value("Verner", Method::Verner);
  py::enum_<Friction>(m, "Friction")
      .value("Switched", Friction::Switched)
      .value("Regularised", Friction::Regularised)
      .value("Sign", Friction::Sign);
  py::enum_<EventLocation>(m, "EventLocation")
      .value("Roots", EventLocation::Roots)
      .value("StepEnd", EventLocation::StepEnd);

  py::class_<Params>(m, "Params")
      .def(py::init<>())
      .def_readwrite("m1", &Params::m1)
      .def_readwrite("m2", &Params::m2)
      .def_readwrite("k1", &Params::k1)
      .def_readwrite("k2", &Params::k2)
      .def_readwrite("c2", &Params::c2)
      .def_readwrite("v", &Params::v)
      .def_readwrite("mu", &Params::mu)
      .def_readwrite("g", &Params::g)
      .def_readwrite("v_cr", &Params::v_cr)
      .def_readwrite("gap", &Params::gap)
      .def_readwrite("k0", &Params::k0)
      .def_readwrite("c0", &Params::c0)
      .def_readwrite("impact", &Params::impact)
      .def_readwrite("added_friction", &Params::added_friction)
      .def("validate", &Params::validate)
      .def("static_friction", &Params::static_friction);

  py::class_<Options>(m, "Options")
      .def(py::init<>())
      .def_readwrite("method", &Options::method)
      .def_readwrite("rtol", &Options::rtol)
      .def_readwrite("atol", &Options::atol)
      .def_readwrite("max_step", &Options::max_step)
      .def_readwrite("max_steps", &Options::max_steps)
      .def_readwrite("max_events", &Options::max_events)
      .def_readwrite("zeno_events", &Options::zeno_events)
      .def_readwrite("zeno_dt", &Options::zeno_dt)
      .def_readwrite("detect_grazing", &Options::detect_grazing)
      .def_readwrite("energy", &Options::energy)
      .def_readwrite("variational", &Options::variational)
      .def_readwrite("friction", &Options::friction)
      .def_readwrite("epsilon", &Options::epsilon)
      .def_readwrite("event_location", &Options::event_location)
      .def_readwrite("fixed_step", &Options::fixed_step)
      .def("validate", &Options::validate);
}

}  // namespace vibrodrill::python

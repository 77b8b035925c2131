// vibrodrill._core: the private extension. The Python package vibrodrill is the API.
#include "binders.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "vibrodrill C++ core: hybrid stick-slip / vibro-impact integrator (private; use the vibrodrill package)";
  m.attr("__version__") = VIBRODRILL_VERSION;  // from python/vibrodrill/_version.py, through CMake
  vibrodrill::python::bind_errors(m);    // IntegrationError, SolverError, ZenoError, BudgetError
  vibrodrill::python::bind_fields(m);    // Field: a row of a struct's fields() table
  vibrodrill::python::bind_params(m);    // Params, Options, AddedFriction, Method, Friction, EventLocation
  vibrodrill::python::bind_solution(m);  // Solution and simulate() (GIL released while integrating)
  vibrodrill::python::bind_analysis(m);  // linear_analysis()
}

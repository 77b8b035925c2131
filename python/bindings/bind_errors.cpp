// Typed C++ stops become Python exceptions carrying t, mode (and call, flag for SolverError) and `solution`, the
// partial Solution up to the last settled time (vibrodrill.core.simulation turns it into `result`).
#include <Python.h>

#include "binders.hpp"
#include "vibrodrill/errors.hpp"
#include "vibrodrill/solution.hpp"

namespace py = pybind11;

namespace vibrodrill::python {
namespace {

// The Python types, made once by bind_errors (module-lifetime statics, as pybind11's own exceptions are).
PyObject* integration_error_type = nullptr;
PyObject* solver_error_type = nullptr;
PyObject* zeno_error_type = nullptr;
PyObject* budget_error_type = nullptr;
PyObject* interrupted_type = nullptr;

PyObject* type_of(const RunStopped& e) {
  switch (e.reason()) {
    case StopReason::Interrupted: return interrupted_type;
    case StopReason::SolverFailure: return solver_error_type;
    case StopReason::Zeno: return zeno_error_type;
    case StopReason::Budget: return budget_error_type;
    case StopReason::ReachedEnd: break;  // not a stop: never thrown
  }
  return integration_error_type;
}

}  // namespace

void raise_stopped(const RunStopped& e, const py::object& cause) {
  py::object type = py::reinterpret_borrow<py::object>(type_of(e));
  py::object exc = type(e.what());
  exc.attr("t") = e.t();
  exc.attr("mode") = e.mode();
  if (auto* s = dynamic_cast<const SolverError*>(&e)) {
    exc.attr("call") = s->call();
    exc.attr("flag") = s->flag();
  }
  // The partial Solution's arrays move into the Python object (no copy): the exception is the only owner left.
  exc.attr("solution") = e.partial() ? py::cast(std::move(*e.partial())) : py::none();
  if (cause) PyException_SetCause(exc.ptr(), cause.inc_ref().ptr());  // steals the new reference
  PyErr_SetObject(type.ptr(), exc.ptr());
}

void bind_errors(py::module_& m) {
  static py::exception<IntegrationError> base(m, "IntegrationError", PyExc_RuntimeError);
  static py::exception<SolverError> solver(m, "SolverError", base.ptr());
  static py::exception<ZenoError> zeno(m, "ZenoError", base.ptr());
  static py::exception<BudgetError> budget(m, "BudgetError", base.ptr());
  // Not an IntegrationError: code that records failed runs (a sweep's points) must not swallow a Ctrl-C.
  static py::exception<Interrupted> interrupted(m, "Interrupted", PyExc_KeyboardInterrupt);
  integration_error_type = base.ptr(), solver_error_type = solver.ptr(), zeno_error_type = zeno.ptr();
  budget_error_type = budget.ptr(), interrupted_type = interrupted.ptr();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const RunStopped& e) {
      raise_stopped(e, py::object());
    }
  });
}

}  // namespace vibrodrill::python

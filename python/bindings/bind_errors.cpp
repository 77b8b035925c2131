// Typed C++ errors become Python exceptions carrying t, mode (and call, flag for SolverError).
#include <Python.h>

#include "binders.hpp"
#include "vibrodrill/errors.hpp"

namespace py = pybind11;

namespace vibrodrill::python {

void bind_errors(py::module_& m) {
  static py::exception<IntegrationError> base(m, "IntegrationError", PyExc_RuntimeError);
  static py::exception<SolverError> solver(m, "SolverError", base.ptr());
  static py::exception<ZenoError> zeno(m, "ZenoError", base.ptr());
  static py::exception<BudgetError> budget(m, "BudgetError", base.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    auto raise = [](const py::object& type, const IntegrationError& e) {
      py::object exc = type(e.what());
      exc.attr("t") = e.t();
      exc.attr("mode") = e.mode();
      if (auto* s = dynamic_cast<const SolverError*>(&e)) {
        exc.attr("call") = s->call();
        exc.attr("flag") = s->flag();
      }
      PyErr_SetObject(type.ptr(), exc.ptr());
    };
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SolverError& e) {
      raise(solver, e);
    } catch (const ZenoError& e) {
      raise(zeno, e);
    } catch (const BudgetError& e) {
      raise(budget, e);
    } catch (const IntegrationError& e) {
      raise(base, e);
    }
  });
}

}  // namespace vibrodrill::python

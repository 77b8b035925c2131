#pragma once
// One small binder per concept; module.cpp is the table of contents.
#include <pybind11/pybind11.h>

#include "vibrodrill/errors.hpp"

namespace vibrodrill::python {
void bind_errors(pybind11::module_& m);
void bind_fields(pybind11::module_& m);
void bind_params(pybind11::module_& m);
void bind_solution(pybind11::module_& m);
void bind_analysis(pybind11::module_& m);

/// Set the Python exception of an early stop (IntegrationError's subclasses, Interrupted) with its t, mode, call,
/// flag and `solution` (the partial Solution, moved out of the C++ exception), caused by `cause` when given.
void raise_stopped(const RunStopped& e, const pybind11::object& cause);
}  // namespace vibrodrill::python

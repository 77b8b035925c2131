#pragma once
// One small binder per concept; module.cpp is the table of contents.
#include <pybind11/pybind11.h>

namespace vibrodrill::python {
void bind_errors(pybind11::module_& m);
void bind_fields(pybind11::module_& m);
void bind_params(pybind11::module_& m);
void bind_solution(pybind11::module_& m);
void bind_analysis(pybind11::module_& m);
}  // namespace vibrodrill::python

// The field tables as Python sees them: _core.Field, one row of a struct's fields() table.
#include <optional>
#include <string>

#include "binders.hpp"
#include "fields_binder.hpp"

namespace py = pybind11;

namespace vibrodrill::python {

std::string field_doc(const FieldInfo& f, bool with_range) {
  std::string doc = f.doc;
  if (*f.unit != '\0') doc += std::string(" [") + f.unit + "]";
  if (!with_range) return doc;
  const std::string range = f.range_text();
  if (!range.empty()) doc += "; " + range;
  if (f.range.zero_means != nullptr) doc += std::string(", or 0 (") + f.range.zero_means + ")";
  return doc;
}

void bind_fields(py::module_& m) {
  using F = FieldInfo;
  auto optional_text = [](const char* s) { return s ? std::optional<std::string>(s) : std::nullopt; };
  py::class_<F>(m, "Field", "One row of a field table: what validate(), the bindings and the Python layer read.")
      .def_property_readonly("name", [](const F& f) { return std::string(f.name); })
      .def_property_readonly("kind", [](const F& f) { return std::string(field_kind_name(f.kind)); },
                             "'real', 'count', 'flag' or 'choice'")
      .def_property_readonly("unit", [](const F& f) { return std::string(f.unit); }, "SI unit ('-': none)")
      .def_property_readonly("doc", [](const F& f) { return std::string(f.doc); })
      .def_property_readonly(
          "lower", [](const F& f) { return f.range.bounded ? std::optional<double>(f.range.lower) : std::nullopt; },
          "lower bound of a real or a count (None: unbounded)")
      .def_property_readonly("inclusive", [](const F& f) { return f.range.inclusive; },
                             "whether the lower bound itself is valid")
      .def_property_readonly("zero_means", [=](const F& f) { return optional_text(f.range.zero_means); },
                             "what 0 stands for when a field may be left unset (Python's None), else None")
      .def_property_readonly("choice", [=](const F& f) { return optional_text(f.choice); },
                             "the name of the enumeration of a choice, else None")
      .def_property_readonly("size", [](const F& f) { return f.size; }, "how many values (> 1 for an array)")
      .def_property_readonly("range", [](const F& f) { return f.range_text(); }, "the valid range, as messages say it")
      .def("check", &F::check, py::arg("value"),
           "Raise ValueError naming the field when a value given to it is out of its range.")
      .def("__repr__", [](const F& f) { return std::string("<Field ") + f.name + ": " + field_doc(f) + ">"; });
}

}  // namespace vibrodrill::python

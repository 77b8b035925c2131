#pragma once
// One generic binder per kind of thing, called once per type (the way boost-histogram's register_storage.cpp
// binds its storages): the C++ field and enum tables say what to bind, so no binder lists a field by hand.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "vibrodrill/fields.hpp"

namespace vibrodrill::python {

/// The docstring of a field: "bit mass [kg]; must be finite and > 0" (the range only for inputs).
std::string field_doc(const FieldInfo& f, bool with_range = true);

/// A py::enum_ with the enumerators of EnumTable<E>.
template <class E>
void bind_enum(pybind11::module_& m, const char* doc) {
  pybind11::enum_<E> e(m, EnumTable<E>::name, doc);
  for (const auto& v : EnumTable<E>::values) e.value(v.name, v.value);
}

/// The names of EnumTable<E> as a tuple that a value indexes: the tuples of the result codes (EVENT_KINDS...).
template <class E>
pybind11::tuple enum_names() {
  static_assert(enum_is_dense<E>(), "the values of the enumeration must run 0, 1, ... to index its names");
  const auto& values = EnumTable<E>::values;
  pybind11::tuple names(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) names[i] = values[i].name;
  return names;
}

/// The fields of FieldTable<S> of one value as a dict, in the table's order (a result's counters).
template <class S>
pybind11::dict fields_dict(const S& s) {
  pybind11::dict d;
  for_each_field<S>([&](const auto& row) { d[row.info.name] = s.*(row.member); });
  return d;
}

/// Each field of FieldTable<S> as an attribute with its docstring (writable for the input structs, read-only
/// for results), and the table itself as the static method fields().
template <class S, bool Writable, class Class>
void def_fields(Class& cls) {
  for_each_field<S>([&](const auto& row) {
    const std::string doc = field_doc(row.info, Writable);
    if constexpr (Writable)
      cls.def_readwrite(row.info.name, row.member, doc.c_str());
    else
      cls.def_readonly(row.info.name, row.member, doc.c_str());
  });
  cls.def_static("fields", &field_infos<S>, "The field table: name, kind, unit, doc and valid range of each field.");
}

}  // namespace vibrodrill::python

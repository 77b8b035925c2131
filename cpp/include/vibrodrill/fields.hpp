#pragma once
/// Field tables: each struct of scalars lists its fields once (name, member, unit, doc, valid range) in a
/// FieldTable specialisation beside its definition. validate(), the Python bindings (one generic binder) and the
/// Python package (through `fields()`) all read that one table, so a new field is added in one place.
#include <array>
#include <cstddef>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

namespace vibrodrill {

/// What a field holds; the Python side converts its arguments strictly into this type.
enum class FieldKind : int {
  Real = 0,    ///< double: finite, within its range
  Count = 1,   ///< long: an integer, within its range
  Flag = 2,    ///< bool
  Choice = 3,  ///< an enumeration with an EnumTable
};

/// "real", "count", "flag" or "choice".
const char* field_kind_name(FieldKind k);

/// The valid range of a Real or Count field: above `lower` (or at it, when inclusive). Real fields must also be
/// finite. A field with `zero_means` takes 0 as "not set" (an unbounded step, an adaptive step...): 0 is valid
/// in the struct whatever the bound, while a value that is set must lie in the range.
struct Range {
  bool bounded = false;
  double lower = 0.0;
  bool inclusive = false;
  const char* zero_means = nullptr;
};
/// > 0.
inline constexpr Range positive{true, 0.0, false, nullptr};
/// >= 0.
inline constexpr Range nonnegative{true, 0.0, true, nullptr};
/// >= n.
constexpr Range at_least(double n) { return Range{true, n, true, nullptr}; }
/// > 0 when set; 0 means `meaning` (for example "unbounded").
constexpr Range positive_or_zero_for(const char* meaning) { return Range{true, 0.0, false, meaning}; }
/// >= n when set; 0 means `meaning` (for example "scaled with the run").
constexpr Range at_least_or_zero_for(double n, const char* meaning) { return Range{true, n, true, meaning}; }

/// Formats a double the way Python's repr() does ("-1.0", "1e-05", "1e+30", "nan"), so that the core's messages
/// read the same as the Python layer's and the values in them round-trip.
std::string format_real(double v);

/// Throws std::invalid_argument "<name> = <value> is out of range: <range>", the one form of every message.
[[noreturn]] void reject(const char* name, const std::string& value, const std::string& range);

/// The type-independent description of one field, as `fields()` exports it to Python.
struct FieldInfo {
  const char* name;
  const char* unit;    ///< SI unit; "-" for a dimensionless real; "" for counts, flags and choices
  const char* doc;     ///< one line, with the paper's equation where there is one
  FieldKind kind;
  Range range;
  const char* choice;  ///< Choice: the enumeration's name (its EnumTable<E>::name); else nullptr
  int size;            ///< how many values: 1, or N for a std::array<double, N> of a result struct

  /// "must be finite and > 0" (a set value's range; "" for flags and choices).
  std::string range_text() const;
  /// Throws std::invalid_argument naming the field when a value given to it (so not "unset") is out of range.
  void check(double value) const;
  /// The check validate() makes of a stored value: check(), except that 0 is valid when zero_means is set.
  void check_stored(double value) const;
};

/// One field: its description and the member it describes.
template <class S, class T>
struct Field {
  FieldInfo info;
  T S::*member;
};

/// The names of an enumeration, specialised beside each enum: `name` and `values` (an array of Enumerator). An
/// option's enumerators are named as Python's enum members (Method.Bdf); a result's codes (EventKind, BitMode,
/// StopReason) as the result names them ("slip_forward"), and their values run 0, 1, ... in order
/// (enum_is_dense), so that a code indexes the tuple of names the bindings export.
template <class E>
struct EnumTable;

template <class E>
struct Enumerator {
  E value;
  const char* name;
};

namespace detail {
template <class T>
struct array_size : std::integral_constant<int, 1> {};
template <std::size_t N>
struct array_size<std::array<double, N>> : std::integral_constant<int, static_cast<int>(N)> {};

template <class T>
constexpr FieldKind kind_of() {
  if constexpr (std::is_same_v<T, bool>)
    return FieldKind::Flag;
  else if constexpr (std::is_enum_v<T>)
    return FieldKind::Choice;
  else if constexpr (std::is_integral_v<T>)
    return FieldKind::Count;
  else
    return FieldKind::Real;
}
template <class T>
constexpr const char* choice_of() {
  if constexpr (std::is_enum_v<T>)
    return EnumTable<T>::name;
  else
    return nullptr;
}
}  // namespace detail

/// A row of a field table; the kind follows from the member's type.
template <class S, class T>
constexpr Field<S, T> field(const char* name, T S::*member, const char* unit, const char* doc, Range range = {}) {
  constexpr int size = detail::array_size<T>::value;
  static_assert(std::is_same_v<T, double> || std::is_same_v<T, long> || std::is_same_v<T, bool> ||
                    std::is_enum_v<T> || size > 1,
                "a table field is a double, a long, a bool, an enumeration or (in a result) a std::array<double, N>");
  return Field<S, T>{FieldInfo{name, unit, doc, detail::kind_of<T>(), range, detail::choice_of<T>(), size}, member};
}

/// The field table of a struct S: `static constexpr auto fields = std::make_tuple(field(...), ...);`, in the
/// struct's declaration order.
template <class S>
struct FieldTable;

/// Calls f(field) for each row of S's table, in order.
template <class S, class F>
void for_each_field(F&& f) {
  std::apply([&](const auto&... row) { (f(row), ...); }, FieldTable<S>::fields);
}

/// The descriptions of S's fields, in order.
template <class S>
std::vector<FieldInfo> field_infos() {
  std::vector<FieldInfo> out;
  for_each_field<S>([&](const auto& row) { out.push_back(row.info); });
  return out;
}

/// Whether EnumTable<E> lists the values 0, 1, ..., n - 1 in order: then a value indexes the table's names.
template <class E>
constexpr bool enum_is_dense() {
  const auto& values = EnumTable<E>::values;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (static_cast<std::size_t>(values[i].value) != i) return false;
  return true;
}

/// The enumerator's name in EnumTable<E>, or nullptr when e is none of its values (a value cast from an int).
template <class E>
constexpr const char* enum_label(E e) {
  for (const auto& v : EnumTable<E>::values)
    if (v.value == e) return v.name;
  return nullptr;
}

/// "Bdf (0), Adams (1), DormandPrince (2), Verner (3) or Fehlberg (4)".
template <class E>
std::string enum_choices() {
  std::string out;
  const auto& values = EnumTable<E>::values;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += i + 1 == values.size() ? " or " : ", ";
    out += std::string(values[i].name) + " (" + std::to_string(static_cast<int>(values[i].value)) + ")";
  }
  return out;
}

/// The enumerator's name, or its number when it has none (a value cast from an int).
template <class E>
std::string enum_name(E e) {
  const char* label = enum_label(e);
  return label ? std::string(label) : std::to_string(static_cast<int>(e));
}

/// Checks every field of s against its table row: ranges of reals and counts, known enumerators.
template <class S>
void check_fields(const S& s) {
  for_each_field<S>([&](const auto& row) {
    using T = std::decay_t<decltype(s.*(row.member))>;
    const T& value = s.*(row.member);
    if constexpr (std::is_enum_v<T>) {
      if (enum_label(value)) return;
      reject(row.info.name, enum_name(value), "must be " + enum_choices<T>());
    } else if constexpr (std::is_same_v<T, double> || std::is_same_v<T, long>) {
      row.info.check_stored(static_cast<double>(value));
    }
  });
}

}  // namespace vibrodrill

#include "vibrodrill/fields.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace vibrodrill {
namespace {

// Shortest text that reads back as the same double, as std::to_chars picks it ("0", "1e-15", "2.5").
std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string format_value(const FieldInfo& f, double value) {
  if (f.kind == FieldKind::Count && std::isfinite(value)) return std::to_string(static_cast<long long>(value));
  return format_real(value);
}

bool within(const FieldInfo& f, double value) {
  if (f.kind == FieldKind::Flag || f.kind == FieldKind::Choice) return true;
  const bool above = !f.range.bounded || (f.range.inclusive ? value >= f.range.lower : value > f.range.lower);
  return std::isfinite(value) && above;
}

}  // namespace

const char* field_kind_name(FieldKind k) {
  switch (k) {
    case FieldKind::Real:
      return "real";
    case FieldKind::Count:
      return "count";
    case FieldKind::Flag:
      return "flag";
    case FieldKind::Choice:
      return "choice";
  }
  return "?";
}

std::string format_real(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // The shortest round-trip digits in scientific form, "d.ddde+XX", laid out by Python's repr rule: positional
  // for decimal exponents in [-4, 16), with at least one digit after the point; otherwise scientific.
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  const std::string s(buf, r.ptr);
  const std::size_t e = s.find('e');
  const int exponent = std::atoi(s.c_str() + e + 1);
  const bool negative = s[0] == '-';
  std::string digits;
  for (std::size_t i = negative ? 1 : 0; i < e; ++i)
    if (s[i] != '.') digits += s[i];
  std::string out;
  if (exponent >= -4 && exponent < 16) {
    if (exponent < 0) {
      out = "0." + std::string(static_cast<std::size_t>(-exponent - 1), '0') + digits;
    } else {
      const std::size_t point = static_cast<std::size_t>(exponent) + 1;
      if (digits.size() <= point)
        out = digits + std::string(point - digits.size(), '0') + ".0";
      else
        out = digits.substr(0, point) + "." + digits.substr(point);
    }
  } else {
    out = digits.substr(0, 1);
    if (digits.size() > 1) out += "." + digits.substr(1);
    char tail[16];
    std::snprintf(tail, sizeof tail, "e%c%02d", exponent < 0 ? '-' : '+', std::abs(exponent));
    out += tail;
  }
  return negative ? "-" + out : out;
}

void reject(const char* name, const std::string& value, const std::string& range) {
  throw std::invalid_argument(std::string(name) + " = " + value + " is out of range: " + range);
}

std::string FieldInfo::range_text() const {
  if (kind == FieldKind::Flag || kind == FieldKind::Choice || !range.bounded) {
    return kind == FieldKind::Real ? "must be finite" : "";
  }
  const std::string bound = std::string(range.inclusive ? ">= " : "> ") + shortest(range.lower);
  return kind == FieldKind::Real ? "must be finite and " + bound : "must be " + bound;
}

void FieldInfo::check(double value) const {
  if (!within(*this, value)) reject(name, format_value(*this, value), range_text());
}

void FieldInfo::check_stored(double value) const {
  if (range.zero_means == nullptr) return check(value);
  if (value != 0.0 && !within(*this, value))
    reject(name, format_value(*this, value), range_text() + ", or 0 (" + range.zero_means + ")");
}

}  // namespace vibrodrill

#pragma once
// Small helpers over a Solution shared by the C++ tests and benchmarks.
#include <cstdint>
#include <vector>

#include "vibrodrill/solution.hpp"

namespace vibrodrill::reference {

/// Times [s] of the events of one kind, in order.
inline std::vector<double> events_of(const Solution& s, EventKind k) {
  std::vector<double> t;
  for (std::size_t i = 0; i < s.events.size(); ++i)
    if (s.events.kind[i] == static_cast<std::int8_t>(k)) t.push_back(s.events.t[i]);
  return t;
}

}  // namespace vibrodrill::reference

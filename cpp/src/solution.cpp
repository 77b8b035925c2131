#include "vibrodrill/solution.hpp"

namespace vibrodrill {

const char* event_kind_name(EventKind k) {
  const char* name = enum_label(k);
  return name ? name : "unknown";
}

}  // namespace vibrodrill

#include "vibrodrill/solution.hpp"

namespace vibrodrill {

const char* event_kind_name(EventKind k) {
  switch (k) {
    case EventKind::Stick: return "stick";
    case EventKind::Slip: return "slip";
    case EventKind::Reversal: return "reversal";
    case EventKind::ContactOn: return "contact_on";
    case EventKind::ContactOff: return "contact_off";
  }
  return "unknown";
}

}  // namespace vibrodrill

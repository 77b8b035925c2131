#include "vibrodrill/params.hpp"

namespace vibrodrill {

// Every rule is a range of one field: the table holds them all.
void Params::validate() const { check_fields(*this); }

}  // namespace vibrodrill

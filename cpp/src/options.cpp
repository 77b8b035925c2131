#include <string>

#include "vibrodrill/options.hpp"

namespace vibrodrill {

void Options::validate() const {
  check_fields(*this);  // the range of each field (FieldTable<Options>)
  if (rtol < 1e-15) reject("rtol", format_real(rtol), "must be >= 1e-15 (below double precision)");
  // Combinations of fields.
  if (friction == Friction::Regularised && !(epsilon > 0.0))
    reject("epsilon", format_real(epsilon),
           "must be > 0 with friction Regularised (the width of tanh(x'/epsilon) [m/s])");
  if (friction != Friction::Regularised && epsilon != 0.0)
    reject("epsilon", format_real(epsilon), "must be 0 unless friction is Regularised");
  if (variational && (friction != Friction::Switched || event_location != EventLocation::Roots))
    reject("variational", "True",
           "needs friction Switched and event_location Roots (saltation at located events)");
  if (fixed_step > 0.0 && !is_explicit(method))
    reject("fixed_step", format_real(fixed_step),
           "must be 0 with Bdf or Adams (a fixed step needs DormandPrince or Verner)");
  if (friction == Friction::Sign && !(fixed_step > 0.0))
    reject("fixed_step", format_real(fixed_step),
           "must be > 0 with friction Sign (no event location: only a fixed step)");
  if (friction == Friction::Sign && event_location != EventLocation::Roots)
    reject("event_location", enum_name(event_location),
           "must be Roots (0) with friction Sign (which has no guards to check at step ends)");
}

}  // namespace vibrodrill

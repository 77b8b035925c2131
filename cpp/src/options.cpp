#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "vibrodrill/options.hpp"

namespace vibrodrill {

void Options::validate() const {
  check_fields(*this);  // the range of each field (FieldTable<Options>)
  if (rtol < kRtolMin) reject("rtol", format_real(rtol), "must be >= 1e-15 (below double precision)");
  // Measured on the paper's case (2 s with two blows, against rtol 1e-12): at rtol 1e-3 the state errs by up to
  // 11 % (BDF), at 1e-2 by up to 87 %, at 3e-2 the event sequence is wrong, and at 1 the answer is off by 90 %:
  // above 1e-3 nothing is controlled any more.
  if (rtol > kRtolMax)
    reject("rtol", format_real(rtol),
           "must be <= 0.001 (above it the error control no longer holds the answer: at rtol = 1e-2 the state "
           "was wrong by 87 % after 2 s, at 1 by 90 %)");
  if (atol < kAtolMin)
    reject("atol", format_real(atol),
           "must be >= 1e-30 (m, m/s; smaller is no tighter in double precision, and near 1e-160 the error "
           "weights 1/atol overflow the solver's norm)");
  if (atol > kAtolMax)
    reject("atol", format_real(atol),
           "must be <= 0.001 (m, m/s: the motion's own scale, the default gap being 0.03 m; at atol = 1e300 "
           "an explicit pair returned x1 = -1.8e64 m)");
  // Combinations of fields.
  if (friction == Friction::Regularised && !(epsilon > 0.0))
    reject("epsilon", format_real(epsilon),
           "must be > 0 with friction Regularised (the width of tanh(x'/epsilon) [m/s])");
  if (friction != Friction::Regularised && epsilon != 0.0)
    reject("epsilon", format_real(epsilon), "must be 0 unless friction is Regularised");
  if (variational && (friction != Friction::Switched || event_location != EventLocation::Roots))
    reject("variational", "True",
           "needs friction Switched and event_location Roots (saltation at located events)");
  if (lyapunov_interval > 0.0 && !variational)
    reject("lyapunov_interval", format_real(lyapunov_interval),
           "must be 0 unless variational is True (the exponents come from the variational equations)");
  if (fixed_step > 0.0 && !is_explicit(method))
    reject("fixed_step", format_real(fixed_step),
           "must be 0 with Bdf or Adams (a fixed step needs DormandPrince, Verner or Fehlberg)");
  if (friction == Friction::Sign && !(fixed_step > 0.0))
    reject("fixed_step", format_real(fixed_step),
           "must be > 0 with friction Sign (no event location: only a fixed step)");
  if (friction == Friction::Sign && event_location != EventLocation::Roots)
    reject("event_location", enum_name(event_location),
           "must be Roots (0) with friction Sign (which has no guards to check at step ends)");
}

long Options::step_budget(double t_end) const {
  if (max_steps > 0) return max_steps;
  const double scaled = std::ceil(static_cast<double>(kStepsPerSecond) * t_end);
  // 2^63 is the first double above the largest long: anything at or above it saturates.
  if (!(scaled < 9.223372036854775808e18)) return std::numeric_limits<long>::max();
  return std::max(kStepFloor, static_cast<long>(scaled));
}

}  // namespace vibrodrill

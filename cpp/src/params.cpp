#include <cmath>
#include <sstream>
#include <stdexcept>

#include "vibrodrill/params.hpp"

namespace vibrodrill {
namespace {

[[noreturn]] void reject(const char* name, double value, const char* range) {
  std::ostringstream os;
  os.precision(17);
  os << name << " = " << value << " is out of range: " << range;
  throw std::invalid_argument(os.str());
}

void require_positive(const char* name, double value) {
  if (!(std::isfinite(value) && value > 0.0)) reject(name, value, "must be finite and > 0");
}

void require_nonnegative(const char* name, double value) {
  if (!(std::isfinite(value) && value >= 0.0)) reject(name, value, "must be finite and >= 0");
}

}  // namespace

void Params::validate() const {
  require_positive("m1", m1);
  require_positive("m2", m2);
  require_positive("k1", k1);
  require_positive("k2", k2);
  require_nonnegative("c2", c2);
  require_positive("v", v);
  require_positive("mu", mu);
  require_positive("g", g);
  require_positive("v_cr", v_cr);
  require_nonnegative("gap", gap);
  require_positive("k0", k0);
  require_nonnegative("c0", c0);
  if (added_friction != AddedFriction::NormalForce && added_friction != AddedFriction::Literal)
    reject("added_friction", static_cast<double>(added_friction), "must be NormalForce (0) or Literal (1)");
}

void Options::validate() const {
  require_positive("rtol", rtol);
  require_positive("atol", atol);
  require_nonnegative("max_step", max_step);
  if (max_steps < 1) reject("max_steps", static_cast<double>(max_steps), "must be >= 1");
  if (max_events < 1) reject("max_events", static_cast<double>(max_events), "must be >= 1");
  if (zeno_events < 2) reject("zeno_events", static_cast<double>(zeno_events), "must be >= 2");
  require_nonnegative("zeno_dt", zeno_dt);
  if (method != Method::Bdf && method != Method::Adams && method != Method::DormandPrince && method != Method::Verner)
    reject("method", static_cast<double>(method), "must be Bdf (0), Adams (1), DormandPrince (2) or Verner (3)");
  if (rtol < 1e-15) reject("rtol", rtol, "must be >= 1e-15 (below double precision)");
  if (friction != Friction::Switched && friction != Friction::Regularised && friction != Friction::Sign)
    reject("friction", static_cast<double>(friction), "must be Switched (0), Regularised (1) or Sign (2)");
  if (event_location != EventLocation::Roots && event_location != EventLocation::StepEnd)
    reject("event_location", static_cast<double>(event_location), "must be Roots (0) or StepEnd (1)");
  require_nonnegative("epsilon", epsilon);
  if (friction == Friction::Regularised && !(epsilon > 0.0))
    reject("epsilon", epsilon, "must be > 0 with friction Regularised (the width of tanh(x'/epsilon) [m/s])");
  if (friction != Friction::Regularised && epsilon != 0.0)
    reject("epsilon", epsilon, "must be 0 unless friction is Regularised");
  if (variational && (friction != Friction::Switched || event_location != EventLocation::Roots))
    reject("variational", 1.0, "needs friction Switched and event_location Roots (saltation at located events)");
  require_nonnegative("fixed_step", fixed_step);
  if (fixed_step > 0.0 && !is_explicit(method))
    reject("fixed_step", fixed_step, "must be 0 with Bdf or Adams (a fixed step needs DormandPrince or Verner)");
  if (friction == Friction::Sign && !(fixed_step > 0.0))
    reject("fixed_step", fixed_step, "must be > 0 with friction Sign (no event location: only a fixed step)");
  if (friction == Friction::Sign && event_location != EventLocation::Roots)
    reject("event_location", static_cast<double>(event_location),
           "must be Roots (0) with friction Sign (which has no guards to check at step ends)");
}

}  // namespace vibrodrill

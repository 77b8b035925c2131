#pragma once
/// The hybrid integrator: a SUNDIALS stepper (CVODE BDF or Adams, ARKODE ERKStep Dormand-Prince or Verner) with
/// root finding, a reset map and a ReInit at every switch.
#include <vector>

#include "vibrodrill/errors.hpp"
#include "vibrodrill/model.hpp"
#include "vibrodrill/params.hpp"
#include "vibrodrill/solution.hpp"

namespace vibrodrill {

/// Simulate from t = 0 to t_end [s] starting at y0 (relative to the drive; zeros = the paper's launch, the bit
/// sliding with the drive). Samples are taken at t_eval (increasing, inside [0, t_end]) from the stepper's
/// interpolant; an empty t_eval records events only. Throws std::invalid_argument on bad input, IntegrationError
/// subclasses on failure.
Solution simulate(const Params& params, const Options& options, double t_end, const State& y0,
                  const std::vector<double>& t_eval);

}  // namespace vibrodrill

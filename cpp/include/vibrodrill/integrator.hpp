#pragma once
/// The hybrid integrator: a SUNDIALS stepper (CVODE BDF or Adams, ARKODE ERKStep Dormand-Prince, Verner or
/// Fehlberg) with root finding, a reset map and a ReInit at every switch.
#include <functional>
#include <string>
#include <vector>

#include "vibrodrill/errors.hpp"
#include "vibrodrill/model.hpp"
#include "vibrodrill/params.hpp"
#include "vibrodrill/solution.hpp"

namespace vibrodrill {

/// A run's cancellation hook: polled from the integration loop about every kCancelPollSeconds of wall time;
/// returning true stops the run with Interrupted (carrying the partial Solution). It runs on the run's own
/// thread, between steps (never inside a SUNDIALS callback); what it throws propagates out of simulate.
using CancelHook = std::function<bool()>;
/// Wall time between two polls of a CancelHook [s]: well inside the 0.2 s an interrupt must be honoured in.
inline constexpr double kCancelPollSeconds = 0.01;

/// Simulate from t = 0 to t_end [s] starting at y0 (relative to the drive; zeros = the paper's launch, the bit
/// sliding with the drive). Samples are taken at t_eval (increasing, inside [0, t_end], at most
/// Options::max_samples) from the stepper's interpolant; an empty t_eval records events only. `cancel`, when
/// set, is polled as CancelHook says. Throws std::invalid_argument on bad input, IntegrationError subclasses on
/// failure and Interrupted when cancelled; each carries the Solution up to the last settled time.
Solution simulate(const Params& params, const Options& options, double t_end, const State& y0,
                  const std::vector<double>& t_eval, const CancelHook& cancel = {});

/// Every check simulate makes before it integrates, without integrating: Params::validate, Options::validate and
/// those that need t_end and y0 (no samples). Lets a caller check a later run (a Lyapunov run after its transient)
/// before an earlier one. Throws std::invalid_argument as simulate does.
void check_run(const Params& params, const Options& options, double t_end, const State& y0);

/// The memory n samples take in a Solution with these options [bytes]: every per-sample array (t, y, x_abs,
/// friction, contact_force, bit_mode, contact, and the energy columns with Options::energy) and the sample time
/// handed in.
double sample_bytes(double n, const Options& options);

/// Throws std::invalid_argument "<argument> is out of range: ..." with the count and the memory when n samples
/// exceed options.max_samples. `argument` names what asked for them and its value ("t_eval = <n times>",
/// "t_end = 1e+15"); `how` says how they follow from it (for a default grid), or is empty.
void check_sample_count(double n, const Options& options, const std::string& argument, const std::string& how);

}  // namespace vibrodrill

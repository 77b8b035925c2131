#pragma once
/// Typed ways a run can stop before t_end. Each carries the time and the discrete mode where it happened, and
/// the Solution up to the last settled time, so that nothing computed before the stop is lost.
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "vibrodrill/fields.hpp"

namespace vibrodrill {

struct Solution;

/// Why a run ended (Solution::stop_reason): at t_end, or the early stop that ended it (the type thrown).
enum class StopReason : std::int8_t {
  ReachedEnd = 0,     ///< the run reached its t_end
  Interrupted = 1,    ///< the cancellation hook asked it to stop (Interrupted)
  Budget = 2,         ///< the budget of steps, events or solver returns ran out (BudgetError)
  Zeno = 3,           ///< events accumulated at one instant (ZenoError)
  SolverFailure = 4,  ///< a SUNDIALS call failed (SolverError)
};

/// The stop reasons as results name them (Python's STOP_REASONS and Result.settings["stop_reason"]).
template <>
struct EnumTable<StopReason> {
  static constexpr const char* name = "StopReason";
  static constexpr std::array<Enumerator<StopReason>, 5> values{{{StopReason::ReachedEnd, "reached_t_end"},
                                                                 {StopReason::Interrupted, "interrupted"},
                                                                 {StopReason::Budget, "budget"},
                                                                 {StopReason::Zeno, "zeno"},
                                                                 {StopReason::SolverFailure, "solver_failure"}}};
};
static_assert(enum_is_dense<StopReason>(), "a stop reason's code indexes STOP_REASONS");

/// Base of every early stop: `t` [s], the mode name ("slip_forward/free", ...) and the partial Solution.
class RunStopped : public std::runtime_error {
 public:
  RunStopped(const std::string& what, double t, std::string mode)
      : std::runtime_error(what), t_(t), mode_(std::move(mode)) {}
  /// What stopped the run, as its partial Solution records it.
  virtual StopReason reason() const noexcept = 0;
  /// The time of the stop [s]: always finite (the last settled time when the solver's own clock is not).
  double t() const noexcept { return t_; }
  /// The discrete mode at the stop (mode_name), empty before the first mode is set.
  const std::string& mode() const noexcept { return mode_; }
  /// The run up to the last settled time: samples and events recorded so far, counters, the state there, and
  /// Solution::t_end where it stopped. Null only when the run stopped before its stepper existed. Shared (an
  /// exception is copied), and mutable so that a binding can move the arrays out instead of copying them.
  const std::shared_ptr<Solution>& partial() const noexcept { return partial_; }
  /// Attach the partial Solution (the hybrid loop does, on its way out).
  void set_partial(std::shared_ptr<Solution> s) noexcept { partial_ = std::move(s); }
  /// Replace a non-finite time (the solver's clock after an underflowed step) by the last finite one.
  void set_time_if_not_finite(double t) noexcept {
    if (!std::isfinite(t_)) t_ = t;
  }

 private:
  double t_;
  std::string mode_;
  std::shared_ptr<Solution> partial_;
};

/// Base of all integration failures.
class IntegrationError : public RunStopped {
 public:
  using RunStopped::RunStopped;
};

/// A SUNDIALS call failed: names the call and the flag.
class SolverError : public IntegrationError {
 public:
  SolverError(const std::string& what, double t, std::string mode, std::string call, std::string flag)
      : IntegrationError(what, t, std::move(mode)), call_(std::move(call)), flag_(std::move(flag)) {}
  StopReason reason() const noexcept override { return StopReason::SolverFailure; }
  /// The SUNDIALS function that failed, e.g. "CVode".
  const std::string& call() const noexcept { return call_; }
  /// The library's name of its return flag, e.g. "CV_TOO_MUCH_WORK" (empty when it returned no flag).
  const std::string& flag() const noexcept { return flag_; }

 private:
  std::string call_;
  std::string flag_;
};

/// Events accumulate at one instant (chattering, a Zeno point).
class ZenoError : public IntegrationError {
 public:
  using IntegrationError::IntegrationError;
  StopReason reason() const noexcept override { return StopReason::Zeno; }
};

/// The budget of steps or events ran out.
class BudgetError : public IntegrationError {
 public:
  using IntegrationError::IntegrationError;
  StopReason reason() const noexcept override { return StopReason::Budget; }
};

/// The run's cancellation hook asked it to stop (an interrupt, a cancelled sweep): not a failure, so not an
/// IntegrationError; code that handles failures does not swallow it.
class Interrupted : public RunStopped {
 public:
  using RunStopped::RunStopped;
  StopReason reason() const noexcept override { return StopReason::Interrupted; }
};

}  // namespace vibrodrill

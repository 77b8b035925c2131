#pragma once
/// Typed errors of the integrator. Each carries the time and the discrete mode where it happened.
#include <stdexcept>
#include <string>

namespace vibrodrill {

/// Base of all integration failures: `t` [s] and the mode name ("slip_forward/free", ...).
class IntegrationError : public std::runtime_error {
 public:
  IntegrationError(const std::string& what, double t, std::string mode)
      : std::runtime_error(what), t_(t), mode_(std::move(mode)) {}
  /// The time of the failure [s].
  double t() const noexcept { return t_; }
  /// The discrete mode at the failure (mode_name), empty before the first mode is set.
  const std::string& mode() const noexcept { return mode_; }

 private:
  double t_;
  std::string mode_;
};

/// A SUNDIALS call failed: names the call and the flag.
class SolverError : public IntegrationError {
 public:
  SolverError(const std::string& what, double t, std::string mode, std::string call, std::string flag)
      : IntegrationError(what, t, std::move(mode)), call_(std::move(call)), flag_(std::move(flag)) {}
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
};

/// The budget of steps or events ran out.
class BudgetError : public IntegrationError {
 public:
  using IntegrationError::IntegrationError;
};

}  // namespace vibrodrill

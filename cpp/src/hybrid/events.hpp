#pragma once
// The discrete side of the hybrid loop: which guards fired in a step, the recovery of a crossing the root
// search stopped short of, and the reset map that switches the mode. Private header.
#include <array>
#include <optional>

#include "hybrid/context.hpp"
#include "hybrid/recorder.hpp"
#include "steppers/stepper.hpp"

namespace vibrodrill::detail {

/// The primary guards that fired in one step, by slot.
class FiredGuards {
 public:
  void set(Guard g) { on_[slot(g)] = true; }
  bool operator[](Guard g) const { return on_[slot(g)]; }
  bool any() const {
    for (bool b : on_)
      if (b) return true;
    return false;
  }
  void clear() { on_ = {}; }
  /// The first that fired in slot order (the one whose saltation is applied to simultaneous switches).
  std::optional<Guard> first() const {
    for (int i = 0; i < kGuards; ++i)
      if (on_[i]) return static_cast<Guard>(i);
    return std::nullopt;
  }

 private:
  std::array<bool, kGuards> on_{};
};

/// The primary guards among the root functions that the library found (found: its root info, num_roots entries).
FiredGuards primaries_found(const CallbackContext& ctx, const int* found);

/// The paper's Simulink test (section 4.1): the guards that are below zero at y, the step end.
FiredGuards guards_below_zero(const CallbackContext& ctx, const double* y);

/// Whether a slide has lost its exit crossing: its velocity has the wrong sign (beyond atol) at y, a step end.
bool slide_overshot(const CallbackContext& ctx, const double* y);

/// A guard crossing located on the last step's interpolant.
struct Crossing {
  Guard guard;
  double t;  ///< [s]
};

/// After a root return at t_hi with state y: the earliest primary crossing in [t_lo, t_hi] that the root search
/// stepped over, where it stopped at an extremum companion with the guard already past zero (beyond rounding).
/// Counts the companions that fired in stats.extremum_roots.
std::optional<Crossing> crossing_past_extremum(const CallbackContext& ctx, const int* found, const double* y,
                                               double t_lo, double t_hi, Interpolant& dense, Stats& stats);

/// The reset map at time t: switches the context's mode for the guards that fired and projects y (the full
/// state) onto the new mode, logging each switch. Returns whether the mode changed (the stepper must restart).
bool apply_reset(CallbackContext& ctx, double t, double* y, const FiredGuards& fired, bool recovered, Recorder& rec);

}  // namespace vibrodrill::detail

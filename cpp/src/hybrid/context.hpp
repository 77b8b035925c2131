#pragma once
// What the C callbacks of one run see through the integrator's user data. Private header.
#include <algorithm>
#include <cmath>
#include <exception>
#include <string>

#include "vibrodrill/model.hpp"
#include "vibrodrill/params.hpp"

namespace vibrodrill::detail {

/// Integrated power flows appended to the state with Options::energy (Model::power) [J].
constexpr int kEnergyStates = 5;
/// Root functions at most: every primary guard and its extremum companion.
constexpr int kMaxRoots = 2 * kGuards;

/// The model in its current mode, which guards are root functions, and the layout of the state vector. The
/// callbacks never throw: they stash the exception here and return -1, and the stepper rethrows it.
struct CallbackContext {
  CallbackContext(const Params& p, const Options& o) : model(p, o.friction, o.epsilon), opt(o) {
    // Only the guards a formulation has: the bit guards with switched friction, the contact guards with
    // event-driven contact (impact on, friction not Sign).
    if (model.has_bit_guards())
      for (Guard g : {Guard::Bit, Guard::BitBackward}) primary[num_primary++] = g;
    if (model.has_contact_guards())
      for (Guard g : {Guard::Contact, Guard::ContactAboveGap}) primary[num_primary++] = g;
    step_end = opt.event_location == EventLocation::StepEnd;
    num_roots = step_end ? 0 : (opt.detect_grazing ? 2 * num_primary : num_primary);
    num_states = opt.energy ? 4 + kEnergyStates : 4;
    if (opt.variational) phi0 = num_states, num_states += 16;
  }

  /// Whether root function num_primary + k watches the extremum of primary k (Options::detect_grazing).
  bool has_companions() const { return num_roots > num_primary; }

  /// Primary guards and their time derivatives at y (4 states) in the current mode, indexed by slot(Guard).
  void eval_guards(const double* y, double* g, double* dg) const {
    double f[4];
    model.rhs(y, mode, f);
    model.guards(y, f, mode, g, dg);
  }

  /// Rounding noise of guard g at y: a value within it of zero is zero. A slide starts with u = x1' + v = 0 and
  /// u' ~ 0, and an interpolated x1' one ulp off makes u = -7e-16 m/s; read as "past zero", that restarted the
  /// slide at the same t forever (found by a sweep point). 64 ulps of the terms that make up the guard.
  double guard_noise(Guard g, const double* y) const {
    constexpr double e = 64 * 2.220446049250313e-16;
    const Params& p = model.params();
    if (is_bit_guard(g))  // u = x1' + v in a slide; threshold -+ A in stick
      return mode.bit != BitMode::Stick ? e * (std::fabs(y[2]) + p.v) : model.force_noise(y, mode);
    const double reach = std::max(p.gap, std::fabs(y[1]));
    // Contact: the scale of gap - x2; ContactAboveGap: of the law of eq 6, k0 (x2 - gap) + c0 x2'.
    return g == Guard::Contact ? e * reach : e * (p.k0 * reach + p.c0 * std::fabs(y[3]));
  }

  Model model;
  Options opt;
  Mode mode;
  int num_primary = 0;           ///< active primary guards: root functions 0 .. num_primary - 1
  Guard primary[kGuards] = {};   ///< the slot of each active primary guard
  int num_roots = 0;             ///< root functions: primaries + extremum companions; 0 with step-end checks
  int num_states = 4;            ///< 4, + kEnergyStates with energy accounting, + 16 with the variational equations
  int phi0 = -1;                 ///< offset of the state-transition matrix in the state vector (-1: not integrated)
  bool step_end = false;         ///< the paper's Simulink-style test: guards checked at step ends only
  std::exception_ptr pending;    ///< what a callback caught
  std::string sundials_message;  ///< the library's last error message ("function: message")
  /// The last right-hand side refused as non-finite (returned as recoverable): where, and what. component < 0: none.
  struct NonFinite {
    double t = 0.0;          ///< [s]
    int component = -1;      ///< 0..3 of the state, or of its derivative
    bool derivative = false; ///< the derivative overflowed, not the state
    double value = 0.0;      ///< the non-finite value
  } non_finite;
};

}  // namespace vibrodrill::detail

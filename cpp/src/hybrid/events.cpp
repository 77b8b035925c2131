#include "hybrid/events.hpp"

#include <sundials/sundials_math.h>

#include <algorithm>
#include <cmath>

namespace vibrodrill::detail {
namespace {

// The time in [t_lo, t_hi] where guard g falls through zero, on the interpolant of the last step (Illinois false
// position). Returns the exit side of the bracket, where the guard is <= 0.
double locate_crossing(const CallbackContext& ctx, Guard guard, double t_lo, double t_hi, Interpolant& dense) {
  double g[kGuards], dg[kGuards];
  auto eval = [&](double t) {
    ctx.eval_guards(dense.at(t), g, dg);
    return g[slot(guard)];
  };
  double a = t_lo, b = t_hi, ga = eval(a), gb = eval(b);
  if (ga <= 0.0) return a;
  int side = 0;
  const double tol = 4.0 * SUN_UNIT_ROUNDOFF * std::max(1.0, std::fabs(t_hi));
  for (int it = 0; it < 200 && b - a > tol; ++it) {
    double c = b - gb * (b - a) / (gb - ga);
    if (!(c > a && c < b)) c = 0.5 * (a + b);
    const double gc = eval(c);
    if (gc <= 0.0) {
      b = c, gb = gc;
      if (side == -1) ga *= 0.5;
      side = -1;
    } else {
      a = c, ga = gc;
      if (side == +1) gb *= 0.5;
      side = +1;
    }
  }
  return b;
}

}  // namespace

FiredGuards primaries_found(const CallbackContext& ctx, const int* found) {
  FiredGuards fired;
  for (int k = 0; k < ctx.num_primary; ++k)
    if (found[k] != 0) fired.set(ctx.primary[k]);
  return fired;
}

FiredGuards guards_below_zero(const CallbackContext& ctx, const double* y) {
  double g[kGuards], dg[kGuards];
  ctx.eval_guards(y, g, dg);
  FiredGuards fired;
  for (int k = 0; k < ctx.num_primary; ++k)
    if (g[slot(ctx.primary[k])] < 0.0) fired.set(ctx.primary[k]);
  return fired;
}

bool slide_overshot(const CallbackContext& ctx, const double* y) {
  if (!ctx.model.has_bit_guards() || ctx.mode.bit == BitMode::Stick) return false;
  const double u = y[2] + ctx.model.params().v;
  return ctx.mode.bit == BitMode::SlipForward ? u < -ctx.opt.atol : u > ctx.opt.atol;
}

// An extremum of a guard lies inside any excursion of that guard through zero, so the companion's sign change makes
// the root search (which watches every function while it narrows in on a root) land in the excursion and report
// the primary crossing itself. Should the search still stop at the extremum with the guard already past zero, the
// crossing is located here on the step's interpolant.
std::optional<Crossing> crossing_past_extremum(const CallbackContext& ctx, const int* found, const double* y,
                                               double t_lo, double t_hi, Interpolant& dense, Stats& stats) {
  double g[kGuards], dg[kGuards];
  ctx.eval_guards(y, g, dg);
  std::optional<Crossing> earliest;
  for (int k = 0; k < ctx.num_primary; ++k) {
    if (found[ctx.num_primary + k] == 0) continue;
    ++stats.extremum_roots;
    const Guard guard = ctx.primary[k];
    if (!(g[slot(guard)] < -ctx.guard_noise(guard, y))) continue;
    // The above-gap re-contact guard only counts above the gap.
    if (guard == Guard::ContactAboveGap && ctx.mode.contact == ContactMode::Free && y[1] < ctx.model.params().gap)
      continue;
    const double tc = locate_crossing(ctx, guard, t_lo, t_hi, dense);
    if (!earliest || tc < earliest->t) earliest = Crossing{guard, tc};
  }
  return earliest;
}

// Contact first (it changes the friction threshold), then the bit, then a consistency pass so that the new mode is
// valid at the state.
bool apply_reset(CallbackContext& ctx, double t, double* y, const FiredGuards& fired, bool recovered, Recorder& rec) {
  const Params& p = ctx.model.params();
  Mode& mode = ctx.mode;
  bool changed = false;
  if (p.impact) {
    if (mode.contact == ContactMode::Free) {
      // x2 reached the gap moving in, or (above the gap) the force of eq 6 turned compressive. A reset that leaves
      // the state on the section (x2' = 0 there, or x2 within rounding of the gap) starts both contact guards at
      // zero, where the library drops them: the direction the striker takes from it decides.
      const bool on = (fired[Guard::Contact] && y[3] > 0.0) ||
                      (fired[Guard::ContactAboveGap] && y[1] >= p.gap && ctx.model.contact_law(y) >= 0.0) ||
                      ctx.model.section_direction(y, mode) > 0;
      if (on) {
        mode.contact = ContactMode::Touching;
        rec.event(EventKind::ContactOn, t, y, recovered);
        changed = true;
      }
    } else if (fired[Guard::Contact]) {
      mode.contact = ContactMode::Free;
      rec.event(EventKind::ContactOff, t, y, recovered);
      changed = true;
    }
  }
  const double v1_before = y[2];
  switch (mode.bit) {
    case BitMode::SlipForward:
    case BitMode::SlipBackward:
      if (fired[Guard::Bit]) {
        y[2] = -p.v;  // project onto u = 0 exactly
        const BitMode next = ctx.model.mode_at_rest(mode.contact, y);
        if (next == BitMode::Stick) {
          mode.bit = BitMode::Stick;
          rec.event(EventKind::Stick, t, y, recovered);
          changed = true;
        } else if (next != mode.bit) {
          mode.bit = next;
          rec.event(EventKind::Reversal, t, y, recovered);
          changed = true;
        } else {
          y[2] = v1_before;  // tangency: the applied force carries the bit on in the same direction
        }
      }
      break;
    case BitMode::Stick:
      if (fired[Guard::Bit] || fired[Guard::BitBackward]) {
        mode.bit = fired[Guard::Bit] ? BitMode::SlipForward : BitMode::SlipBackward;
        rec.event(EventKind::Slip, t, y, recovered);
        changed = true;
      }
      break;
  }
  if (mode.bit == BitMode::Stick) {
    // Consistency: a stick whose threshold is exceeded, or is being reached (e.g. the contact just changed the
    // threshold), slips at once; a guard that starts on zero is inactive in the library, so that crossing would
    // be lost.
    const BitMode next = ctx.model.mode_at_rest(mode.contact, y);
    if (next != BitMode::Stick) {
      mode.bit = next;
      rec.event(EventKind::Slip, t, y, recovered);
      changed = true;
    }
  }
  return changed;
}

}  // namespace vibrodrill::detail

// The hybrid step loop, in the shape of SUNDIALS' examples/cvode/serial/cvDisc_dns.c: take a step; if a guard
// fired, settle the samples before it, apply the reset map and ReInit. The stepper (CVODE or ARKODE ERKStep) runs
// in one-step mode so that every sample is taken from the interpolant of the step that contains it, after the
// events of that step are settled (a sample is never taken from the flow of a mode that an event inside the step
// has already left).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "hybrid/callbacks.hpp"
#include "hybrid/context.hpp"
#include "hybrid/events.hpp"
#include "hybrid/lyapunov.hpp"
#include "hybrid/recorder.hpp"
#include "hybrid/saltation.hpp"
#include "steppers/stepper.hpp"
#include "sundials/library.hpp"
#include "vibrodrill/integrator.hpp"

namespace vibrodrill {
namespace {

using detail::StepOutcome;

constexpr double kPi = 3.141592653589793;
constexpr double kEps = 2.220446049250313e-16;  // double precision
// Below this t_end [s] the solvers' step arithmetic underflows: CVODE and ARKODE refuse tstop = t_end as "behind
// the current t" once (t_end - 0) * h rounds to 0, near 1e-162 s. The bound leaves a margin of 1e12.
constexpr double kMinEndTime = 1e-150;
// A time scale is resolved when double-precision time near t_end spaces its instants at most 1e-6 of it apart.
constexpr double kResolvedUlps = 1e6;

std::string text(double v) { return format_real(v); }

// A count for a message: all its digits while they are exact in a double, else as Python writes a float.
std::string count_text(double n) {
  return n < 9007199254740992.0 ? std::to_string(static_cast<long long>(n)) : format_real(n);
}

// The finest step double-precision time can take near t_end and still advance: 64 ulps of t_end.
double finest_step(double t_end) { return 64.0 * kEps * t_end; }

// Input checks beyond Params::validate and Options::validate: those that need t_end, y0 or t_eval.
void check_inputs(const Params& p, const Options& o, double t_end, const State& y0,
                  const std::vector<double>& t_eval) {
  if (!(std::isfinite(t_end) && t_end > 0.0)) reject("t_end", text(t_end), "must be finite and > 0");
  if (t_end < kMinEndTime)
    reject("t_end", text(t_end),
           "must be >= 1e-150 s (below it the solvers' step arithmetic underflows in double precision)");
  // The bit's stick-slip cycle runs at about its partial frequency sqrt((k1 + k2)/m1) over the whole run, so
  // double-precision time must resolve that period up to t_end (at t_end = 1e15 s its ulp is 0.125 s).
  const double bit_period = 2.0 * kPi / std::sqrt((p.k1 + p.k2) / p.m1);
  const double resolvable = kResolvedUlps * kEps * std::max(1.0, t_end);
  if (bit_period < resolvable)
    reject("t_end", text(t_end),
           "must be <= " + text(bit_period / (kResolvedUlps * kEps)) +
               " s: double-precision time near t_end spaces its instants " + text(kEps * t_end) +
               " s apart, too coarse for the bit's period 2 pi sqrt(m1/(k1 + k2)) = " + text(bit_period) + " s");
  if (p.impact) {
    // A blow lasts about half a contact period, pi sqrt(m2/k0). Double-precision time near t_end resolves
    // about 2.2e-16 t_end; below a million of those per blow the located contact times and the reset states
    // become rounding noise (at k0 = 1e30 an explicit pair returned rebounds with restitution above 1).
    const double half_period = kPi * std::sqrt(p.m2 / p.k0);
    if (half_period < resolvable) {
      std::ostringstream os;
      os.precision(6);
      os << "k0 = " << p.k0 << " is out of range: the contact half-period pi sqrt(m2/k0) = " << half_period
         << " s is below the " << resolvable << " s that double-precision time resolves over t_end = " << t_end
         << " s; must be <= " << p.m2 * (kPi / resolvable) * (kPi / resolvable) << " N/m for this m2 and t_end";
      throw std::invalid_argument(os.str());
    }
  }
  // A step shorter than that cannot advance double-precision time near t_end (max_step = 5e-324 made ARKODE's
  // clock NaN); a fixed step longer than the run never takes a step inside it.
  const double finest = finest_step(t_end);
  if (o.max_step > 0.0 && o.max_step < finest)
    reject("max_step", text(o.max_step),
           "must be >= " + text(finest) + " s for t_end = " + text(t_end) +
               " s (64 ulps of t_end: a shorter step cannot advance double-precision time there), or 0 (unbounded)");
  if (o.fixed_step > 0.0 && o.fixed_step < finest)
    reject("fixed_step", text(o.fixed_step),
           "must be >= " + text(finest) + " s for t_end = " + text(t_end) +
               " s (64 ulps of t_end: a shorter step cannot advance double-precision time there)");
  if (o.fixed_step > t_end)
    reject("fixed_step", text(o.fixed_step), "must be <= t_end = " + text(t_end) + " s (a step inside the run)");
  // Every QR step replaces Phi and so restarts the integrator, at most one QR step a step; its steps after a restart
  // grow only from the restart's step, so an interval far below the natural step makes every step a QR step of
  // about the interval (lyapunov_interval = 1e-12 exhausted 1e6 steps by t = 3.5e-6 s of t_end = 1 s). A run of
  // more intervals than budgeted steps is refused here instead of ending in a BudgetError. A fixed step takes
  // t_end / fixed_step steps whatever the interval (a QR step at most each), so it needs no such bound.
  if (o.lyapunov_interval > 0.0 && !(o.fixed_step > 0.0)) {
    const double budget = static_cast<double>(o.step_budget(t_end));
    const double shortest = std::max(finest, t_end / budget);
    if (o.lyapunov_interval < shortest)
      reject("lyapunov_interval", text(o.lyapunov_interval),
             "must be >= " + text(shortest) + " s for t_end = " + text(t_end) + " s and the step budget " +
                 count_text(budget) +
                 " (each QR step restarts the integrator: at lyapunov_interval = 1e-12 every step was a QR step "
                 "and 1e6 steps reached t = 3.5e-6 s; t_end / lyapunov_interval must not exceed the budget: raise "
                 "max_steps or the interval), or 0 (off)");
  }
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(y0[i])) reject(("y0[" + std::to_string(i) + "]").c_str(), text(y0[i]), "must be finite");
  check_sample_count(static_cast<double>(t_eval.size()), o, "t_eval = <" + std::to_string(t_eval.size()) + " times>",
                     "");
  for (std::size_t k = 0; k < t_eval.size(); ++k) {
    const double tk = t_eval[k];
    if (!(tk >= 0.0 && tk <= t_end) || (k > 0 && !(tk > t_eval[k - 1])))
      reject(("t_eval[" + std::to_string(k) + "]").c_str(), text(tk),
             "must be finite and strictly increasing inside [0, t_end = " + text(t_end) + "]");
  }
}

// "2.5 GB", "74 bytes": a memory size for a message.
std::string memory_text(double bytes) {
  static const char* const units[] = {"bytes", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1000.0 && u < 6) bytes /= 1000.0, ++u;
  std::ostringstream os;
  os.precision(3);
  os << bytes << " " << units[u];
  return os.str();
}

// Where a step's guards say the mode must switch: the guards that fired, at t, and whether the crossing was
// found by a fallback (the extremum recovery or the safety net) rather than by the library's root search.
struct Switch {
  detail::FiredGuards fired;
  double t = 0.0;
  bool recovered = false;
};

class Run {
 public:
  Run(const Params& p, const Options& o, double t_end, const State& y0, const std::vector<double>& t_eval,
      const CancelHook& cancel);
  /// The Solution to t_end; an early stop (RunStopped) leaves with the partial Solution attached.
  Solution run();

 private:
  double* state() { return N_VGetArrayPointer(y_.get()); }
  detail::Interpolant dense() { return detail::Interpolant(*stepper_, work_.get()); }
  void set_initial_state(const State& y0);
  detail::StepperConfig stepper_config();

  Solution integrate();
  Switch find_switch(StepOutcome outcome, double t_step);
  void reintegrate(Switch& sw);
  void refine_on_real_steps(Switch& sw, double t_hi);
  void mark_step_start(double t);
  bool reintegrates() const;
  void recover_crossing_past_extremum(const int* found, double t_step, Switch& sw);
  void advance_to(double t, bool inclusive);
  void sample_until(double t_limit, bool inclusive);
  void switch_mode(const Switch& sw);
  void restart_after_close_roots();
  void reinit(double t);
  void settle();
  void poll_cancel();
  Solution partial(StopReason reason);
  Solution finish(const double* y, const Mode& m, double t, StopReason reason);

  detail::CallbackContext ctx_;
  double t_end_;
  detail::Recorder rec_;
  double t_ = 0.0;  // time of the last settled point
  double last_close_root_t_ = -1.0;
  std::vector<double> settled_;  // the full state at t_ (what a partial Solution ends with), and its mode
  Mode settled_mode_;
  const CancelHook& cancel_;
  long polls_ = 0;
  std::chrono::steady_clock::time_point next_poll_;
  detail::Library lib_;
  detail::VectorPtr y_, work_, atol_;
  std::unique_ptr<detail::Lyapunov> lyapunov_;  // with Options::lyapunov_interval
  detail::VectorPtr start_;  // the state at t_start_, where the stepper's current step began (exact, not interpolated)
  double t_start_ = 0.0;
  std::unique_ptr<detail::Stepper> stepper_;  // declared last: freed before the vectors and the context
};

Run::Run(const Params& p, const Options& o, double t_end, const State& y0, const std::vector<double>& t_eval,
         const CancelHook& cancel)
    : ctx_(p, o),
      t_end_(t_end),
      rec_(ctx_, t_end, t_eval),
      settled_(static_cast<std::size_t>(ctx_.num_states)),
      cancel_(cancel),
      next_poll_(std::chrono::steady_clock::now()),
      lib_(o.optimised_kernels) {
  const int n = ctx_.num_states;
  y_ = lib_.vector(n), work_ = lib_.vector(n), atol_ = lib_.vector(n), start_ = lib_.vector(n);
  set_initial_state(y0);
  settle();
  if (o.lyapunov_interval > 0.0)
    lyapunov_ = std::make_unique<detail::Lyapunov>(o.lyapunov_interval, ctx_.mode, o.rtol, o.atol);
  mark_step_start(0.0);
  stepper_ = detail::make_stepper(stepper_config());
}

// The state vector and its tolerances at t = 0, and the mode consistent with the state.
void Run::set_initial_state(const State& y0) {
  const int n = ctx_.num_states;
  double* y = state();
  double* at = N_VGetArrayPointer(atol_.get());
  for (int i = 0; i < n; ++i) y[i] = i < 4 ? y0[i] : 0.0;
  if (ctx_.phi0 >= 0)
    for (int i = 0; i < 4; ++i) y[ctx_.phi0 + i * 5] = 1.0;  // Phi(0) = identity
  // Energy states are in J: scale the state tolerance by the static friction force (J per m of state).
  const Params& p = ctx_.model.params();
  const double atol = ctx_.opt.atol;
  for (int i = 0; i < n; ++i) at[i] = (i < 4 || (ctx_.phi0 >= 0 && i >= ctx_.phi0)) ? atol : atol * p.static_friction();
  ctx_.mode = ctx_.model.initial_mode(y);
  if (ctx_.mode.bit == BitMode::Stick) y[2] = -p.v;  // exactly at rest
}

detail::StepperConfig Run::stepper_config() {
  detail::StepperConfig c;
  c.options = &ctx_.opt;
  c.library = &lib_;
  c.y0 = y_.get();
  c.atol = atol_.get();
  c.t0 = 0.0;
  c.t_stop = t_end_;
  c.nroot = ctx_.num_roots;
  c.rhs = detail::rhs_callback;
  c.jac = detail::jacobian_callback;
  c.root = detail::root_callback;
  c.err = detail::error_callback;
  c.user_data = &ctx_;
  c.mode = &ctx_.mode;
  c.pending = &ctx_.pending;
  c.message = &ctx_.sundials_message;
  c.t_settled = &t_;
  return c;
}

Solution Run::run() {
  try {
    return integrate();
  } catch (RunStopped& e) {
    e.set_time_if_not_finite(t_);
    try {
      e.set_partial(std::make_shared<Solution>(partial(e.reason())));
    } catch (...) {  // no memory for it: the stop itself is what must reach the caller
    }
    throw;
  }
}

Solution Run::integrate() {
  rec_.start(state());
  sample_until(0.0, true);
  for (long returns = 0;; ++returns) {
    rec_.check_returns(returns, t_);
    poll_cancel();
    double t_step = t_;
    const StepOutcome outcome = stepper_->step(t_end_, y_.get(), &t_step);
    if (outcome == StepOutcome::CloseRoots) {
      restart_after_close_roots();
      continue;
    }
    rec_.check_steps(stepper_->steps(), t_step);
    Switch sw = find_switch(outcome, t_step);
    if (sw.fired.any()) reintegrate(sw);
    advance_to(sw.t, !sw.fired.any());
    if (sw.fired.any()) switch_mode(sw);
    // A step end the library returned is a real step's state: the next step starts from it. (After a root the
    // step goes on from the library's own state unless the switch restarted it, which marks its own start.)
    if (outcome != StepOutcome::Root) mark_step_start(t_);
    // Without bit modes (regularised or sign friction) the mode only labels the time spent, from the sign of the
    // bit velocity at the step end.
    if (!ctx_.model.has_bit_guards()) ctx_.mode = ctx_.model.reported_mode(state(), ctx_.mode);
    if (lyapunov_ && lyapunov_->update(t_, ctx_.mode, state() + ctx_.phi0)) reinit(t_);
    settle();
    if (outcome == StepOutcome::StopTime || t_ >= t_end_) break;
  }
  sample_until(t_end_, true);
  stepper_->add_counters(rec_.stats());
  return finish(state(), ctx_.mode, t_end_, StopReason::ReachedEnd);
}

// The recorder's Solution, with the Lyapunov trace when one is kept and the decisions the run took.
Solution Run::finish(const double* y, const Mode& m, double t, StopReason reason) {
  Solution s = rec_.finish(y, m, t, reason == StopReason::ReachedEnd);
  if (lyapunov_) lyapunov_->finish(t, s);
  s.stop_reason = reason;
  s.reintegrate_events = reintegrates();
  s.detect_grazing = ctx_.has_companions();
  return s;
}

// Remember the state and mode at the last settled time t_, where a partial Solution ends.
void Run::settle() {
  std::copy(state(), state() + ctx_.num_states, settled_.begin());
  settled_mode_ = ctx_.mode;
}

// The cancellation hook, about every kCancelPollSeconds of wall time: the clock is read every 8 solver returns
// (a return costs about 1.6 us, a clock read 20 ns), the hook called when its interval has passed.
void Run::poll_cancel() {
  if (!cancel_ || ++polls_ % 8 != 0) return;
  const auto now = std::chrono::steady_clock::now();
  if (now < next_poll_) return;
  next_poll_ = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(kCancelPollSeconds));
  if (!cancel_()) return;
  std::ostringstream os;
  os.precision(12);
  os << "interrupted at t = " << t_ << " s in mode " << mode_name(ctx_.mode) << " (of t_end = " << t_end_ << " s)";
  throw Interrupted(os.str(), t_, mode_name(ctx_.mode));
}

// The run up to t_, the last settled time: the samples and events so far, the counters, the state there.
Solution Run::partial(StopReason reason) {
  if (stepper_) stepper_->add_counters(rec_.stats());
  return finish(settled_.data(), settled_mode_, t_, reason);
}

// The guards that fired in the step just taken, and where: the library's roots (with the extremum recovery), or
// the guards' signs at the step end (EventLocation::StepEnd), or else the safety net.
Switch Run::find_switch(StepOutcome outcome, double t_step) {
  Switch sw;
  sw.t = t_step;
  if (outcome == StepOutcome::Root) {
    int found[detail::kMaxRoots];
    stepper_->root_info(found);
    sw.fired = detail::primaries_found(ctx_, found);
    if (ctx_.has_companions()) recover_crossing_past_extremum(found, t_step, sw);
  } else if (ctx_.step_end && ctx_.num_primary > 0) {
    // The paper's Simulink test (section 4.1): a guard that has fallen below zero switches the mode here, at the
    // end of the step, without locating the crossing.
    sw.fired = detail::guards_below_zero(ctx_, state());
  }
  if (!sw.fired.any() && detail::slide_overshot(ctx_, state())) {
    // Safety net: a slide whose velocity has the wrong sign at a step end has lost its exit crossing (it can only
    // happen through rounding at a tangency); treat it as the stop it must have been, here.
    sw.fired.set(Guard::Bit);
    sw.recovered = true;
  }
  return sw;
}

// The root search stopped at an extremum companion with its guard already past zero: the switch is the crossing
// before it, located on the step's interpolant, where the state is restored.
void Run::recover_crossing_past_extremum(const int* found, double t_step, Switch& sw) {
  const double t_lo = std::max(t_, stepper_->current_time() - stepper_->last_step());  // the step's start
  detail::Interpolant interpolant = dense();
  const auto crossing =
      detail::crossing_past_extremum(ctx_, found, state(), t_lo, t_step, interpolant, rec_.stats());
  if (!crossing) return;
  if (crossing->t < t_step) {
    sw.fired.clear();
    sw.t = crossing->t;
    stepper_->dky(sw.t, y_.get());
  }
  sw.fired.set(crossing->guard);
  sw.recovered = true;
}

// The stepper's current step starts at (t, state()).
void Run::mark_step_start(double t) {
  if (!reintegrates()) return;  // a copy of the state every step, kept only for a run that re-steps to events
  t_start_ = t;
  N_VScale(1.0, y_.get(), start_.get());
}

// Event states from a real step: the explicit pairs with Options::reintegrate_events (CVODE's BDF and Adams keep
// their own interpolant, of the method's order).
bool Run::reintegrates() const { return ctx_.opt.reintegrate_events && is_explicit(ctx_.opt.method); }

// A switch inside the last step of an explicit pair: the state there from a real step of the method from the step's
// start, not from the dense output (ARKODE's Hermite interpolant is of degree 5 at most, so event states from it
// cap every pair near the interpolant's order: a 1e-7 floor on the final state of event-rich runs). CVODE's
// interpolant is its method's own polynomial, of the method's order: there the stepper declines.
void Run::reintegrate(Switch& sw) {
  if (!reintegrates()) return;
  const double t_hi = stepper_->current_time();  // the end of the step the root search ran on
  if (!(sw.t > t_start_ && sw.t < t_hi)) return;
  if (!stepper_->restep(t_start_, start_.get(), sw.t, y_.get(), rec_.stats())) return;
  refine_on_real_steps(sw, t_hi);
}

// The root search located the crossing on the interpolant; on the real flow the guard is off zero by the
// interpolant's error. Newton on the guard of re-stepped states (its time derivative is the guard's rate, exact for
// the mode's field) until it is within rounding of zero or the time within rounding of its last value; a few
// iterations at most, each a re-step of one step. The time never leaves the step (t_start_, t_hi].
void Run::refine_on_real_steps(Switch& sw, double t_hi) {
  const auto guard = sw.fired.first();
  if (!guard) return;
  double g[kGuards], dg[kGuards];
  for (int it = 0; it < 4; ++it) {
    ctx_.eval_guards(state(), g, dg);
    const double gk = g[slot(*guard)], rate = dg[slot(*guard)];
    if (std::fabs(gk) <= ctx_.guard_noise(*guard, state()) || !(std::fabs(rate) > 0.0)) return;
    const double t_next = sw.t - gk / rate;
    if (!(t_next > t_start_ && t_next <= t_hi) || std::fabs(t_next - sw.t) <= 4.0 * kEps * std::fabs(sw.t)) return;
    if (!stepper_->restep(t_start_, start_.get(), t_next, y_.get(), rec_.stats())) return;
    sw.t = t_next;
  }
}

// Settle the run up to t: the samples before it (and at it, when no event happens there) and the time in the mode.
void Run::advance_to(double t, bool inclusive) {
  sample_until(t, inclusive);
  rec_.add_mode_time(t - t_);
  t_ = t;
  settle();  // the state at t, in the mode before any switch there
}

// Samples in (last sample, t_limit] (or up to t_limit exclusive) from the interpolant of the current step; the one
// at t_limit itself from the state there.
void Run::sample_until(double t_limit, bool inclusive) {
  detail::Interpolant interpolant = dense();
  for (double tk; rec_.next_sample(t_limit, inclusive, &tk);)
    rec_.sample(tk, tk == t_limit ? state() : interpolant.sample(tk));
}

// The reset map at sw.t, the jump of the state-transition matrix across it, and the restart.
void Run::switch_mode(const Switch& sw) {
  double* y = state();
  const double y_before[4] = {y[0], y[1], y[2], y[3]};
  const Mode mode_before = ctx_.mode;
  const std::size_t first_event = rec_.num_events();
  const bool changed = detail::apply_reset(ctx_, sw.t, y, sw.fired, sw.recovered, rec_);
  if (ctx_.phi0 >= 0 && changed) {
    if (const auto guard = sw.fired.first())
      detail::apply_saltation(ctx_, y_before, mode_before, *guard, y, rec_.stats());
    rec_.set_event_phi(first_event, y + ctx_.phi0);  // the events carry the matrix after the reset
  }
  sample_until(sw.t, true);  // a sample exactly at an event carries the new mode
  if (changed || sw.recovered) reinit(sw.t);
}

// A guard evaluated to exactly 0 at the last root and just after it (a companion whose value is a difference of
// nearly equal forces near an equilibrium). The library refuses to continue; restarting at the last settled point
// lets its start-up check deactivate that guard until it leaves zero. Once per t.
void Run::restart_after_close_roots() {
  if (t_ == last_close_root_t_) stepper_->fail_close_roots();
  last_close_root_t_ = t_;
  ++rec_.stats().root_restarts;
  stepper_->dky(t_, y_.get());  // the step wrote into y_ while checking: restore y(t_)
  reinit(t_);
}

void Run::reinit(double t) {
  stepper_->reinit(t, y_.get(), rec_.stats(), 1.0 / ctx_.model.fastest_rate(state(), ctx_.mode));
  ++rec_.stats().reinits;
  mark_step_start(t);
}

}  // namespace

void check_run(const Params& params, const Options& options, double t_end, const State& y0) {
  params.validate();
  options.validate();
  check_inputs(params, options, t_end, y0, {});
}

Solution simulate(const Params& params, const Options& options, double t_end, const State& y0,
                  const std::vector<double>& t_eval, const CancelHook& cancel) {
  params.validate();
  options.validate();
  check_inputs(params, options, t_end, y0, t_eval);
  Options o = options;
  o.max_steps = options.step_budget(t_end);  // the budget the run uses, recorded in its Solution
  Run run(params, o, t_end, y0, t_eval, cancel);
  return run.run();
}

double sample_bytes(double n, const Options& options) {
  // t, y (4), x_abs, friction, contact_force as doubles; bit_mode, contact as int8; the sample time handed in.
  const double per_sample = 8.0 * (1 + 4 + 3) + 2.0 + 8.0 + (options.energy ? 8.0 * kEnergyColumns : 0.0);
  return n * per_sample;
}

void check_sample_count(double n, const Options& options, const std::string& argument, const std::string& how) {
  const double limit = static_cast<double>(options.max_samples);
  if (!(n > limit)) return;
  throw std::invalid_argument(argument + " is out of range: " + how + count_text(n) + " samples, which would take " +
                              memory_text(sample_bytes(n, options)) + " (" + count_text(sample_bytes(1.0, options)) +
                              " bytes each); must give at most max_samples = " + count_text(limit) + " (" +
                              memory_text(sample_bytes(limit, options)) +
                              "): pass a coarser t_eval, t_eval = [] to record events only, or raise max_samples");
}

}  // namespace vibrodrill

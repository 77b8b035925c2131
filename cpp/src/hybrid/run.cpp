// The hybrid step loop, in the shape of SUNDIALS' examples/cvode/serial/cvDisc_dns.c: take a step; if a guard
// fired, settle the samples before it, apply the reset map and ReInit. The stepper (CVODE or ARKODE ERKStep) runs
// in one-step mode so that every sample is taken from the interpolant of the step that contains it, after the
// events of that step are settled (a sample is never taken from the flow of a mode that an event inside the step
// has already left).
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "hybrid/callbacks.hpp"
#include "hybrid/context.hpp"
#include "hybrid/events.hpp"
#include "hybrid/recorder.hpp"
#include "hybrid/saltation.hpp"
#include "steppers/stepper.hpp"
#include "sundials/library.hpp"
#include "vibrodrill/integrator.hpp"

namespace vibrodrill {
namespace {

using detail::StepOutcome;

// Input checks beyond Params::validate and Options::validate: those that need t_end, y0 or t_eval.
void check_inputs(const Params& p, double t_end, const State& y0, const std::vector<double>& t_eval) {
  if (!(std::isfinite(t_end) && t_end > 0.0)) {
    std::ostringstream os;
    os.precision(17);
    os << "t_end = " << t_end << " is out of range: must be finite and > 0";
    throw std::invalid_argument(os.str());
  }
  if (p.impact) {
    // A blow lasts about half a contact period, pi sqrt(m2/k0). Double-precision time near t_end resolves
    // about 2.2e-16 t_end; below a million of those per blow the located contact times and the reset states
    // become rounding noise (at k0 = 1e30 an explicit pair returned rebounds with restitution above 1).
    const double half_period = 3.141592653589793 * std::sqrt(p.m2 / p.k0);
    const double resolvable = 1e6 * 2.220446049250313e-16 * std::max(1.0, t_end);
    if (half_period < resolvable) {
      std::ostringstream os;
      os.precision(6);
      os << "k0 = " << p.k0 << " is out of range: the contact half-period pi sqrt(m2/k0) = " << half_period
         << " s is below the " << resolvable << " s that double-precision time resolves over t_end = " << t_end
         << " s; must be <= " << p.m2 * (3.141592653589793 / resolvable) * (3.141592653589793 / resolvable)
         << " N/m for this m2 and t_end";
      throw std::invalid_argument(os.str());
    }
  }
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(y0[i])) {
      std::ostringstream os;
      os << "y0[" << i << "] = " << y0[i] << " is out of range: must be finite";
      throw std::invalid_argument(os.str());
    }
  for (std::size_t k = 0; k < t_eval.size(); ++k) {
    const double tk = t_eval[k];
    if (!(tk >= 0.0 && tk <= t_end) || (k > 0 && !(tk > t_eval[k - 1]))) {
      std::ostringstream os;
      os.precision(17);
      os << "t_eval[" << k << "] = " << tk << " is out of range: must be strictly increasing inside [0, t_end = "
         << t_end << "]";
      throw std::invalid_argument(os.str());
    }
  }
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
  Run(const Params& p, const Options& o, double t_end, const State& y0, const std::vector<double>& t_eval);
  Solution run();

 private:
  double* state() { return N_VGetArrayPointer(y_.get()); }
  detail::Interpolant dense() { return detail::Interpolant(*stepper_, work_.get()); }
  void set_initial_state(const State& y0);
  detail::StepperConfig stepper_config();

  Switch find_switch(StepOutcome outcome, double t_step);
  void recover_crossing_past_extremum(const int* found, double t_step, Switch& sw);
  void advance_to(double t, bool inclusive);
  void sample_until(double t_limit, bool inclusive);
  void switch_mode(const Switch& sw);
  void restart_after_close_roots();
  void reinit(double t);

  detail::CallbackContext ctx_;
  double t_end_;
  detail::Recorder rec_;
  double t_ = 0.0;  // time of the last settled point
  double last_close_root_t_ = -1.0;
  detail::Library lib_;
  detail::VectorPtr y_, work_, atol_;
  std::unique_ptr<detail::Stepper> stepper_;  // declared last: freed before the vectors and the context
};

Run::Run(const Params& p, const Options& o, double t_end, const State& y0, const std::vector<double>& t_eval)
    : ctx_(p, o), t_end_(t_end), rec_(ctx_, t_end, t_eval), lib_(o.optimised_kernels) {
  const int n = ctx_.num_states;
  y_ = lib_.vector(n), work_ = lib_.vector(n), atol_ = lib_.vector(n);
  set_initial_state(y0);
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
  return c;
}

Solution Run::run() {
  rec_.start(state());
  sample_until(0.0, true);
  for (long returns = 0;; ++returns) {
    rec_.check_returns(returns, t_);
    double t_step = t_;
    const StepOutcome outcome = stepper_->step(t_end_, y_.get(), &t_step);
    if (outcome == StepOutcome::CloseRoots) {
      restart_after_close_roots();
      continue;
    }
    rec_.check_steps(stepper_->steps(), t_step);
    const Switch sw = find_switch(outcome, t_step);
    advance_to(sw.t, !sw.fired.any());
    if (sw.fired.any()) switch_mode(sw);
    // Without bit modes (regularised or sign friction) the mode only labels the time spent, from the sign of the
    // bit velocity at the step end.
    if (!ctx_.model.has_bit_guards()) ctx_.mode = ctx_.model.reported_mode(state(), ctx_.mode);
    if (outcome == StepOutcome::StopTime || t_ >= t_end_) break;
  }
  sample_until(t_end_, true);
  stepper_->add_counters(rec_.stats());
  return rec_.finish(state());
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

// Settle the run up to t: the samples before it (and at it, when no event happens there) and the time in the mode.
void Run::advance_to(double t, bool inclusive) {
  sample_until(t, inclusive);
  rec_.add_mode_time(t - t_);
  t_ = t;
}

// Samples in (last sample, t_limit] (or up to t_limit exclusive) from the interpolant of the current step; the one
// at t_limit itself from the state there.
void Run::sample_until(double t_limit, bool inclusive) {
  detail::Interpolant interpolant = dense();
  for (double tk; rec_.next_sample(t_limit, inclusive, &tk);)
    rec_.sample(tk, tk == t_limit ? state() : interpolant.at(tk));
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
}

}  // namespace

Solution simulate(const Params& params, const Options& options, double t_end, const State& y0,
                  const std::vector<double>& t_eval) {
  params.validate();
  options.validate();
  check_inputs(params, t_end, y0, t_eval);
  Run run(params, options, t_end, y0, t_eval);
  return run.run();
}

}  // namespace vibrodrill

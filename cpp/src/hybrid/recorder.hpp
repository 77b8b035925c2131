#pragma once
// What a run writes into its Solution as it goes: the samples at t_eval, the event log with its Zeno test, the
// time per mode, the energy columns, and the budgets of steps, events and solver returns. Private header.
#include <cstddef>
#include <string>
#include <vector>

#include "hybrid/context.hpp"
#include "vibrodrill/solution.hpp"

namespace vibrodrill::detail {

class Recorder {
 public:
  /// Records a run of the context's model and options over [0, t_end], sampled at t_eval (checked by the caller,
  /// and outliving the recorder: it is read in place, never copied).
  Recorder(const CallbackContext& ctx, double t_end, const std::vector<double>& t_eval);

  /// Take the stored energy at the start (the reference of the energy balance); y: the full initial state.
  void start(const double* y);
  /// The next sample time in (last sample, t_limit], or (.., t_limit) when not inclusive; false when none is left.
  bool next_sample(double t_limit, bool inclusive, double* tk) {
    if (next_sample_ >= t_eval_.size()) return false;
    const double t = t_eval_[next_sample_];
    if (t > t_limit || (!inclusive && t == t_limit)) return false;
    *tk = t;
    ++next_sample_;
    return true;
  }
  /// Record the sample at t from y, the full state there, in the context's current mode.
  void sample(double t, const double* y);
  /// Log an event of the context's current mode (the mode after it) at t; y is the full state after the reset.
  /// Throws ZenoError when events accumulate and BudgetError when Options::max_events is exceeded.
  void event(EventKind kind, double t, const double* y, bool recovered);
  /// Set the state-transition matrix of the events logged since index `first` (the matrix after the reset).
  void set_event_phi(std::size_t first, const double* phi);
  /// Time dt [s] spent in the context's current mode.
  void add_mode_time(double dt);

  /// Throws BudgetError if the run's steps exceed Options::max_steps (steps: those since the last ReInit).
  void check_steps(long steps_since_reinit, double t) const;
  /// Throws BudgetError if the solver returned this often without the run coming to an end (a loop at one t).
  void check_returns(long returns, double t) const;

  std::size_t num_events() const { return sol_.events.size(); }
  Stats& stats() { return sol_.stats; }
  /// The Solution up to t, with the state, matrix and energy there from y (the full state at t) in mode m: the
  /// complete run, or the partial Solution of an early stop. Leaves the recorder empty.
  Solution finish(const double* y, const Mode& m, double t, bool complete);

 private:
  [[noreturn]] void fail_budget(const std::string& what, double t) const;
  /// The energy columns from the integrated powers q and the stored energy now (kEnergyColumnNames).
  void energy_columns(const double* q, double stored, double* out) const;
  /// Book the contact-spring energy that a contact switch at state y takes out of (off) or puts back into (on)
  /// the stored energy while x2 > gap: eq 6 is a force law, so that energy leaves the account at the switch.
  void book_contact_release(EventKind kind, const double* y);

  const CallbackContext& ctx_;
  const std::vector<double>& t_eval_;
  std::size_t next_sample_ = 0;
  bool stick_exact_ = false;  // switched friction: a sample in stick carries x1' = -v exactly
  long max_returns_ = 0;
  double stored0_ = 0.0;
  double last_event_t_ = -1.0;
  long close_events_ = 0;
  double released_ = 0.0;  // the contact release so far [J]
  Solution sol_;
};

}  // namespace vibrodrill::detail

#include "hybrid/recorder.hpp"

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <limits>
#include <sstream>
#include <utility>

#include "vibrodrill/errors.hpp"

namespace vibrodrill::detail {
namespace {

// Map in the pages of a column's reserved memory in one call (Linux 5.14+) rather than one page fault per 4 kB as
// the samples first touch them; the contents are unchanged. Without the call, or if it fails, the pages fault in
// as before.
template <class T>
void prefault(const std::vector<T>& v) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto begin = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t first = (begin + page - 1) / page * page;
  const std::uintptr_t last = (begin + v.capacity() * sizeof(T)) / page * page;
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_POPULATE_WRITE);
#else
  (void)v;
#endif
}

// Solver returns a run may take: every step, a few per event (restarts), and some slack; saturated at the largest
// long (a scaled step budget can be that).
long returns_budget(const Options& o) {
  const double n = static_cast<double>(o.max_steps) + 4.0 * static_cast<double>(o.max_events) + 16.0;
  return n < 9.2e18 ? static_cast<long>(n) : std::numeric_limits<long>::max();
}

}  // namespace

Recorder::Recorder(const CallbackContext& ctx, double t_end, const std::vector<double>& t_eval)
    : ctx_(ctx),
      t_eval_(t_eval),
      stick_exact_(ctx.model.friction_law() == Friction::Switched),
      max_returns_(returns_budget(ctx.opt)) {
  sol_.params = ctx.model.params();
  sol_.options = ctx.opt;
  sol_.t_requested = t_end;
  // Every column's length is known: t_eval's (bounded by Options::max_samples before the run). Growing them
  // sample by sample reallocated and copied each column about 17 times for 60 001 samples and faulted in twice
  // the final memory.
  const std::size_t n = t_eval.size();
  sol_.t.reserve(n);
  sol_.y.reserve(4 * n);
  sol_.x_abs.reserve(n);
  sol_.friction.reserve(n);
  sol_.contact_force.reserve(n);
  sol_.bit_mode.reserve(n);
  sol_.contact.reserve(n);
  if (ctx.opt.energy) sol_.energy.reserve(kEnergyColumns * n);
  prefault(sol_.t), prefault(sol_.y), prefault(sol_.x_abs), prefault(sol_.friction), prefault(sol_.contact_force);
  prefault(sol_.bit_mode), prefault(sol_.contact), prefault(sol_.energy);
}

void Recorder::start(const double* y) { stored0_ = ctx_.model.stored_energy(y, ctx_.mode); }

void Recorder::sample(double t, const double* y_full) {
  const Model& model = ctx_.model;
  const Mode& mode = ctx_.mode;
  const double v = model.params().v;
  // In stick the bit moves with the drive exactly (x1' = -v, eq 3's stick branch) and every stepper keeps that
  // state exactly; an explicit pair's Hermite interpolant reproduces the constant only to rounding (its basis
  // weights sum to 1 within an ulp), so the sample restores it.
  const double y[4] = {y_full[0], y_full[1], stick_exact_ && mode.bit == BitMode::Stick ? -v : y_full[2], y_full[3]};
  sol_.t.push_back(t);
  // Element by element: a 4-element insert is a call to memmove per sample.
  for (double yi : y) sol_.y.push_back(yi);
  const Forces f = model.forces(y, mode);
  sol_.x_abs.push_back(y[0] + v * t);
  sol_.friction.push_back(f.friction);
  sol_.contact_force.push_back(std::max(0.0, f.contact));
  const Mode shown = model.reported_mode(y, mode);  // the mode itself with switched friction
  sol_.bit_mode.push_back(static_cast<std::int8_t>(shown.bit));
  sol_.contact.push_back(static_cast<std::int8_t>(shown.contact));
  if (ctx_.opt.energy) {
    double row[kEnergyColumns];
    energy_columns(y_full + 4, model.stored_energy(y, mode), row);
    for (double e : row) sol_.energy.push_back(e);
  }
}

void Recorder::energy_columns(const double* q, double stored, double* out) const {
  // q: drive work, friction, damper and contact dissipation, external work (Model::power, integrated).
  out[kDriveWork] = q[0];
  out[kFrictionDissipation] = q[1];
  out[kDamperDissipation] = q[2];
  out[kContactDissipation] = q[3];
  out[kContactRelease] = released_;
  out[kExternalWork] = q[4];
  out[kStored] = stored;
  const double balance = q[0] - q[1] - q[2] - q[3] - released_ + q[4];  // drive - losses + external work
  out[kResidual] = stored - stored0_ - balance;
}

void Recorder::book_contact_release(EventKind kind, const double* y) {
  const Params& p = ctx_.model.params();
  const double penetration = y[1] - p.gap;
  if (!(penetration > 0.0)) return;  // at or outside the gap the contact spring holds nothing
  const double spring = 0.5 * p.k0 * penetration * penetration;
  if (kind == EventKind::ContactOff) released_ += spring;  // let go at zero force above the gap (c0 > 0)
  if (kind == EventKind::ContactOn) released_ -= spring;   // re-engaged above the gap: stored again
}

void Recorder::event(EventKind kind, double t, const double* y, bool recovered) {
  const Mode& mode = ctx_.mode;
  EventLog& e = sol_.events;
  e.t.push_back(t);
  e.kind.push_back(static_cast<std::int8_t>(kind));
  e.state.insert(e.state.end(), y, y + 4);
  e.bit_mode.push_back(static_cast<std::int8_t>(mode.bit));
  e.contact.push_back(static_cast<std::int8_t>(mode.contact));
  e.recovered.push_back(recovered ? 1 : 0);
  if (ctx_.phi0 >= 0) e.phi.insert(e.phi.end(), y + ctx_.phi0, y + ctx_.phi0 + 16);
  ++sol_.stats.events;
  if (recovered) ++sol_.stats.recovered_events;
  if (ctx_.opt.energy) book_contact_release(kind, y);
  close_events_ = (t - last_event_t_ < ctx_.opt.zeno_dt) ? close_events_ + 1 : 0;
  last_event_t_ = t;
  if (close_events_ >= ctx_.opt.zeno_events) {
    std::ostringstream os;
    os.precision(12);
    os << "Zeno behaviour: " << close_events_ << " events within " << ctx_.opt.zeno_dt << " s of each other at t = "
       << t << " s in mode " << mode_name(mode) << " (last event " << event_kind_name(kind) << ")";
    throw ZenoError(os.str(), t, mode_name(mode));
  }
  if (sol_.stats.events > ctx_.opt.max_events) {
    std::ostringstream os;
    os << "event budget max_events = " << ctx_.opt.max_events << " exhausted at t = " << t << " s in mode "
       << mode_name(mode);
    fail_budget(os.str(), t);
  }
}

void Recorder::set_event_phi(std::size_t first, const double* phi) {
  for (std::size_t k = first; k < sol_.events.size(); ++k)
    std::copy(phi, phi + 16, sol_.events.phi.begin() + static_cast<std::ptrdiff_t>(16 * k));
}

void Recorder::add_mode_time(double dt) {
  Stats& s = sol_.stats;
  switch (ctx_.mode.bit) {
    case BitMode::Stick: s.time_stick += dt; break;
    case BitMode::SlipForward: s.time_slip_forward += dt; break;
    case BitMode::SlipBackward: s.time_slip_backward += dt; break;
  }
  if (ctx_.mode.contact == ContactMode::Touching) s.time_touching += dt;
}

void Recorder::check_steps(long steps_since_reinit, double t) const {
  if (sol_.stats.steps + steps_since_reinit <= ctx_.opt.max_steps) return;
  std::ostringstream os;
  os << "step budget max_steps = " << ctx_.opt.max_steps << " exhausted at t = " << t << " s in mode "
     << mode_name(ctx_.mode);
  fail_budget(os.str(), t);
}

void Recorder::check_returns(long returns, double t) const {
  if (returns > max_returns_) fail_budget("too many solver returns without progress", t);
}

void Recorder::fail_budget(const std::string& what, double t) const {
  throw BudgetError(what, t, mode_name(ctx_.mode));
}

Solution Recorder::finish(const double* y, const Mode& m, double t, bool complete) {
  for (int i = 0; i < 4; ++i) sol_.y_end[i] = y[i];
  sol_.mode_end = m;
  sol_.t_end = t;
  sol_.complete = complete;
  if (ctx_.phi0 >= 0) std::copy(y + ctx_.phi0, y + ctx_.phi0 + 16, sol_.phi_end.begin());
  if (ctx_.opt.energy) energy_columns(y + 4, ctx_.model.stored_energy(y, m), sol_.energy_end.data());
  // The columns were reserved (and populated) for every sample of t_eval; an early stop has taken fewer, and its
  // partial Solution, which the caller keeps, would hold the whole reservation (2.5 GB for 11 samples of a
  // 2^25-sample request interrupted at once). A complete run has filled its columns exactly: nothing to release.
  if (!complete) {
    sol_.t.shrink_to_fit(), sol_.y.shrink_to_fit(), sol_.x_abs.shrink_to_fit(), sol_.friction.shrink_to_fit();
    sol_.contact_force.shrink_to_fit(), sol_.bit_mode.shrink_to_fit(), sol_.contact.shrink_to_fit();
    sol_.energy.shrink_to_fit();
  }
  return std::move(sol_);
}

}  // namespace vibrodrill::detail

// The hybrid step loop. The stepper (CVODE or ARKODE ERKStep, behind detail::Stepper) runs in one-step mode so
// that every sample is taken from the interpolant of the step that contains it, after the events of that step
// are settled (a sample is never taken from the flow of a mode that an event inside the step has already left).
#include "vibrodrill/integrator.hpp"

#include <nvector/nvector_serial.h>
#include <sundials/sundials_math.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <string>

#include "fast_kernels.hpp"
#include "stepper.hpp"
#include "sundials_handles.hpp"

namespace vibrodrill {

const char* event_kind_name(EventKind k) {
  switch (k) {
    case EventKind::Stick: return "stick";
    case EventKind::Slip: return "slip";
    case EventKind::Reversal: return "reversal";
    case EventKind::ContactOn: return "contact_on";
    case EventKind::ContactOff: return "contact_off";
  }
  return "unknown";
}

namespace {

constexpr int kMaxGuards = 2 * (kBitGuards + kContactGuards);
constexpr int kEnergyStates = 5;  // integrated power flows (Model::power)

// Everything the C callbacks see. Callbacks never throw: they stash the exception and return -1.
struct Driver {
  Model model;
  Options opt;
  Mode mode;
  int nprim = 0;   // active primary guards
  int slot[kBitGuards + kContactGuards] = {};  // guard index (0-1 bit, 2-3 contact) of each active primary
  int nroot = 0;   // root functions: primaries + extremum companions; 0 when guards are checked at step ends
  int nstate = 4;  // 4, + kEnergyStates with energy accounting, + 16 with the variational equations
  int phi0 = -1;   // offset of the state-transition matrix in the state vector (-1: not integrated)
  bool step_end = false;  // the paper's Simulink-style test: guards checked at step ends only
  std::exception_ptr pending;
  std::string sundials_message;

  Driver(const Params& p, const Options& o) : model(p, o.friction, o.epsilon), opt(o) {
    // Only the guards a formulation has: the bit guards with switched friction, the contact guards with
    // event-driven contact (impact on, friction not Sign).
    if (model.has_bit_guards())
      for (int i = 0; i < kBitGuards; ++i) slot[nprim++] = i;
    if (model.has_contact_guards())
      for (int i = 0; i < kContactGuards; ++i) slot[nprim++] = kBitGuards + i;
    step_end = opt.event_location == EventLocation::StepEnd;
    nroot = step_end ? 0 : (opt.detect_grazing ? 2 * nprim : nprim);
    nstate = opt.energy ? 4 + kEnergyStates : 4;
    if (opt.variational) phi0 = nstate, nstate += 16;
  }

  // Rounding noise of primary guard i at y: a value within it of zero is zero. A slide starts with u = x1' + v
  // = 0 and u' ~ 0, and an interpolated x1' one ulp off makes u = -7e-16 m/s; read as "past zero", that restarted
  // the slide at the same t forever (found by a sweep point). 64 ulps of the terms that make up the guard.
  double guard_noise(int i, const double* y) const {
    constexpr double e = 64 * 2.220446049250313e-16;
    const Params& p = model.params();
    if (i < kBitGuards)  // u = x1' + v in a slide; threshold -+ A in stick
      return mode.bit != BitMode::Stick ? e * (std::fabs(y[2]) + p.v) : model.force_noise(y, mode);
    const double reach = std::max(p.gap, std::fabs(y[1]));
    return i == kBitGuards ? e * reach : e * (p.k0 * reach + p.c0 * std::fabs(y[3]));  // gap - x2; k0(x2-gap)+c0 x2'
  }

  // Primary guards and their time derivatives at y (4 states), in the current mode.
  void eval_guards(const double* y, double* g, double* dg) const {
    double f[4];
    model.rhs(y, mode, f);
    model.guards(y, f, mode, g, dg);
  }
};

// The callbacks read the serial vectors' data directly (NV_DATA_S): the generic N_VGetArrayPointer is a
// dispatch through the unoptimised library.
int rhs_cb(sunrealtype, N_Vector yv, N_Vector ydotv, void* data) {
  auto* d = static_cast<Driver*>(data);
  try {
    const double* y = NV_DATA_S(yv);
    double* dy = NV_DATA_S(ydotv);
    for (int i = 0; i < 4; ++i)
      if (!std::isfinite(y[i])) return 1;  // recoverable: CVODE retries with a smaller step
    d->model.rhs(y, d->mode, dy);
    if (d->opt.energy) d->model.power(y, d->mode, dy + 4);
    if (d->phi0 >= 0) {  // variational equations: Phi' = J(y) Phi in the current mode
      double J[16];
      d->model.jacobian(y, d->mode, J);
      const double* P = y + d->phi0;
      double* dP = dy + d->phi0;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          dP[i * 4 + j] = J[i * 4] * P[j] + J[i * 4 + 1] * P[4 + j] + J[i * 4 + 2] * P[8 + j] + J[i * 4 + 3] * P[12 + j];
    }
    for (int i = 0; i < 4; ++i)
      if (!std::isfinite(dy[i])) return 1;  // overflow: never hand CVODE a NaN
    return 0;
  } catch (...) {
    d->pending = std::current_exception();
    return -1;
  }
}

int jac_cb(sunrealtype, N_Vector yv, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
  auto* d = static_cast<Driver*>(data);
  try {
    double a[16];
    d->model.jacobian(NV_DATA_S(yv), d->mode, a);
    SUNMatZero(J);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) SM_ELEMENT_D(J, i, j) = a[i * 4 + j];
    // Energy rows are left zero: those states never feed back into the dynamics, so Newton still converges.
    // Variational block: d(J Phi)/dPhi is J on each column of Phi; the second-derivative terms d(J Phi)/dy are
    // left out (an inexact Newton matrix, which only slows convergence).
    if (d->phi0 >= 0)
      for (int col = 0; col < 4; ++col)
        for (int i = 0; i < 4; ++i)
          for (int k = 0; k < 4; ++k) SM_ELEMENT_D(J, d->phi0 + i * 4 + col, d->phi0 + k * 4 + col) = a[i * 4 + k];
    return 0;
  } catch (...) {
    d->pending = std::current_exception();
    return -1;
  }
}

// Root functions, all "exit when falling through zero": primaries, then (if enabled) the negated derivative of
// each primary, whose falling zero is a minimum of the primary.
int root_cb(sunrealtype, N_Vector yv, sunrealtype* gout, void* data) {
  auto* d = static_cast<Driver*>(data);
  try {
    double g[kBitGuards + kContactGuards], dg[kBitGuards + kContactGuards];
    d->eval_guards(NV_DATA_S(yv), g, dg);
    for (int k = 0; k < d->nprim; ++k) gout[k] = g[d->slot[k]];
    if (d->nroot > d->nprim)
      for (int k = 0; k < d->nprim; ++k) {
        const int i = d->slot[k];
        gout[d->nprim + k] = dg[i] == 0.0 && g[i] == 1.0 ? 1.0 : -dg[i];
      }
    return 0;
  } catch (...) {
    d->pending = std::current_exception();
    return -1;
  }
}

void err_cb(int, const char*, const char* function, char* msg, void* data) {
  auto* d = static_cast<Driver*>(data);
  try {
    d->sundials_message = std::string(function) + ": " + msg;
  } catch (...) {
  }
}

class Run {
 public:
  Run(const Params& p, const Options& o, double t_end, const State& y0, const std::vector<double>& t_eval)
      : d_(p, o), t_end_(t_end), t_eval_(t_eval) {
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
    sol_.params = p;
    sol_.options = o;
    sol_.t_end = t_end;
    setup(y0);
  }

  Solution run();

 private:
  void setup(const State& y0);
  void reinit(double t);
  void interpolate(double t, N_Vector out);
  void emit_samples_until(double t_limit, bool inclusive, const double* y_at_limit);
  void push_sample(double t, const double* y);
  double locate_crossing(int guard, double t_lo, double t_hi);
  bool apply_events(double t, double* y, const bool* fired, bool recovered);
  void apply_saltation(const double* y_before, const Mode& before, double* y, const bool* fired);
  BitMode mode_at_rest(const double* y) const;
  void record_event(EventKind kind, double t, const double* y, bool recovered);
  void add_mode_time(double dt);
  [[noreturn]] void fail_budget(const std::string& what, double t) const {
    throw BudgetError(what, t, mode_name(d_.mode));
  }

  Driver d_;
  double t_end_;
  std::vector<double> t_eval_;
  std::size_t next_sample_ = 0;
  Solution sol_;
  double t_ = 0.0;  // time of the last settled point
  double last_event_t_ = -1.0;
  long close_events_ = 0;
  double stored0_ = 0.0;
  double last_close_root_t_ = -1.0;
  detail::ContextPtr ctx_;
  detail::VectorPtr y_, work_, atol_;
  std::unique_ptr<detail::Stepper> stepper_;  // declared last: freed before the vectors and the context
};

void Run::setup(const State& y0) {
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0)
    throw SolverError("SUNContext_Create failed", 0, "", "SUNContext_Create", "");
  ctx_.reset(ctx);
  y_.reset(N_VNew_Serial(d_.nstate, ctx));
  work_.reset(N_VNew_Serial(d_.nstate, ctx));
  atol_.reset(N_VNew_Serial(d_.nstate, ctx));
  if (!y_ || !work_ || !atol_) throw SolverError("N_VNew_Serial failed", 0, "", "N_VNew_Serial", "");
  // Optimised kernels under the library (Debian builds SUNDIALS at -O0, see fast_kernels.hpp); every vector
  // the solvers clone from y_ inherits them.
  if (d_.opt.optimised_kernels)
    for (N_Vector v : {y_.get(), work_.get(), atol_.get()}) detail::use_fast_vector_ops(v);
  double* y = N_VGetArrayPointer(y_.get());
  double* at = N_VGetArrayPointer(atol_.get());
  for (int i = 0; i < d_.nstate; ++i) y[i] = i < 4 ? y0[i] : 0.0;
  if (d_.phi0 >= 0)
    for (int i = 0; i < 4; ++i) y[d_.phi0 + i * 5] = 1.0;  // Phi(0) = identity
  // Energy states are in J: scale the state tolerance by the static friction force (J per m of state).
  for (int i = 0; i < d_.nstate; ++i)
    at[i] = (i < 4 || (d_.phi0 >= 0 && i >= d_.phi0)) ? d_.opt.atol : d_.opt.atol * d_.model.params().static_friction();
  d_.mode = d_.model.initial_mode(y);
  if (d_.mode.bit == BitMode::Stick) y[2] = -d_.model.params().v;  // exactly at rest

  detail::StepperConfig c;
  c.options = &d_.opt;
  c.ctx = ctx;
  c.y0 = y_.get();
  c.atol = atol_.get();
  c.t0 = 0.0;
  c.t_stop = t_end_;
  c.nroot = d_.nroot;
  c.rhs = rhs_cb;
  c.jac = jac_cb;
  c.root = root_cb;
  c.err = err_cb;
  c.user_data = &d_;
  c.mode = &d_.mode;
  c.pending = &d_.pending;
  c.message = &d_.sundials_message;
  stepper_ = is_explicit(d_.opt.method) ? detail::make_erk_stepper(c) : detail::make_cvode_stepper(c);
}

void Run::reinit(double t) {
  // adds the counters first: the libraries reset theirs
  stepper_->reinit(t, y_.get(), sol_.stats, 1.0 / d_.model.fastest_rate(N_VGetArrayPointer(y_.get()), d_.mode));
  ++sol_.stats.reinits;
}

void Run::interpolate(double t, N_Vector out) { stepper_->dky(t, out); }

void Run::push_sample(double t, const double* y_full) {
  // In stick the bit moves with the drive exactly (x1' = -v, eq 3's stick branch) and every stepper keeps that
  // state exactly; an explicit pair's Hermite interpolant reproduces the constant only to rounding (its basis
  // weights sum to 1 within an ulp), so the sample restores it.
  double y[4] = {y_full[0], y_full[1], y_full[2], y_full[3]};
  if (d_.model.friction_law() == Friction::Switched && d_.mode.bit == BitMode::Stick) y[2] = -d_.model.params().v;
  sol_.t.push_back(t);
  sol_.y.insert(sol_.y.end(), y, y + 4);
  const Forces f = d_.model.forces(y, d_.mode);
  sol_.x_abs.push_back(y[0] + d_.model.params().v * t);
  sol_.friction.push_back(f.friction);
  sol_.contact_force.push_back(std::max(0.0, f.contact));
  const Mode shown = d_.model.reported_mode(y, d_.mode);  // the mode itself with switched friction
  sol_.bit_mode.push_back(static_cast<std::int8_t>(shown.bit));
  sol_.contact.push_back(static_cast<std::int8_t>(shown.contact));
  if (d_.opt.energy) {
    const double* q = y_full + 4;
    const double stored = d_.model.stored_energy(y, d_.mode);
    sol_.energy.insert(sol_.energy.end(), q, q + kEnergyStates);
    sol_.energy.push_back(stored);
    const double balance = q[0] - q[1] - q[2] - q[3] + q[4];  // drive work - dissipation + external work
    sol_.energy.push_back(stored - stored0_ - balance);
  }
}


void Run::add_mode_time(double dt) {
  Stats& s = sol_.stats;
  switch (d_.mode.bit) {
    case BitMode::Stick: s.time_stick += dt; break;
    case BitMode::SlipForward: s.time_slip_forward += dt; break;
    case BitMode::SlipBackward: s.time_slip_backward += dt; break;
  }
  if (d_.mode.contact == ContactMode::Touching) s.time_touching += dt;
}

// Samples in (t_, t_limit] (or (t_, t_limit) when not inclusive) from the interpolant of the current step.
void Run::emit_samples_until(double t_limit, bool inclusive, const double* y_at_limit) {
  while (next_sample_ < t_eval_.size()) {
    const double tk = t_eval_[next_sample_];
    if (tk > t_limit || (!inclusive && tk == t_limit)) break;
    if (tk == t_limit) {
      push_sample(tk, y_at_limit);
    } else {
      interpolate(tk, work_.get());
      push_sample(tk, N_VGetArrayPointer(work_.get()));
    }
    ++next_sample_;
  }
}

// The time in [t_lo, t_hi] where primary guard `guard` falls through zero, on the interpolant of the last step
// (Illinois false position). Returns the exit side of the bracket, where the guard is <= 0.
double Run::locate_crossing(int guard, double t_lo, double t_hi) {
  double g[kBitGuards + kContactGuards], dg[kBitGuards + kContactGuards];
  auto eval = [&](double t) {
    interpolate(t, work_.get());
    d_.eval_guards(N_VGetArrayPointer(work_.get()), g, dg);
    return g[guard];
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

void Run::record_event(EventKind kind, double t, const double* y, bool recovered) {
  EventLog& e = sol_.events;
  e.t.push_back(t);
  e.kind.push_back(static_cast<std::int8_t>(kind));
  e.state.insert(e.state.end(), y, y + 4);
  e.bit_mode.push_back(static_cast<std::int8_t>(d_.mode.bit));
  e.contact.push_back(static_cast<std::int8_t>(d_.mode.contact));
  e.recovered.push_back(recovered ? 1 : 0);
  if (d_.phi0 >= 0) {
    const double* P = N_VGetArrayPointer(y_.get()) + d_.phi0;
    e.phi.insert(e.phi.end(), P, P + 16);
  }
  ++sol_.stats.events;
  if (recovered) ++sol_.stats.recovered_events;
  close_events_ = (t - last_event_t_ < d_.opt.zeno_dt) ? close_events_ + 1 : 0;
  last_event_t_ = t;
  if (close_events_ >= d_.opt.zeno_events) {
    std::ostringstream os;
    os.precision(12);
    os << "Zeno behaviour: " << close_events_ << " events within " << d_.opt.zeno_dt << " s of each other at t = " << t
       << " s in mode " << mode_name(d_.mode) << " (last event " << event_kind_name(kind) << ")";
    throw ZenoError(os.str(), t, mode_name(d_.mode));
  }
  if (sol_.stats.events > d_.opt.max_events) {
    std::ostringstream os;
    os << "event budget max_events = " << d_.opt.max_events << " exhausted at t = " << t << " s in mode "
       << mode_name(d_.mode);
    fail_budget(os.str(), t);
  }
}

// Which way the bit goes from rest (u = 0) at state y: the force balance a moment ahead, so that a tangency (A
// touching -threshold and turning back) sticks instead of starting a slide whose exit guard would sit on zero and
// then leave it on the wrong side unseen.
constexpr double kRestLookahead = 1e-6;  // [s]

BitMode Run::mode_at_rest(const double* y) const {
  const Mode stick{BitMode::Stick, d_.mode.contact};
  double f[4], g[kBitGuards + kContactGuards], dg[kBitGuards + kContactGuards];
  d_.model.rhs(y, stick, f);
  d_.model.guards(y, f, stick, g, dg);  // g[0] = threshold - A, g[1] = threshold + A
  // Look ahead by kRestLookahead: a slide that would turn back within it never reaches a bit velocity that
  // x1' = u - v can even represent (u stays below ~1e-12 m/s next to v), so it is merged into the stick.
  // The other way round, a force that will exceed the threshold within the window but is still inside it now
  // (beyond rounding) means a stick first: a slide started now would decelerate, dip below u = 0 and be stopped
  // at once, the same decision again at the same t, forever (found by a sweep point: the step budget ran out at
  // a constant t). The stick's exit is its force guard, which leaves zero at a rate, and fires within the window.
  const double ahead0 = g[0] + kRestLookahead * dg[0], ahead1 = g[1] + kRestLookahead * dg[1];
  // Both guards must be inside beyond rounding for that stick (it must start with both exits ahead of it).
  const double noise = d_.model.force_noise(y, stick);
  const bool inside = g[0] > noise && g[1] > noise;
  if (ahead0 < 0.0 && ahead0 <= ahead1) return inside ? BitMode::Stick : BitMode::SlipForward;
  if (ahead1 < 0.0) return inside ? BitMode::Stick : BitMode::SlipBackward;
  return BitMode::Stick;
}

// The saltation matrix of the switch just applied (y_before in mode `before` -> y in the current mode), applied to
// the state-transition matrix: S = R + (f+ - R f-) grad(g)^T / (grad(g) . f-), with g the guard that fired and R the
// Jacobian of the reset (sticking fixes x1' = -v, so it zeroes that row). Guards are affine in the state, so their
// gradient by central differences is exact to rounding. Simultaneous switches use the first guard that fired.
void Run::apply_saltation(const double* y_before, const Mode& before, double* y, const bool* fired) {
  int guard = -1;
  for (int i = 0; i < kBitGuards + kContactGuards && guard < 0; ++i)
    if (fired[i]) guard = i;
  if (guard < 0) return;
  double fm[4], fp[4], grad[4], g[kBitGuards + kContactGuards], dg[kBitGuards + kContactGuards];
  d_.model.rhs(y_before, before, fm);
  d_.model.rhs(y, d_.mode, fp);
  for (int j = 0; j < 4; ++j) {
    double yp[4] = {y_before[0], y_before[1], y_before[2], y_before[3]}, ym[4];
    std::copy(yp, yp + 4, ym);
    const double h = 1e-6 * std::max(1.0, std::fabs(y_before[j]));
    yp[j] += h, ym[j] -= h;
    d_.model.guards(yp, fm, before, g, dg);
    const double gp = g[guard];
    d_.model.guards(ym, fm, before, g, dg);
    grad[j] = (gp - g[guard]) / (2 * h);
  }
  double R[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  if (d_.mode.bit == BitMode::Stick && before.bit != BitMode::Stick) R[10] = 0.0;  // x1' := -v
  double rate = 0.0, Rfm[4];
  for (int i = 0; i < 4; ++i) rate += grad[i] * fm[i];
  for (int i = 0; i < 4; ++i) Rfm[i] = R[i * 4] * fm[0] + R[i * 4 + 1] * fm[1] + R[i * 4 + 2] * fm[2] + R[i * 4 + 3] * fm[3];
  double S[16];
  const bool tangent = !(std::fabs(rate) > 1e-12 * (std::fabs(grad[0] * fm[0]) + std::fabs(grad[1] * fm[1]) +
                                                   std::fabs(grad[2] * fm[2]) + std::fabs(grad[3] * fm[3]) + 1e-300));
  if (tangent) ++sol_.stats.grazing_saltations;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) S[i * 4 + j] = R[i * 4 + j] + (tangent ? 0.0 : (fp[i] - Rfm[i]) * grad[j] / rate);
  double* P = y + d_.phi0;
  double out[16];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      out[i * 4 + j] = S[i * 4] * P[j] + S[i * 4 + 1] * P[4 + j] + S[i * 4 + 2] * P[8 + j] + S[i * 4 + 3] * P[12 + j];
  std::copy(out, out + 16, P);
}

// The reset map. Contact first (it changes the friction threshold), then the bit, then a consistency pass
// so that the new mode is valid at the state. Returns true when CVODE must be reinitialised.
bool Run::apply_events(double t, double* y, const bool* fired, bool recovered) {
  const Params& p = d_.model.params();
  bool changed = false;
  if (p.impact) {
    const double formula = d_.model.contact_law(y);
    if (d_.mode.contact == ContactMode::Free) {
      // x2 reached the gap moving in, or (above the gap) the force of eq 6 turned compressive.
      const bool on = (fired[2] && y[3] > 0.0) || (fired[3] && y[1] >= p.gap && formula >= 0.0);
      if (on) {
        d_.mode.contact = ContactMode::Touching;
        record_event(EventKind::ContactOn, t, y, recovered);
        changed = true;
      }
    } else if (fired[2]) {
      d_.mode.contact = ContactMode::Free;
      record_event(EventKind::ContactOff, t, y, recovered);
      changed = true;
    }
  }
  const double v1_before = y[2];
  switch (d_.mode.bit) {
    case BitMode::SlipForward:
    case BitMode::SlipBackward:
      if (fired[0]) {
        y[2] = -p.v;  // project onto u = 0 exactly
        const BitMode next = mode_at_rest(y);
        if (next == BitMode::Stick) {
          d_.mode.bit = BitMode::Stick;
          record_event(EventKind::Stick, t, y, recovered);
          changed = true;
        } else if (next != d_.mode.bit) {
          d_.mode.bit = next;
          record_event(EventKind::Reversal, t, y, recovered);
          changed = true;
        } else {
          y[2] = v1_before;  // tangency: the applied force carries the bit on in the same direction
        }
      }
      break;
    case BitMode::Stick:
      if (fired[0] || fired[1]) {
        d_.mode.bit = fired[0] ? BitMode::SlipForward : BitMode::SlipBackward;
        record_event(EventKind::Slip, t, y, recovered);
        changed = true;
      }
      break;
  }
  if (d_.mode.bit == BitMode::Stick) {
    // Consistency: a stick whose threshold is exceeded, or is being reached (e.g. the contact just changed the
    // threshold), slips at once; a guard that starts on zero is inactive in CVODE, so that crossing would be lost.
    const BitMode next = mode_at_rest(y);
    if (next != BitMode::Stick) {
      d_.mode.bit = next;
      record_event(EventKind::Slip, t, y, recovered);
      changed = true;
    }
  }
  return changed;
}

Solution Run::run() {
  detail::Stepper& stepper = *stepper_;
  double* y = N_VGetArrayPointer(y_.get());
  stored0_ = d_.model.stored_energy(y, d_.mode);
  emit_samples_until(0.0, true, y);
  int rootsfound[kMaxGuards];
  const long max_returns = d_.opt.max_steps + 4 * d_.opt.max_events + 16;
  for (long returns = 0;; ++returns) {
    if (returns > max_returns) fail_budget("too many solver returns without progress", t_);
    double tret = t_;
    const detail::StepOutcome outcome = stepper.step(t_end_, y_.get(), &tret);
    if (outcome == detail::StepOutcome::CloseRoots) {
      // A guard evaluated to exactly 0 at the last root and just after it (a companion whose value is a
      // difference of nearly equal forces near an equilibrium). The library refuses to continue; restarting at
      // the last settled point lets its start-up check deactivate that guard until it leaves zero. Once per t.
      if (t_ == last_close_root_t_) stepper.fail_close_roots();
      last_close_root_t_ = t_;
      ++sol_.stats.root_restarts;
      interpolate(t_, y_.get());  // the step wrote into y_ while checking: restore y(t_)
      reinit(t_);
      continue;
    }
    if (sol_.stats.steps + stepper.steps() > d_.opt.max_steps) {
      std::ostringstream os;
      os << "step budget max_steps = " << d_.opt.max_steps << " exhausted at t = " << tret << " s in mode "
         << mode_name(d_.mode);
      fail_budget(os.str(), tret);
    }
    bool fired[kBitGuards + kContactGuards] = {};
    bool any = false, recovered = false;
    double t_event = tret;
    if (outcome == detail::StepOutcome::Root) {
      stepper.root_info(rootsfound);
      for (int k = 0; k < d_.nprim; ++k)
        if (rootsfound[k] != 0) fired[d_.slot[k]] = any = true;
      if (d_.nroot > d_.nprim) {
        // An extremum of a guard lies inside any excursion of that guard through zero, so the companion's sign
        // change makes the root search (which watches every function while it narrows in on a root) land in
        // the excursion and report the primary crossing itself. Should the search still stop at the extremum
        // with the guard already past zero, locate the crossing here on the step's interpolant.
        double g[kBitGuards + kContactGuards], dg[kBitGuards + kContactGuards];
        d_.eval_guards(y, g, dg);
        const Params& p = d_.model.params();
        int missed = -1;
        double t_missed = tret;
        for (int k = 0; k < d_.nprim; ++k) {
          if (rootsfound[d_.nprim + k] == 0) continue;
          ++sol_.stats.extremum_roots;
          const int i = d_.slot[k];
          if (!(g[i] < -d_.guard_noise(i, y))) continue;
          // Above-gap re-contact guard only counts above the gap.
          if (i == 3 && d_.mode.contact == ContactMode::Free && y[1] < p.gap) continue;
          const double t_lo = std::max(t_, stepper.current_time() - stepper.last_step());
          const double tc = locate_crossing(i, t_lo, tret);
          if (missed < 0 || tc < t_missed) missed = i, t_missed = tc;
        }
        if (missed >= 0 && t_missed < tret) {
          std::fill(fired, fired + kBitGuards + kContactGuards, false);
          fired[missed] = any = recovered = true;
          t_event = t_missed;
          interpolate(t_event, y_.get());
        } else if (missed >= 0) {
          fired[missed] = any = recovered = true;
        }
      }
    } else if (d_.step_end && d_.nprim > 0) {
      // The paper's Simulink test (section 4.1): the guards' signs at the step end only; a guard that has
      // fallen below zero switches the mode here, at the end of the step, without locating the crossing.
      double g[kBitGuards + kContactGuards], dg[kBitGuards + kContactGuards];
      d_.eval_guards(y, g, dg);
      for (int k = 0; k < d_.nprim; ++k)
        if (g[d_.slot[k]] < 0.0) fired[d_.slot[k]] = any = true;
    }
    if (!any && d_.model.has_bit_guards() && d_.mode.bit != BitMode::Stick) {
      // Safety net: a slide whose velocity has the wrong sign at a step end has lost its exit crossing (it
      // can only happen through rounding at a tangency); treat it as the stop it must have been, here.
      const double u = y[2] + d_.model.params().v;
      if (d_.mode.bit == BitMode::SlipForward ? u < -d_.opt.atol : u > d_.opt.atol) fired[0] = any = recovered = true;
    }
    emit_samples_until(t_event, !any, y);
    add_mode_time(t_event - t_);
    t_ = t_event;
    if (any) {
      double y_before[4] = {y[0], y[1], y[2], y[3]};
      const Mode mode_before = d_.mode;
      const std::size_t n_events_before = sol_.events.size();
      const bool changed = apply_events(t_event, y, fired, recovered);
      if (d_.phi0 >= 0 && changed) {
        apply_saltation(y_before, mode_before, y, fired);
        for (std::size_t k = n_events_before; k < sol_.events.size(); ++k)  // the matrix after the reset
          std::copy(y + d_.phi0, y + d_.phi0 + 16, sol_.events.phi.begin() + static_cast<std::ptrdiff_t>(16 * k));
      }
      emit_samples_until(t_event, true, y);  // a sample exactly at an event carries the new mode
      if (changed || recovered) reinit(t_event);
    }
    // Without bit modes (regularised or sign friction) the mode only labels the time spent, from the sign of
    // the bit velocity at the step end.
    if (!d_.model.has_bit_guards()) d_.mode = d_.model.reported_mode(y, d_.mode);
    if (outcome == detail::StepOutcome::StopTime || t_ >= t_end_) break;
  }
  emit_samples_until(t_end_, true, y);
  stepper.add_counters(sol_.stats);
  for (int i = 0; i < 4; ++i) sol_.y_end[i] = y[i];
  sol_.mode_end = d_.mode;
  if (d_.phi0 >= 0) std::copy(y + d_.phi0, y + d_.phi0 + 16, sol_.phi_end.begin());
  if (d_.opt.energy) {
    const double* q = y + 4;
    const double stored = d_.model.stored_energy(y, d_.mode);
    for (int i = 0; i < kEnergyStates; ++i) sol_.energy_end[i] = q[i];
    sol_.energy_end[5] = stored;
    sol_.energy_end[6] = stored - stored0_ - (q[0] - q[1] - q[2] - q[3] + q[4]);
  }
  return std::move(sol_);
}

}  // namespace

Solution simulate(const Params& params, const Options& options, double t_end, const State& y0,
                  const std::vector<double>& t_eval) {
  params.validate();
  options.validate();
  Run run(params, options, t_end, y0, t_eval);
  return run.run();
}

}  // namespace vibrodrill

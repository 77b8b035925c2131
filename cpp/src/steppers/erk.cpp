// ARKODE ERKStep behind the Stepper interface: explicit embedded Runge-Kutta pairs with ARKODE's own root finding
// and Hermite dense output, adaptive (error-controlled) or with a fixed step.
#include <arkode/arkode.h>
#include <arkode/arkode_butcher_erk.h>
#include <arkode/arkode_erkstep.h>
#include <sundials/sundials_config.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include "steppers/stepper.hpp"
#include "sundials/handles.hpp"

namespace vibrodrill::detail {
namespace {

// SUNDIALS before 6.6.1 takes any ERK table whose last c is 1 for first-same-as-last (llnl/sundials#311): it
// reuses the last stage as f(t_{n+1}, y_{n+1}) without checking that the last row of A is b. Verner 6(5)
// (c_8 = 1, row 8 of A not b) then starts each step from a stale derivative and converges at order 3; Fehlberg
// 7(8) (c_13 = 1) likewise.
#define VIBRODRILL_ERK_FSAL_BUG                                                                               \
  (SUNDIALS_VERSION_MAJOR < 6 || (SUNDIALS_VERSION_MAJOR == 6 && (SUNDIALS_VERSION_MINOR < 6 ||            \
                                                                   (SUNDIALS_VERSION_MINOR == 6 &&         \
                                                                    SUNDIALS_VERSION_PATCH < 1))))

struct ButcherTableDeleter {
  void operator()(ARKodeButcherTable b) const { ARKodeButcherTable_Free(b); }
};
using ButcherTablePtr = std::unique_ptr<std::remove_pointer_t<ARKodeButcherTable>, ButcherTableDeleter>;

/// Null if the library's table `id` is read right (its last c is not 1, or its last row of A is b). Else the
/// table with one stage appended that is the step's result itself: c = 1, its row of A = b, zero weights in b and
/// in the embedding. The method's solution and error estimate are unchanged, and the table is now truly
/// first-same-as-last, so the check that misfires (c_last = 1) is right: the appended stage is f(t_{n+1},
/// y_{n+1}) and becomes the next step's first stage. Cost: s new right-hand sides a step, as the original s-stage
/// pair makes when it is not taken for FSAL.
ButcherTablePtr with_fsal_stage_if_misread(ARKODE_ERKTableID id) {
  const ButcherTablePtr b(ARKodeButcherTable_LoadERK(id));
  if (!b) throw std::bad_alloc();
  const int s = b->stages;
  bool last_row_is_b = true;
  for (int j = 0; j < s; ++j) last_row_is_b = last_row_is_b && b->A[s - 1][j] == b->b[j];
  if (b->c[s - 1] != 1.0 || last_row_is_b) return nullptr;
  const std::size_t n = static_cast<std::size_t>(s) + 1;
  std::vector<double> A(n * n, 0.0), c(n, 0.0), w(n, 0.0), d(n, 0.0);  // A row-major, as Create takes it
  for (int i = 0; i < s; ++i) {
    const auto row = static_cast<std::size_t>(i);
    for (int j = 0; j < i; ++j) A[row * n + static_cast<std::size_t>(j)] = b->A[i][j];
    c[row] = b->c[i], w[row] = b->b[i], d[row] = b->d[i];
  }
  for (int j = 0; j < s; ++j) A[(n - 1) * n + static_cast<std::size_t>(j)] = b->b[j];
  c[n - 1] = 1.0;
  ButcherTablePtr out(ARKodeButcherTable_Create(s + 1, b->q, b->p, c.data(), A.data(), w.data(), d.data()));
  if (!out) throw std::bad_alloc();
  return out;
}

// ARKODE 6.4's Hermite dense output of the last step, evaluated here. The library's ERKStepGetDky redoes the
// interpolant's interior right-hand side on every call (its quartic needs f at t_new - h/3, the quintic also at
// t_new - 2h/3) and runs -O0 code around one linear combination: per 1-ms sample that was about 80 ns and one
// right-hand side. Here a step's data are completed once, at its first sample, and each sample is one five- or
// six-term combination. The data are the library's: y and f at both ends of the step (f from the same
// right-hand side at the same state: ERKStep's first-same-as-last stage is f(t_new, y_new) exactly), the interior
// f from the same cubic (and quartic); the formulas are arkInterpEvaluate_Hermite's (degrees 4 and 5) term for
// term, in its order and summed as N_VLinearCombination sums, so every sample is the library's bit for bit
// (tests/cpp/test_samples.cpp compares whole runs against Options::own_dense_output = false).
class HermiteSteps {
 public:
  HermiteSteps(const StepperConfig& c, int degree) : cfg_(c), degree_(degree) {
    const sunindextype n = N_VGetLength(c.y0);
    n_ = static_cast<std::size_t>(n);
    for (VectorPtr* v : {&yold_, &ynew_, &fold_, &fnew_, &fa_, &fb_, &work_}) *v = c.library->vector(n);
    out_.resize(n_);
  }

  /// The right-hand sides evaluated here since the last call (they count in Stats::rhs_evals like the library's).
  long take_rhs_evals() { return std::exchange(rhs_evals_, 0L); }

  /// Whether the steps are followed: from a sample on, until kIdleSteps steps have passed without one (an
  /// events-only run, or samples sparser than the steps, would pay two library queries and a state copy a step
  /// for little). The first sampled step after a pause is the library's.
  bool active() const { return active_; }

  /// (Re)started at (t, y): the first step's old end.
  void start(double t, N_Vector y) {
    if (!active_) return;
    std::copy_n(NV_DATA_S(y), n_, data(ynew_));
    tnew_ = t, h_ = 0.0;
    new_known_ = true, fnew_done_ = false, old_known_ = false;
    mode_ = *cfg_.mode;
  }

  /// After a step() return at t with state y; t_cur and h_last: the library's clock and its last step.
  void on_step(StepOutcome outcome, N_Vector y, double t, double t_cur, double h_last) {
    if (++idle_steps_ > kIdleSteps) {
      active_ = false;
      return;
    }
    if (t_cur != tnew_) {  // a new internal step: its start is the last one's end
      std::swap(yold_, ynew_), std::swap(fold_, fnew_);
      old_known_ = new_known_, fold_done_ = fnew_done_, old_mode_ = mode_;
      told_ = tnew_, tnew_ = t_cur, h_ = h_last;
      new_known_ = fnew_done_ = interior_done_ = false;
      mode_ = *cfg_.mode;
    }
    // The state at the step's end is returned exactly when the return is there (not at a root inside the step).
    if (!new_known_ && outcome != StepOutcome::Root && t == tnew_) {
      std::copy_n(NV_DATA_S(y), n_, data(ynew_));
      new_known_ = true;
    }
  }

  /// The state at t in [t_old, t_new], or null when this step's data are not all known here.
  const double* at(double t) {
    idle_steps_ = 0;
    if (!active_) {
      active_ = true;
      new_known_ = false, tnew_ = std::numeric_limits<double>::quiet_NaN();  // the next step's start is unknown
      return nullptr;
    }
    if (!(old_known_ && new_known_ && *cfg_.mode == mode_ && t >= told_ && t <= tnew_)) return nullptr;
    if (!fold_done_) {  // f at the step's start, in the mode the library evaluated it in
      if (!(old_mode_ == mode_) || !rhs(told_, yold_, fold_)) return nullptr;
      fold_done_ = true;
    }
    if (!fnew_done_) {
      if (!rhs(tnew_, ynew_, fnew_)) return nullptr;
      fnew_done_ = true;
    }
    if (!interior_done_) {
      if (!interior()) return nullptr;
      interior_done_ = true;
    }
    evaluate(degree_, (t - tnew_) / h_, out_.data());
    return out_.data();
  }

 private:
  // The serial vectors' data directly: N_VGetArrayPointer is a dispatch through the unoptimised library.
  static double* data(const VectorPtr& v) { return NV_DATA_S(v.get()); }

  bool rhs(double t, const VectorPtr& y, const VectorPtr& f) {
    ++rhs_evals_;
    return cfg_.rhs(t, y.get(), f.get(), cfg_.user_data) == 0;
  }

  // The interior right-hand sides as the library's recursion leaves them: the quartic's fa at tau = -1/3 from
  // the cubic; the quintic's fb at tau = -2/3 from the quartic, whose own evaluation recomputes fa from the cubic
  // last (so the quintic combines that fa).
  bool interior() {
    const double third = -1.0 / 3.0, h = h_;
    evaluate(3, third, data(work_));
    if (!rhs(tnew_ - h / 3.0, work_, fa_)) return false;
    if (degree_ < 5) return true;
    evaluate(4, -2.0 / 3.0, data(work_));
    return rhs(tnew_ - h * 2.0 / 3.0, work_, fb_);
  }

  // The Hermite polynomial of degree q at tau = (t - t_new) / h: arkInterpEvaluate_Hermite's d = 0 coefficients.
  void evaluate(int q, double tau, double* out) const {
    const double tau2 = tau * tau, tau3 = tau * tau2, tau4 = tau * tau3, tau5 = tau * tau4, h = h_;
    double a[6];
    const double* x[6] = {data(yold_), data(ynew_), data(fold_), data(fnew_), data(fa_), data(fb_)};
    if (q == 3) {
      a[0] = 3.0 * tau2 + 2.0 * tau3;
      a[1] = 1.0 - 3.0 * tau2 - 2.0 * tau3;
      a[2] = h * (tau2 + tau3);
      a[3] = h * (tau + 2.0 * tau2 + tau3);
    } else if (q == 4) {
      a[0] = -6.0 * tau2 - 16.0 * tau3 - 9.0 * tau4;
      a[1] = 1.0 + 6.0 * tau2 + 16.0 * tau3 + 9.0 * tau4;
      a[2] = h * 0.25 * (-5.0 * tau2 - 14.0 * tau3 - 9.0 * tau4);
      a[3] = h * (tau + 2.0 * tau2 + tau3);
      a[4] = h * 27.0 * 0.25 * (-tau4 - 2.0 * tau3 - tau2);
    } else {
      a[0] = 54.0 * tau5 + 135.0 * tau4 + 110.0 * tau3 + 30.0 * tau2;
      a[1] = 1.0 - a[0];
      a[2] = h / 4.0 * (27.0 * tau5 + 63.0 * tau4 + 49.0 * tau3 + 13.0 * tau2);
      a[3] = h / 4.0 * (27.0 * tau5 + 72.0 * tau4 + 67.0 * tau3 + 26.0 * tau2 + 4.0 * tau);
      a[4] = h / 4.0 * (81.0 * tau5 + 189.0 * tau4 + 135.0 * tau3 + 27.0 * tau2);
      a[5] = h / 4.0 * (81.0 * tau5 + 216.0 * tau4 + 189.0 * tau3 + 54.0 * tau2);
    }
    const int terms = q + 1;
    for (std::size_t j = 0; j < n_; ++j) {  // N_VLinearCombination's order: a0 x0, then + a_i x_i
      double z = a[0] * x[0][j];
      for (int i = 1; i < terms; ++i) z += a[i] * x[i][j];
      out[j] = z;
    }
  }

  const StepperConfig& cfg_;
  int degree_;
  std::size_t n_ = 0;
  VectorPtr yold_, ynew_, fold_, fnew_, fa_, fb_, work_;
  std::vector<double> out_;
  double told_ = 0.0, tnew_ = 0.0, h_ = 0.0;
  static constexpr int kIdleSteps = 4;
  long rhs_evals_ = 0;
  int idle_steps_ = 0;  // steps since the last sample
  bool active_ = false;
  bool old_known_ = false, new_known_ = false, fold_done_ = false, fnew_done_ = false, interior_done_ = false;
  Mode mode_, old_mode_;  // the modes of the step's end and start
};

class ErkStepper final : public Stepper {
 public:
  explicit ErkStepper(const StepperConfig& c) : Stepper(c, VIBRODRILL_STEPPER_API(ERKStep, ARK_, ERKStepEvolve)) {
    const Options& o = *c.options;
    erk_.reset(ERKStepCreate(c.rhs, c.t0, c.y0, c.library->context()));
    attach(erk_.get(), "ERKStepCreate");
    set_table(mem_);
    if (o.fixed_step > 0) check(ERKStepSetFixedStep(mem_, o.fixed_step), "ERKStepSetFixedStep");
    configure();
    // ERKStep's Hermite degree: the method's order less one, at most 5 (Dormand-Prince 4, Verner and Fehlberg 5).
    if (o.own_dense_output) {
      hermite_ = std::make_unique<HermiteSteps>(cfg_, o.method == Method::DormandPrince ? 4 : 5);
      hermite_->start(c.t0, c.y0);
    }
  }

  // A second ERKStep with the same pair and tolerances and no root functions (so no guard can fire inside the
  // re-step, and the main integrator's step and dense output stay as they are for the samples before the event).
  bool restep(double t0, N_Vector y0, double t1, N_Vector out, Stats& totals) override {
    const double h = t1 - t0;
    if (!(h > 16.0 * SUN_UNIT_ROUNDOFF * std::max(1.0, std::fabs(t1)))) return false;
    if (!restep_) {
      restep_.reset(ERKStepCreate(cfg_.rhs, t0, y0, cfg_.library->context()));
      if (!restep_) throw std::bad_alloc();
      void* m = restep_.get();
      check(ERKStepSetErrHandlerFn(m, cfg_.err, cfg_.user_data), "ERKStepSetErrHandlerFn");
      set_table(m);
      check(ERKStepSetUserData(m, cfg_.user_data), "ERKStepSetUserData");
      check(ERKStepSVtolerances(m, cfg_.options->rtol, cfg_.atol), "ERKStepSVtolerances");
      check(ERKStepSetMaxNumSteps(m, -1L), "ERKStepSetMaxNumSteps");
    } else {
      check(ERKStepReInit(restep_.get(), cfg_.rhs, t0, y0), "ERKStepReInit");
    }
    void* m = restep_.get();
    // One step of exactly h where it passes the error test (h is shorter than the step the main integrator took
    // and accepted from the same state); with a fixed step, exactly one step of h, as the method would take.
    if (cfg_.options->fixed_step > 0)
      check(ERKStepSetFixedStep(m, h), "ERKStepSetFixedStep");
    else
      check(ERKStepSetInitStep(m, h), "ERKStepSetInitStep");
    check(ERKStepSetStopTime(m, t1), "ERKStepSetStopTime");
    sunrealtype t = t0;
    const int flag = ERKStepEvolve(m, t1, out, &t, ARK_NORMAL);
    long steps = 0, rhs = 0, fails = 0;
    ERKStepGetNumSteps(m, &steps);
    ERKStepGetNumRhsEvals(m, &rhs);
    ERKStepGetNumErrTestFails(m, &fails);
    totals.steps += steps, totals.rhs_evals += rhs, totals.error_test_failures += fails;
    check(flag, "ERKStepEvolve");
    return true;
  }

  const double* dense_at(double t) override { return hermite_ ? hermite_->at(t) : nullptr; }

 private:
  // Dormand-Prince 5(4): 7 stages, first same as last (MATLAB's ode45); Verner 6(5): 8 stages; Fehlberg 7(8):
  // 13 stages, for tight tolerances.
  void set_table(void* mem) {
    const Method m = cfg_.options->method;
    const ARKODE_ERKTableID table = m == Method::DormandPrince ? ARKODE_DORMAND_PRINCE_7_4_5
                                    : m == Method::Verner      ? ARKODE_VERNER_8_5_6
                                                               : ARKODE_FEHLBERG_13_7_8;
    if (const ButcherTablePtr fsal = VIBRODRILL_ERK_FSAL_BUG ? with_fsal_stage_if_misread(table) : nullptr)
      check(ERKStepSetTable(mem, fsal.get()), "ERKStepSetTable");  // ERKStep keeps a copy
    else
      check(ERKStepSetTableNum(mem, table), "ERKStepSetTableNum");
  }

  void restart(double t, N_Vector y, double h_safe) override {
    // Carry the last step size over the event instead of ARKODE's fresh estimate, capped by the new mode's
    // fastest time scale (a contact switching on can be orders of magnitude stiffer than the free flight before
    // it, and an explicit first step past its stability limit overflows, which ERKStep cannot retry). Saves the
    // estimate's evaluations and the ramp-up: 18 % of the steps on the no-impact scene, 40 % with Verner; the
    // error test still guards the first step. With a fixed step the option is the fixed step itself.
    const double h_last = last_step();
    check(ERKStepReInit(mem_, cfg_.rhs, t, y), "ERKStepReInit");
    // (0 = ARKODE's own estimate: ReInit keeps an initial step set before, which must not outlive its event.)
    if (cfg_.options->fixed_step <= 0)
      check(ERKStepSetInitStep(mem_, h_last > 0 ? std::min(h_last, h_safe) : 0.0), "ERKStepSetInitStep");
    if (hermite_) hermite_->start(t, y);
  }

  ERKStepPtr restep_;  // the re-step integrator, made at the first event that needs it
  void add_own_counters(Stats& s) override {
    if (hermite_) s.rhs_evals += hermite_->take_rhs_evals();
  }

  void on_step(StepOutcome outcome, N_Vector y, double t) override {
    if (hermite_ && hermite_->active()) hermite_->on_step(outcome, y, t, current_time(), last_step());
  }

  std::unique_ptr<HermiteSteps> hermite_;  // before erk_: freed after the integrator memory, never used by it
  ERKStepPtr erk_;
};

}  // namespace

std::unique_ptr<Stepper> make_erk_stepper(const StepperConfig& c) { return std::make_unique<ErkStepper>(c); }

}  // namespace vibrodrill::detail

// ARKODE ERKStep behind the Stepper interface: explicit embedded Runge-Kutta pairs with ARKODE's own root finding
// and Hermite dense output, adaptive (error-controlled) or with a fixed step.
#include <arkode/arkode.h>
#include <arkode/arkode_butcher_erk.h>
#include <arkode/arkode_erkstep.h>
#include <sundials/sundials_config.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <new>
#include <type_traits>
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

class ErkStepper final : public Stepper {
 public:
  explicit ErkStepper(const StepperConfig& c) : Stepper(c, VIBRODRILL_STEPPER_API(ERKStep, ARK_, ERKStepEvolve)) {
    const Options& o = *c.options;
    erk_.reset(ERKStepCreate(c.rhs, c.t0, c.y0, c.library->context()));
    attach(erk_.get(), "ERKStepCreate");
    set_table(mem_);
    if (o.fixed_step > 0) check(ERKStepSetFixedStep(mem_, o.fixed_step), "ERKStepSetFixedStep");
    configure();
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
  }

  ERKStepPtr restep_;  // the re-step integrator, made at the first event that needs it
  ERKStepPtr erk_;
};

}  // namespace

std::unique_ptr<Stepper> make_erk_stepper(const StepperConfig& c) { return std::make_unique<ErkStepper>(c); }

}  // namespace vibrodrill::detail

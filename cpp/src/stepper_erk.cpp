// ARKODE ERKStep behind the Stepper interface: explicit embedded Runge-Kutta pairs with ARKODE's own root
// finding and Hermite dense output, adaptive (error-controlled) or with a fixed step.
#include <arkode/arkode.h>
#include <arkode/arkode_erkstep.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "stepper.hpp"
#include "sundials_handles.hpp"
#include "vibrodrill/errors.hpp"

namespace vibrodrill::detail {
namespace {

class ErkStepper final : public Stepper {
 public:
  explicit ErkStepper(const StepperConfig& c) : Stepper(c) {
    const Options& o = *c.options;
    mem_.reset(ERKStepCreate(c.rhs, c.t0, c.y0, c.ctx));
    if (!mem_)
      throw SolverError("ERKStepCreate failed", c.t0, c.mode ? mode_name(*c.mode) : "", "ERKStepCreate", "");
    void* mem = mem_.get();
    check(ERKStepSetErrHandlerFn(mem, c.err, c.user_data), "ERKStepSetErrHandlerFn");
    check(ERKStepSetUserData(mem, c.user_data), "ERKStepSetUserData");
    // Dormand-Prince 5(4): 7 stages, first same as last (MATLAB's ode45); Verner 6(5): 8 stages.
    const ARKODE_ERKTableID table =
        o.method == Method::DormandPrince ? ARKODE_DORMAND_PRINCE_7_4_5 : ARKODE_VERNER_8_5_6;
    check(ERKStepSetTableNum(mem, table), "ERKStepSetTableNum");
    check(ERKStepSVtolerances(mem, o.rtol, c.atol), "ERKStepSVtolerances");
    if (o.fixed_step > 0) check(ERKStepSetFixedStep(mem, o.fixed_step), "ERKStepSetFixedStep");
    if (o.max_step > 0) check(ERKStepSetMaxStep(mem, o.max_step), "ERKStepSetMaxStep");
    check(ERKStepSetMaxNumSteps(mem, -1), "ERKStepSetMaxNumSteps");  // the run's own budget applies instead
    check(ERKStepSetStopTime(mem, c.t_stop), "ERKStepSetStopTime");
    if (c.nroot > 0) {
      check(ERKStepRootInit(mem, c.nroot, c.root), "ERKStepRootInit");
      std::vector<int> dirs(static_cast<std::size_t>(c.nroot), -1);  // every guard is left falling through 0
      check(ERKStepSetRootDirection(mem, dirs.data()), "ERKStepSetRootDirection");
      check(ERKStepSetNoInactiveRootWarn(mem), "ERKStepSetNoInactiveRootWarn");
    }
  }

  StepOutcome step(double tout, N_Vector y, double* tret) override {
    sunrealtype t = *tret;
    if (cfg_.message) cfg_.message->clear();  // to tell which check refused
    const int flag = ERKStepEvolve(mem_.get(), tout, y, &t, ARK_ONE_STEP);
    if (is_close_roots(flag, ARK_ILL_INPUT)) {
      close_roots_flag_ = flag, close_roots_call_ = "ERKStepEvolve";
      return StepOutcome::CloseRoots;
    }
    check(flag, "ERKStepEvolve");
    *tret = t;
    if (flag == ARK_ROOT_RETURN) return StepOutcome::Root;
    if (flag == ARK_TSTOP_RETURN) return StepOutcome::StopTime;
    return StepOutcome::Step;
  }

  void root_info(int* found) override { check(ERKStepGetRootInfo(mem_.get(), found), "ERKStepGetRootInfo"); }
  void dky(double t, N_Vector out) override { check(ERKStepGetDky(mem_.get(), t, 0, out), "ERKStepGetDky"); }

  void reinit(double t, N_Vector y, Stats& totals, double h_safe) override {
    add_counters(totals);  // ERKStepReInit resets the counters (and the step-size history)
    // Carry the last step size over the event instead of ARKODE's fresh estimate, capped by the new mode's
    // fastest time scale (a contact switching on can be orders of magnitude stiffer than the free flight before
    // it, and an explicit first step past its stability limit overflows, which ERKStep cannot retry). Saves the
    // estimate's evaluations and the ramp-up: 18 % of the steps on the no-impact scene, 40 % with Verner; the
    // error test still guards the first step. With a fixed step the option is the fixed step itself.
    const double h_last = last_step();
    check(ERKStepReInit(mem_.get(), cfg_.rhs, t, y), "ERKStepReInit");
    // (0 = ARKODE's own estimate: ReInit keeps an initial step set before, which must not outlive its event.)
    if (cfg_.options->fixed_step <= 0)
      check(ERKStepSetInitStep(mem_.get(), h_last > 0 ? std::min(h_last, h_safe) : 0.0), "ERKStepSetInitStep");
    check(ERKStepSetStopTime(mem_.get(), cfg_.t_stop), "ERKStepSetStopTime");
  }

  void add_counters(Stats& s) override {
    void* mem = mem_.get();
    long n = 0;  // reset before each query: a failing query leaves it unchanged
    n = 0, ERKStepGetNumSteps(mem, &n), s.steps += n;
    n = 0, ERKStepGetNumRhsEvals(mem, &n), s.rhs_evals += n;
    if (cfg_.nroot > 0) n = 0, ERKStepGetNumGEvals(mem, &n), s.root_evals += n;
    n = 0, ERKStepGetNumErrTestFails(mem, &n), s.error_test_failures += n;
  }

  long steps() override {
    long n = 0;
    ERKStepGetNumSteps(mem_.get(), &n);
    return n;
  }
  double current_time() override {
    sunrealtype t = 0;
    ERKStepGetCurrentTime(mem_.get(), &t);
    return t;
  }
  double last_step() override {
    sunrealtype h = 0;
    ERKStepGetLastStep(mem_.get(), &h);
    return h;
  }

 protected:
  std::string flag_name(int flag) override {
    char* name = ERKStepGetReturnFlagName(flag);  // allocated by ARKODE
    std::string s = name ? name : "unknown";
    std::free(name);
    return s;
  }
  double error_time() override { return mem_ ? current_time() : cfg_.t0; }

 private:
  ERKStepPtr mem_;
};

}  // namespace

std::unique_ptr<Stepper> make_erk_stepper(const StepperConfig& c) { return std::make_unique<ErkStepper>(c); }

}  // namespace vibrodrill::detail

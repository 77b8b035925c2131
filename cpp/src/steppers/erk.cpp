// ARKODE ERKStep behind the Stepper interface: explicit embedded Runge-Kutta pairs with ARKODE's own root finding
// and Hermite dense output, adaptive (error-controlled) or with a fixed step.
#include <arkode/arkode.h>
#include <arkode/arkode_erkstep.h>

#include <algorithm>

#include "steppers/stepper.hpp"
#include "sundials/handles.hpp"

namespace vibrodrill::detail {
namespace {

class ErkStepper final : public Stepper {
 public:
  explicit ErkStepper(const StepperConfig& c) : Stepper(c, VIBRODRILL_STEPPER_API(ERKStep, ARK_, ERKStepEvolve)) {
    const Options& o = *c.options;
    erk_.reset(ERKStepCreate(c.rhs, c.t0, c.y0, c.library->context()));
    attach(erk_.get(), "ERKStepCreate");
    // Dormand-Prince 5(4): 7 stages, first same as last (MATLAB's ode45); Verner 6(5): 8 stages.
    const ARKODE_ERKTableID table =
        o.method == Method::DormandPrince ? ARKODE_DORMAND_PRINCE_7_4_5 : ARKODE_VERNER_8_5_6;
    check(ERKStepSetTableNum(mem_, table), "ERKStepSetTableNum");
    if (o.fixed_step > 0) check(ERKStepSetFixedStep(mem_, o.fixed_step), "ERKStepSetFixedStep");
    configure();
  }

 private:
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

  ERKStepPtr erk_;
};

}  // namespace

std::unique_ptr<Stepper> make_erk_stepper(const StepperConfig& c) { return std::make_unique<ErkStepper>(c); }

}  // namespace vibrodrill::detail

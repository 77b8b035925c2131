// CVODE behind the Stepper interface: BDF with Newton and the dense analytic Jacobian, or Adams with fixed-point
// iteration.
#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include "steppers/stepper.hpp"
#include "sundials/handles.hpp"

namespace vibrodrill::detail {
namespace {

StepperApi cvode_api() {
  StepperApi a;
  a.set_err_handler = VIBRODRILL_NAMED(CVodeSetErrHandlerFn);
  a.set_user_data = VIBRODRILL_NAMED(CVodeSetUserData);
  a.sv_tolerances = VIBRODRILL_NAMED(CVodeSVtolerances);
  a.set_max_step = VIBRODRILL_NAMED(CVodeSetMaxStep);
  a.set_stop_time = VIBRODRILL_NAMED(CVodeSetStopTime);
  a.set_max_num_steps = VIBRODRILL_NAMED(CVodeSetMaxNumSteps);
  a.root_init = VIBRODRILL_NAMED(CVodeRootInit);
  a.set_root_direction = VIBRODRILL_NAMED(CVodeSetRootDirection);
  a.get_root_info = VIBRODRILL_NAMED(CVodeGetRootInfo);
  a.set_no_inactive_root_warn = VIBRODRILL_NAMED(CVodeSetNoInactiveRootWarn);
  a.evolve = VIBRODRILL_NAMED(CVode);
  a.get_dky = VIBRODRILL_NAMED(CVodeGetDky);
  a.get_num_steps = VIBRODRILL_NAMED(CVodeGetNumSteps);
  a.get_num_rhs_evals = VIBRODRILL_NAMED(CVodeGetNumRhsEvals);
  a.get_num_g_evals = VIBRODRILL_NAMED(CVodeGetNumGEvals);
  a.get_num_err_test_fails = VIBRODRILL_NAMED(CVodeGetNumErrTestFails);
  a.get_current_time = VIBRODRILL_NAMED(CVodeGetCurrentTime);
  a.get_last_step = VIBRODRILL_NAMED(CVodeGetLastStep);
  a.get_return_flag_name = CVodeGetReturnFlagName;
  a.one_step = CV_ONE_STEP, a.root_return = CV_ROOT_RETURN, a.tstop_return = CV_TSTOP_RETURN;
  a.ill_input = CV_ILL_INPUT;
  return a;
}

class CvodeStepper final : public Stepper {
 public:
  explicit CvodeStepper(const StepperConfig& c) : Stepper(c, cvode_api()) {
    const bool bdf = c.options->method == Method::Bdf;
    cvode_.reset(CVodeCreate(bdf ? CV_BDF : CV_ADAMS, c.library->context()));
    attach(cvode_.get(), "CVodeCreate");
    check(CVodeInit(mem_, c.rhs, c.t0, c.y0), "CVodeInit");
    if (bdf) {
      const sunindextype n = N_VGetLength(c.y0);
      A_ = c.library->dense_matrix(n);
      ls_ = c.library->dense_solver(c.y0, A_.get());
      nls_.reset(SUNNonlinSol_Newton(c.y0, c.library->context()));
      check(CVodeSetNonlinearSolver(mem_, nls_.get()), "CVodeSetNonlinearSolver");
      check(CVodeSetLinearSolver(mem_, ls_.get(), A_.get()), "CVodeSetLinearSolver");
      check(CVodeSetJacFn(mem_, c.jac), "CVodeSetJacFn");
    } else {
      // Adams for non-stiff scenes: fixed-point iteration, no Jacobian.
      nls_.reset(SUNNonlinSol_FixedPoint(c.y0, 0, c.library->context()));
      check(CVodeSetNonlinearSolver(mem_, nls_.get()), "CVodeSetNonlinearSolver");
    }
    configure();
  }

 private:
  // CVODE restarts at order 1 with its own first-step estimate; h_safe is not needed.
  void restart(double t, N_Vector y, double /*h_safe*/) override { check(CVodeReInit(mem_, t, y), "CVodeReInit"); }

  void add_own_counters(Stats& s) override {
    long n = 0;  // reset before each query: a failing query leaves it unchanged
    n = 0, CVodeGetNumNonlinSolvIters(mem_, &n), s.nonlinear_iterations += n;
    n = 0, CVodeGetNumNonlinSolvConvFails(mem_, &n), s.nonlinear_convergence_failures += n;
    if (cfg_.options->method == Method::Bdf) {
      n = 0, CVodeGetNumJacEvals(mem_, &n), s.jac_evals += n;
      n = 0, CVodeGetNumLinSolvSetups(mem_, &n), s.linear_setups += n;
      // CVODE's rhs count excludes the evaluations of its difference-quotient Jacobian; ours is analytic.
    }
  }

  // Declared so that CVODE's memory is freed first, before the solver objects attached to it.
  MatrixPtr A_;
  LinearSolverPtr ls_;
  NonlinearSolverPtr nls_;
  CVodePtr cvode_;
};

}  // namespace

std::unique_ptr<Stepper> make_cvode_stepper(const StepperConfig& c) { return std::make_unique<CvodeStepper>(c); }

}  // namespace vibrodrill::detail

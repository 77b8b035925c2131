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

class CvodeStepper final : public Stepper {
 public:
  explicit CvodeStepper(const StepperConfig& c) : Stepper(c, VIBRODRILL_STEPPER_API(CVode, CV_, CVode)) {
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
    s.nonlinear_iterations += query(CVodeGetNumNonlinSolvIters);
    s.nonlinear_convergence_failures += query(CVodeGetNumNonlinSolvConvFails);
    if (cfg_.options->method == Method::Bdf) {
      s.jac_evals += query(CVodeGetNumJacEvals);
      s.linear_setups += query(CVodeGetNumLinSolvSetups);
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

// CVODE behind the Stepper interface: BDF with Newton and the dense analytic Jacobian, or Adams with fixed-point
// iteration. The calls and their order are those of the loop before the stepper became pluggable, so BDF and
// Adams runs are bitwise unchanged.
#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "fast_kernels.hpp"
#include "stepper.hpp"
#include "sundials_handles.hpp"
#include "vibrodrill/errors.hpp"

namespace vibrodrill::detail {
namespace {

class CvodeStepper final : public Stepper {
 public:
  explicit CvodeStepper(const StepperConfig& c) : Stepper(c) {
    const Options& o = *c.options;
    const bool bdf = o.method == Method::Bdf;
    mem_.reset(CVodeCreate(bdf ? CV_BDF : CV_ADAMS, c.ctx));
    if (!mem_) throw SolverError("CVodeCreate failed", c.t0, c.mode ? mode_name(*c.mode) : "", "CVodeCreate", "");
    void* mem = mem_.get();
    check(CVodeSetErrHandlerFn(mem, c.err, c.user_data), "CVodeSetErrHandlerFn");
    check(CVodeInit(mem, c.rhs, c.t0, c.y0), "CVodeInit");
    check(CVodeSetUserData(mem, c.user_data), "CVodeSetUserData");
    check(CVodeSVtolerances(mem, o.rtol, c.atol), "CVodeSVtolerances");
    const sunindextype n = N_VGetLength(c.y0);
    if (bdf) {
      A_.reset(SUNDenseMatrix(n, n, c.ctx));
      ls_.reset(SUNLinSol_Dense(c.y0, A_.get(), c.ctx));
      if (!A_ || !ls_) throw SolverError("dense matrix or solver creation failed", c.t0, "", "SUNLinSol_Dense", "");
      if (o.optimised_kernels) use_fast_matrix_ops(A_.get()), use_fast_dense_solver(ls_.get());
      nls_.reset(SUNNonlinSol_Newton(c.y0, c.ctx));
      check(CVodeSetNonlinearSolver(mem, nls_.get()), "CVodeSetNonlinearSolver");
      check(CVodeSetLinearSolver(mem, ls_.get(), A_.get()), "CVodeSetLinearSolver");
      check(CVodeSetJacFn(mem, c.jac), "CVodeSetJacFn");
    } else {
      // Adams for non-stiff scenes: fixed-point iteration, no Jacobian.
      nls_.reset(SUNNonlinSol_FixedPoint(c.y0, 0, c.ctx));
      check(CVodeSetNonlinearSolver(mem, nls_.get()), "CVodeSetNonlinearSolver");
    }
    if (o.max_step > 0) check(CVodeSetMaxStep(mem, o.max_step), "CVodeSetMaxStep");
    check(CVodeSetMaxNumSteps(mem, -1), "CVodeSetMaxNumSteps");  // the run's own budget applies instead
    check(CVodeSetStopTime(mem, c.t_stop), "CVodeSetStopTime");
    if (c.nroot > 0) {
      check(CVodeRootInit(mem, c.nroot, c.root), "CVodeRootInit");
      std::vector<int> dirs(static_cast<std::size_t>(c.nroot), -1);  // every guard is left falling through 0
      check(CVodeSetRootDirection(mem, dirs.data()), "CVodeSetRootDirection");
      check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");  // a guard sitting on 0 after a reset
    }
  }

  StepOutcome step(double tout, N_Vector y, double* tret) override {
    sunrealtype t = *tret;
    if (cfg_.message) cfg_.message->clear();  // to tell which check refused
    const int flag = CVode(mem_.get(), tout, y, &t, CV_ONE_STEP);
    if (is_close_roots(flag, CV_ILL_INPUT)) {
      close_roots_flag_ = flag, close_roots_call_ = "CVode";
      return StepOutcome::CloseRoots;
    }
    check(flag, "CVode");
    *tret = t;
    if (flag == CV_ROOT_RETURN) return StepOutcome::Root;
    if (flag == CV_TSTOP_RETURN) return StepOutcome::StopTime;
    return StepOutcome::Step;
  }

  void root_info(int* found) override { check(CVodeGetRootInfo(mem_.get(), found), "CVodeGetRootInfo"); }
  void dky(double t, N_Vector out) override { check(CVodeGetDky(mem_.get(), t, 0, out), "CVodeGetDky"); }

  void reinit(double t, N_Vector y, Stats& totals, double /*h_safe*/) override {  // CVODE restarts at order 1
    add_counters(totals);  // CVodeReInit resets CVODE's counters
    check(CVodeReInit(mem_.get(), t, y), "CVodeReInit");
    check(CVodeSetStopTime(mem_.get(), cfg_.t_stop), "CVodeSetStopTime");
  }

  void add_counters(Stats& s) override {
    void* mem = mem_.get();
    long n = 0;  // reset before each query: a failing query leaves it unchanged
    n = 0, CVodeGetNumSteps(mem, &n), s.steps += n;
    n = 0, CVodeGetNumRhsEvals(mem, &n), s.rhs_evals += n;
    if (cfg_.nroot > 0) n = 0, CVodeGetNumGEvals(mem, &n), s.root_evals += n;
    n = 0, CVodeGetNumNonlinSolvIters(mem, &n), s.nonlinear_iterations += n;
    n = 0, CVodeGetNumNonlinSolvConvFails(mem, &n), s.nonlinear_convergence_failures += n;
    n = 0, CVodeGetNumErrTestFails(mem, &n), s.error_test_failures += n;
    if (cfg_.options->method == Method::Bdf) {
      n = 0, CVodeGetNumJacEvals(mem, &n), s.jac_evals += n;
      n = 0, CVodeGetNumLinSolvSetups(mem, &n), s.linear_setups += n;
      // CVODE's rhs count excludes the evaluations of its difference-quotient Jacobian; ours is analytic.
    }
  }

  long steps() override {
    long n = 0;
    CVodeGetNumSteps(mem_.get(), &n);
    return n;
  }
  double current_time() override {
    sunrealtype t = 0;
    CVodeGetCurrentTime(mem_.get(), &t);
    return t;
  }
  double last_step() override {
    sunrealtype h = 0;
    CVodeGetLastStep(mem_.get(), &h);
    return h;
  }

 protected:
  std::string flag_name(int flag) override {
    char* name = CVodeGetReturnFlagName(flag);  // allocated by CVODE
    std::string s = name ? name : "unknown";
    std::free(name);
    return s;
  }
  double error_time() override { return mem_ ? current_time() : cfg_.t0; }

 private:
  // Declared so that CVODE's memory is freed first, before the solver objects attached to it.
  MatrixPtr A_;
  LinearSolverPtr ls_;
  NonlinearSolverPtr nls_;
  CVodePtr mem_;
};

}  // namespace

std::unique_ptr<Stepper> make_cvode_stepper(const StepperConfig& c) { return std::make_unique<CvodeStepper>(c); }

}  // namespace vibrodrill::detail

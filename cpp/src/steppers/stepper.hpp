#pragma once
// The one-step interface the hybrid loop drives, over CVODE (BDF, Adams) and ARKODE ERKStep (explicit Runge-Kutta).
// Private header. The loop sees one step, its roots, its dense output, a restart at an event and the counters.
//
// The two C APIs have one shape: the same setters, the same one-step call, the same getters, with other names.
// So the base class holds that logic once, over a table of the package's functions (StepperApi), and each package
// adds only what is its own: its creation, its method's configuration and its restart (ReInit) at an event. Every
// failing call becomes a SolverError naming the call, the flag, t and the mode.
#include <nvector/nvector_serial.h>
#include <sundials/sundials_matrix.h>

#include <exception>
#include <memory>
#include <string>

#include "sundials/library.hpp"
#include "vibrodrill/model.hpp"
#include "vibrodrill/params.hpp"
#include "vibrodrill/solution.hpp"

namespace vibrodrill::detail {

/// Why a step returned. CloseRoots: the library refused to go on because a root function sat exactly on zero at
/// the last root and just after it (CVODE's cvRcheck2, ARKODE's arkRootCheck2); the loop may restart there once.
enum class StepOutcome { Step, Root, StopTime, CloseRoots };

/// C callbacks shared by both libraries (CVRhsFn / ARKRhsFn etc. have the same signatures).
using RhsFn = int (*)(sunrealtype, N_Vector, N_Vector, void*);
using JacFn = int (*)(sunrealtype, N_Vector, N_Vector, SUNMatrix, void*, N_Vector, N_Vector, N_Vector);
using RootFn = int (*)(sunrealtype, N_Vector, sunrealtype*, void*);
using ErrFn = void (*)(int, const char*, const char*, char*, void*);

/// A function of the package with its name, for the error message when it fails.
template <class Fn>
struct Named {
  Fn fn = nullptr;
  const char* name = "";
};
/// Named{&f, "f"}.
#define VIBRODRILL_NAMED(f) {&f, #f}

/// The functions CVODE and ARKODE ERKStep both have, with the same signature (integrator memory first).
struct StepperApi {
  Named<int (*)(void*, ErrFn, void*)> set_err_handler;
  Named<int (*)(void*, void*)> set_user_data;
  Named<int (*)(void*, sunrealtype, N_Vector)> sv_tolerances;
  Named<int (*)(void*, sunrealtype)> set_max_step, set_stop_time;
  Named<int (*)(void*, long)> set_max_num_steps;
  Named<int (*)(void*, int, RootFn)> root_init;
  Named<int (*)(void*, int*)> set_root_direction, get_root_info;
  Named<int (*)(void*)> set_no_inactive_root_warn;
  Named<int (*)(void*, sunrealtype, N_Vector, sunrealtype*, int)> evolve;  ///< CVode, ERKStepEvolve
  Named<int (*)(void*, sunrealtype, int, N_Vector)> get_dky;
  Named<int (*)(void*, long*)> get_num_steps, get_num_rhs_evals, get_num_g_evals, get_num_err_test_fails;
  Named<int (*)(void*, sunrealtype*)> get_current_time, get_last_step;
  char* (*get_return_flag_name)(long) = nullptr;  ///< allocated by the package
  int one_step = 0, root_return = 0, tstop_return = 0, ill_input = 0;  ///< the package's constants
};

/// The StepperApi of a package whose functions are named <prefix>SetUserData, ... and whose constants are named
/// <constants>ONE_STEP, ... (CVode / CV_, ERKStep / ARK_), with `evolve` its one-step call (CVode, ERKStepEvolve).
#define VIBRODRILL_STEPPER_API(prefix, constants, evolve_fn)                       \
  [] {                                                                             \
    ::vibrodrill::detail::StepperApi a;                                            \
    a.set_err_handler = VIBRODRILL_NAMED(prefix##SetErrHandlerFn);                 \
    a.set_user_data = VIBRODRILL_NAMED(prefix##SetUserData);                       \
    a.sv_tolerances = VIBRODRILL_NAMED(prefix##SVtolerances);                      \
    a.set_max_step = VIBRODRILL_NAMED(prefix##SetMaxStep);                         \
    a.set_stop_time = VIBRODRILL_NAMED(prefix##SetStopTime);                       \
    a.set_max_num_steps = VIBRODRILL_NAMED(prefix##SetMaxNumSteps);                \
    a.root_init = VIBRODRILL_NAMED(prefix##RootInit);                              \
    a.set_root_direction = VIBRODRILL_NAMED(prefix##SetRootDirection);             \
    a.get_root_info = VIBRODRILL_NAMED(prefix##GetRootInfo);                       \
    a.set_no_inactive_root_warn = VIBRODRILL_NAMED(prefix##SetNoInactiveRootWarn); \
    a.evolve = VIBRODRILL_NAMED(evolve_fn);                                        \
    a.get_dky = VIBRODRILL_NAMED(prefix##GetDky);                                  \
    a.get_num_steps = VIBRODRILL_NAMED(prefix##GetNumSteps);                       \
    a.get_num_rhs_evals = VIBRODRILL_NAMED(prefix##GetNumRhsEvals);                \
    a.get_num_g_evals = VIBRODRILL_NAMED(prefix##GetNumGEvals);                    \
    a.get_num_err_test_fails = VIBRODRILL_NAMED(prefix##GetNumErrTestFails);       \
    a.get_current_time = VIBRODRILL_NAMED(prefix##GetCurrentTime);                 \
    a.get_last_step = VIBRODRILL_NAMED(prefix##GetLastStep);                       \
    a.get_return_flag_name = prefix##GetReturnFlagName;                            \
    a.one_step = constants##ONE_STEP, a.root_return = constants##ROOT_RETURN;      \
    a.tstop_return = constants##TSTOP_RETURN, a.ill_input = constants##ILL_INPUT;  \
    return a;                                                                      \
  }()

/// What a stepper needs from the run; the pointers stay owned by the run and outlive the stepper.
struct StepperConfig {
  const Options* options = nullptr;
  const Library* library = nullptr;  ///< the run's SUNContext and the maker of its SUNDIALS objects
  N_Vector y0 = nullptr;             ///< initial state, also the template vector
  N_Vector atol = nullptr;           ///< absolute tolerances per component
  double t0 = 0.0, t_stop = 0.0;
  int nroot = 0;                     ///< number of root functions (0: no root finding at all)
  RhsFn rhs = nullptr;
  JacFn jac = nullptr;               ///< only used by BDF
  RootFn root = nullptr;
  ErrFn err = nullptr;
  void* user_data = nullptr;
  const Mode* mode = nullptr;                   ///< the current discrete mode (for error messages)
  const std::exception_ptr* pending = nullptr;  ///< exception stashed by a callback
  std::string* message = nullptr;               ///< last SUNDIALS error message (cleared before each step)
  const double* t_settled = nullptr;            ///< the run's last settled time, for an error whose clock is lost
};

class Stepper {
 public:
  virtual ~Stepper() = default;
  Stepper(const Stepper&) = delete;
  Stepper& operator=(const Stepper&) = delete;

  /// One internal step towards tout (never past the stop time); y receives the state at *tret.
  StepOutcome step(double tout, N_Vector y, double* tret);
  /// Throw the SolverError of the last CloseRoots return (when a restart did not help).
  [[noreturn]] void fail_close_roots();
  /// Which root functions fired at the last Root return (+-1 or 0 each).
  void root_info(int* found);
  /// The state at t from the interpolant of the last step.
  void dky(double t, N_Vector out);
  /// The state at t in the last step, from its dense-output data evaluated in this code rather than by a library
  /// call per point; the same values as dky(t), bit for bit. Null when the stepper keeps no such data for this
  /// step (the caller then asks dky). Valid until the next call.
  virtual const double* dense_at(double /*t*/) { return nullptr; }
  /// Restart at (t, y) after a reset, adding the counters to totals first (ReInit resets the package's), with the
  /// stop time set again. h_safe [s]: a first step that the new mode's fastest rate admits (1 / rate).
  void reinit(double t, N_Vector y, Stats& totals, double h_safe);
  /// Add the counters since the last (re)initialisation to totals.
  void add_counters(Stats& totals);
  /// Steps since the last (re)initialisation.
  long steps();
  /// The solver's internal time [s].
  double current_time();
  /// The size of its last step [s].
  double last_step();

  /// The state at t1 from a real step of the method itself, taken from (t0, y0) (the start of the last step, t0 <
  /// t1 inside it) with no root functions, into out; its steps and right-hand sides are added to totals. False
  /// (out untouched) where the stepper keeps its interpolant: CVODE's is of the method's order, and a step shorter
  /// than rounding gains nothing on it.
  virtual bool restep(double /*t0*/, N_Vector /*y0*/, double /*t1*/, N_Vector /*out*/, Stats& /*totals*/) {
    return false;
  }

 protected:
  Stepper(const StepperConfig& c, const StepperApi& api) : cfg_(c), api_(api) {}

  /// Take the package's new integrator memory (owned by the subclass): throw if its creation failed, else route
  /// its error messages to the run (so a failure names the check that refused).
  void attach(void* mem, const char* create_call);
  /// What both packages set after their method: user data, tolerances, step limits, stop time, root functions.
  void configure();
  /// The package's ReInit at (t, y) and its first step after it.
  virtual void restart(double t, N_Vector y, double h_safe) = 0;
  /// Counters only the package has (CVODE's nonlinear and linear solvers).
  virtual void add_own_counters(Stats& /*totals*/) {}
  /// After each successful step() return: its outcome and the state y at t it returned.
  virtual void on_step(StepOutcome /*outcome*/, N_Vector /*y*/, double /*t*/) {}

  /// Call f(mem, args...) and check its flag.
  template <class Fn, class... Args>
  void call(const Named<Fn>& f, Args... args) {
    check(f.fn(mem_, args...), f.name);
  }
  /// The value a getter f(mem, &value) gives, or 0 if it fails (a counter of a failed query adds nothing).
  template <class T>
  T query(int (*f)(void*, T*)) const {
    T value = 0;
    f(mem_, &value);
    return value;
  }
  /// Rethrow a callback's exception; throw SolverError for a negative flag.
  void check(int flag, const char* call);

  StepperConfig cfg_;
  const StepperApi api_;
  void* mem_ = nullptr;  ///< the package's integrator memory (not owned)

 private:
  /// Whether a failed step is the close-roots refusal (an ILL_INPUT flag raised by the second root check).
  bool is_close_roots(int flag) const;
  /// The package's name of a return flag.
  std::string flag_name(int flag) const;
  /// Time for an error message: the solver's current time if it has a finite one, else the run's last settled
  /// time (ARKODE's clock reads NaN after a step that underflowed).
  double error_time();

  int close_roots_flag_ = 0;
  const char* close_roots_call_ = "";
};

/// The stepper of Options::method: CVODE BDF or Adams, or ARKODE ERKStep Dormand-Prince, Verner or Fehlberg.
std::unique_ptr<Stepper> make_stepper(const StepperConfig& c);
/// CVODE BDF (Newton, dense analytic Jacobian) or Adams (fixed point).
std::unique_ptr<Stepper> make_cvode_stepper(const StepperConfig& c);
/// ARKODE ERKStep with Dormand-Prince 5(4), Verner 6(5) or Fehlberg 7(8), adaptive or with Options::fixed_step.
std::unique_ptr<Stepper> make_erk_stepper(const StepperConfig& c);

/// The dense output of the last step, evaluated into a work vector the run owns.
class Interpolant {
 public:
  Interpolant(Stepper& stepper, N_Vector work) : stepper_(stepper), work_(work) {}
  /// The state at t (4 model states and any appended ones); valid until the next call.
  const double* at(double t) {
    stepper_.dky(t, work_);
    return N_VGetArrayPointer(work_);
  }
  /// The same, through the stepper's own evaluation of the step where it has one (Stepper::dense_at): for the
  /// samples, many a step.
  const double* sample(double t) {
    if (const double* y = stepper_.dense_at(t)) return y;
    return at(t);
  }

 private:
  Stepper& stepper_;
  N_Vector work_;
};

}  // namespace vibrodrill::detail

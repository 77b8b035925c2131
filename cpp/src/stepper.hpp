#pragma once
// The one-step interface the hybrid loop drives, over CVODE (BDF, Adams) and ARKODE ERKStep (explicit
// Runge-Kutta). Private header: the loop sees one step, its roots, its dense output, a re-initialisation at an
// event and the counters; each implementation owns its SUNDIALS handles (RAII) and translates every failing
// call into a SolverError naming the call, the flag, t and the mode.
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_matrix.h>

#include <exception>
#include <memory>
#include <string>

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

/// What a stepper needs from the run; the pointers stay owned by the run and outlive the stepper.
struct StepperConfig {
  const Options* options = nullptr;
  SUNContext ctx = nullptr;
  N_Vector y0 = nullptr;     ///< initial state, also the template vector
  N_Vector atol = nullptr;   ///< absolute tolerances per component
  double t0 = 0.0, t_stop = 0.0;
  int nroot = 0;             ///< number of root functions (0: no root finding at all)
  RhsFn rhs = nullptr;
  JacFn jac = nullptr;       ///< only used by BDF
  RootFn root = nullptr;
  ErrFn err = nullptr;
  void* user_data = nullptr;
  const Mode* mode = nullptr;                  ///< the current discrete mode (for error messages)
  const std::exception_ptr* pending = nullptr;  ///< exception stashed by a callback
  std::string* message = nullptr;               ///< last SUNDIALS error message (cleared before each step)
};

class Stepper {
 public:
  explicit Stepper(const StepperConfig& c) : cfg_(c) {}
  virtual ~Stepper() = default;
  Stepper(const Stepper&) = delete;
  Stepper& operator=(const Stepper&) = delete;

  /// One internal step towards tout (never past the stop time); y receives the state at *tret.
  virtual StepOutcome step(double tout, N_Vector y, double* tret) = 0;
  /// Throw the SolverError of the last CloseRoots return (when a restart did not help).
  [[noreturn]] void fail_close_roots();
  /// Which root functions fired at the last Root return (+-1 or 0 each).
  virtual void root_info(int* found) = 0;
  /// The state at t from the interpolant of the last step.
  virtual void dky(double t, N_Vector out) = 0;
  /// Restart at (t, y) after a reset (adds the counters to the run's first: the libraries reset them), with
  /// the stop time set again. h_safe [s]: a first step that the new mode's fastest rate admits (1 / rate).
  virtual void reinit(double t, N_Vector y, Stats& totals, double h_safe) = 0;
  /// Add the counters since the last (re)initialisation to totals.
  virtual void add_counters(Stats& totals) = 0;
  /// Steps since the last (re)initialisation.
  virtual long steps() = 0;
  /// The solver's internal time [s] and the size of its last step [s].
  virtual double current_time() = 0;
  virtual double last_step() = 0;

 protected:
  /// Rethrow a callback's exception; throw SolverError for a negative flag.
  void check(int flag, const char* call);
  /// Whether a failed step is the close-roots refusal (an ILL_INPUT flag raised by the second root check).
  bool is_close_roots(int flag, int ill_input) const;

  int close_roots_flag_ = 0;
  const char* close_roots_call_ = "";
  /// The library's name of a return flag.
  virtual std::string flag_name(int flag) = 0;
  /// Time for an error message (the solver's current time if it has one).
  virtual double error_time() = 0;

  StepperConfig cfg_;
};

/// CVODE BDF (Newton, dense Jacobian) or Adams (fixed point), exactly as configured before the refactor.
std::unique_ptr<Stepper> make_cvode_stepper(const StepperConfig& c);
/// ARKODE ERKStep with Dormand-Prince 5(4) or Verner 6(5), adaptive or with Options::fixed_step.
std::unique_ptr<Stepper> make_erk_stepper(const StepperConfig& c);

}  // namespace vibrodrill::detail

#pragma once
/// Physical parameters of the percussive-rotary drill model (paper section 3.2, eqs 1-6) and solver options.
#include <string>

namespace vibrodrill {

/// How the impact-added friction of eq 4 enters the bit equation.
enum class AddedFriction : int {
  /// The blow raises the normal force to m1 g + I: kinetic friction mu (m1 g + I) shape(|x'|) opposes
  /// sliding and the static threshold becomes mu (m1 g + I). The physically consistent reading (default).
  NormalForce = 0,
  /// Eq 2 as printed: +Phi = +mu I is an applied force on the bit (it pushes the bit forward);
  /// friction keeps its normal force m1 g. Kept for comparison with the paper.
  Literal = 1,
};

/// Parameters with the paper's symbols, SI units. Defaults: the section 4.2.1 case; v_cr and gap are
/// not given by the paper and their defaults are documented modelling decisions (README).
struct Params {
  double m1 = 250.0;      ///< bit mass [kg]
  double m2 = 100.0;      ///< striker mass [kg]
  double k1 = 156250.0;   ///< main spring 3 stiffness [N/m]
  double k2 = 35156.0;    ///< secondary spring 6 stiffness [N/m]
  double c2 = 250.0;      ///< dashpot 8 viscous coefficient [N s/m]
  double v = 1.5;         ///< drive speed [m/s]
  double mu = 0.4;        ///< coefficient of (static) dry friction [-]
  double g = 9.81;        ///< gravity acceleration [m/s^2]
  double v_cr = 2.0;      ///< critical (Stribeck) velocity of eq 1 [m/s] (calibrated: README)
  double gap = 0.03;      ///< gap Delta of eq 6 between striker and bit [m] (calibrated: README)
  double k0 = 9.0e6;      ///< contact stiffness of eq 6 [N/m]
  double c0 = 0.1;        ///< contact damping of eq 6 [N s/m]
  bool impact = true;     ///< false: the no-impact system of eq 5 (no contact, no added friction)
  AddedFriction added_friction = AddedFriction::NormalForce;  ///< reading of eq 4

  /// Throws std::invalid_argument naming the field, its value and the valid range.
  void validate() const;
  /// Static friction force f_st = mu m1 g [N] (eq 3).
  double static_friction() const { return mu * m1 * g; }
};

/// The integration method: CVODE's linear multistep families or ARKODE ERKStep's explicit Runge-Kutta pairs.
enum class Method : int {
  Bdf = 0,            ///< CVODE BDF (orders 1-5), Newton with the analytic Jacobian: stiff scenes
  Adams = 1,          ///< CVODE Adams-Moulton (orders 1-12), fixed-point iteration: non-stiff scenes
  DormandPrince = 2,  ///< ARKODE ERK Dormand-Prince 5(4), 7 stages FSAL (Simulink's ode45, which the paper used)
  Verner = 3,         ///< ARKODE ERK Verner 6(5), 8 stages (ARKODE_VERNER_8_5_6)
};
/// True for the explicit Runge-Kutta methods (ARKODE ERKStep).
inline bool is_explicit(Method m) { return m == Method::DormandPrince || m == Method::Verner; }

/// How the dry friction of eq 3 is formulated.
enum class Friction : int {
  /// Exact hybrid switching between stick, forward and backward slip, found by event location (default).
  Switched = 0,
  /// sgn(x') replaced by tanh(x' / epsilon): one smooth vector field, no bit modes, no stick (the bit creeps
  /// at |x'| ~ epsilon where eq 3 would hold it). Contact (eq 6) stays event-driven.
  Regularised = 1,
  /// Plain sgn(x') with sgn(0) = 0 and the one-sided contact of eq 6 evaluated pointwise: no modes and no
  /// event location at all. Only with a fixed step (Options::fixed_step), the way a naive scheme integrates it.
  Sign = 2,
};

/// Where the guards are checked.
enum class EventLocation : int {
  /// Root finding on the step's interpolant (exact switching times; the default).
  Roots = 0,
  /// The paper's Simulink-style test (section 4.1): guards checked only at step ends, the mode switched at the
  /// first step end where a guard has changed sign. No root location: the switching time errs by up to a step.
  StepEnd = 1,
};

/// Everything that controls one integration. Every approximation is recorded in the result.
struct Options {
  Method method = Method::Bdf;
  double rtol = 1e-8;            ///< relative tolerance [-]
  double atol = 1e-10;           ///< absolute tolerance, same units as the state [m, m/s]
  double max_step = 0.0;         ///< largest internal step [s]; 0 = unbounded
  long max_steps = 5'000'000;    ///< budget of internal steps over the whole run (~100x a 60-s paper run)
  long max_events = 5'000'000;   ///< budget of discrete events over the whole run
  /// Zeno / chattering guard: this many consecutive events, each closer than zeno_dt to the last,
  /// raise ZenoError.
  long zeno_events = 200;
  double zeno_dt = 1e-9;         ///< [s]
  /// Track each guard's extremum too, so that an excursion through a guard that starts and ends
  /// inside one internal step (a grazing contact, a very short stick) is still found.
  bool detect_grazing = true;
  bool energy = false;           ///< integrate the energy accounting (drive work and dissipations)
  /// Integrate the variational equations Phi' = J Phi along the run, with the saltation matrix applied at
  /// every event (switched friction, located events only): the state-transition matrix of the hybrid flow.
  bool variational = false;
  Friction friction = Friction::Switched;             ///< formulation of eq 3's dry friction
  double epsilon = 0.0;          ///< regularisation width of tanh(x'/epsilon) [m/s]; > 0 iff Regularised
  EventLocation event_location = EventLocation::Roots;  ///< how guards are located
  double fixed_step = 0.0;       ///< fixed step [s] of an explicit method; 0 = adaptive (error-controlled)
  /// Run SUNDIALS' vector, dense-matrix and dense-LU kernels as compiled here (bitwise the same results; Debian
  /// builds the library at -O0). False only to measure the difference (bench_core).
  bool optimised_kernels = true;
  /// Throws std::invalid_argument naming the field, its value and the valid range (including combinations).
  void validate() const;
};

}  // namespace vibrodrill

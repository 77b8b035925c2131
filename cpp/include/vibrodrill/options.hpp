#pragma once
/// Everything that controls one integration: method, tolerances, budgets and formulation, with its field table.
#include <array>
#include <tuple>

#include "vibrodrill/fields.hpp"

namespace vibrodrill {

/// The integration method: CVODE's linear multistep families or ARKODE ERKStep's explicit Runge-Kutta pairs.
enum class Method : int {
  Bdf = 0,            ///< CVODE BDF (orders 1-5), Newton with the analytic Jacobian: stiff scenes
  Adams = 1,          ///< CVODE Adams-Moulton (orders 1-12), fixed-point iteration: non-stiff scenes
  DormandPrince = 2,  ///< ARKODE ERK Dormand-Prince 5(4), 7 stages FSAL (Simulink's ode45, which the paper used)
  Verner = 3,         ///< ARKODE ERK Verner 6(5), 8 stages, order 6 (ARKODE_VERNER_8_5_6)
  Fehlberg = 4,       ///< ARKODE ERK Fehlberg 7(8), 13 stages, order 8 (ARKODE_FEHLBERG_13_7_8): tight tolerances
};
/// True for the explicit Runge-Kutta methods (ARKODE ERKStep).
inline bool is_explicit(Method m) {
  return m == Method::DormandPrince || m == Method::Verner || m == Method::Fehlberg;
}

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

/// The default step budget (Options::max_steps = 0) scales with the run: this many steps per simulated second,
/// and never fewer than kStepFloor. Measured on the paper's case with impact (60 s, events only): the most a
/// method takes is Verner's 7 800 steps a second at rtol 1e-12 (BDF 3 300, Dormand-Prince 3 100, Adams 900),
/// so the allowance leaves 13x to 110x of margin there, while a run that cannot finish (an explicit pair on a
/// stiff scene: 75 million steps a second) still stops within a second or two of wall time per simulated second.
inline constexpr long kStepsPerSecond = 100'000;
/// The smallest default step budget, for short runs (a transient, a first contact).
inline constexpr long kStepFloor = 1'000'000;
/// The default bound on the samples of one run (Options::max_samples): 2^25, about 2.5 GB of result arrays.
inline constexpr long kMaxSamples = 1L << 25;
/// The tolerances' documented bounds (Options::validate gives the reasons).
inline constexpr double kRtolMin = 1e-15, kRtolMax = 1e-3, kAtolMin = 1e-30, kAtolMax = 1e-3;

/// Everything that controls one integration. Every approximation is recorded in the result. Units, meanings
/// and valid ranges of the fields: FieldTable<Options> below. The C++ default method is Bdf; the Python package
/// defaults to "auto", which picks a method per scene (vibrodrill.options.SolverOptions).
struct Options {
  Method method = Method::Bdf;
  double rtol = 1e-8;
  double atol = 1e-10;
  double max_step = 0.0;
  long max_steps = 0;  // scaled with the run: kStepsPerSecond and kStepFloor
  long max_events = 5'000'000;
  long max_samples = kMaxSamples;
  long zeno_events = 200;
  double zeno_dt = 1e-9;
  bool detect_grazing = true;
  bool energy = false;
  bool variational = false;
  double lyapunov_interval = 0.0;
  Friction friction = Friction::Switched;
  double epsilon = 0.0;
  EventLocation event_location = EventLocation::Roots;
  double fixed_step = 0.0;
  bool reintegrate_events = true;
  bool own_dense_output = true;
  /// Throws std::invalid_argument naming the field, its value and the valid range (including combinations).
  void validate() const;
  /// The step budget of a run to t_end [s]: max_steps, or when it is 0 (the default) kStepsPerSecond per
  /// simulated second, at least kStepFloor (and at most the largest long).
  long step_budget(double t_end) const;
};

template <>
struct EnumTable<Method> {
  static constexpr const char* name = "Method";
  static constexpr std::array<Enumerator<Method>, 5> values{{{Method::Bdf, "Bdf"},
                                                             {Method::Adams, "Adams"},
                                                             {Method::DormandPrince, "DormandPrince"},
                                                             {Method::Verner, "Verner"},
                                                             {Method::Fehlberg, "Fehlberg"}}};
};

template <>
struct EnumTable<Friction> {
  static constexpr const char* name = "Friction";
  static constexpr std::array<Enumerator<Friction>, 3> values{
      {{Friction::Switched, "Switched"}, {Friction::Regularised, "Regularised"}, {Friction::Sign, "Sign"}}};
};

template <>
struct EnumTable<EventLocation> {
  static constexpr const char* name = "EventLocation";
  static constexpr std::array<Enumerator<EventLocation>, 2> values{
      {{EventLocation::Roots, "Roots"}, {EventLocation::StepEnd, "StepEnd"}}};
};

template <>
struct FieldTable<Options> {
  static constexpr auto fields = std::make_tuple(
      field("method", &Options::method, "", "integration method (Method)"),
      field("rtol", &Options::rtol, "-", "relative tolerance", positive),
      field("atol", &Options::atol, "m, m/s", "absolute tolerance, in the units of the state", positive),
      field("max_step", &Options::max_step, "s", "largest internal step", positive_or_zero_for("unbounded")),
      field("max_steps", &Options::max_steps, "", "budget of internal steps over the whole run",
            at_least_or_zero_for(1, "scaled with the run: kStepsPerSecond per simulated second, at least kStepFloor")),
      field("max_events", &Options::max_events, "", "budget of discrete events over the whole run", at_least(1)),
      field("max_samples", &Options::max_samples, "",
            "largest number of samples a run may record (t_eval, or the default grid); checked, with the memory "
            "they would take, before anything is allocated",
            at_least(1)),
      field("zeno_events", &Options::zeno_events, "",
            "Zeno / chattering guard: this many consecutive events, each closer than zeno_dt to the last, "
            "raise ZenoError",
            at_least(2)),
      field("zeno_dt", &Options::zeno_dt, "s", "the interval of the Zeno guard", nonnegative),
      field("detect_grazing", &Options::detect_grazing, "",
            "also track each guard's extremum, so that an excursion through a guard that starts and ends inside "
            "one internal step (a grazing contact, a very short stick) is found"),
      field("energy", &Options::energy, "", "integrate the energy accounting (drive work and dissipations)"),
      field("variational", &Options::variational, "",
            "integrate the variational equations Phi' = J Phi with the saltation matrix at every event "
            "(switched friction, located events): the state-transition matrix of the hybrid flow"),
      field("lyapunov_interval", &Options::lyapunov_interval, "s",
            "model time between re-orthonormalisations of the state-transition matrix (Benettin's QR method) for "
            "the Lyapunov exponents; needs variational, and at least t_end over the step budget (each QR step "
            "restarts the integrator)",
            positive_or_zero_for("off")),
      field("friction", &Options::friction, "", "formulation of eq 3's dry friction (Friction)"),
      field("epsilon", &Options::epsilon, "m/s",
            "width of the regularisation tanh(x'/epsilon), > 0 exactly when friction is Regularised",
            positive_or_zero_for("no regularisation")),
      field("event_location", &Options::event_location, "", "how guards are located (EventLocation)"),
      field("fixed_step", &Options::fixed_step, "s", "fixed step of an explicit method (no error control)",
            positive_or_zero_for("adaptive")),
      field("reintegrate_events", &Options::reintegrate_events, "",
            "explicit pairs: take the state at a located event from a real step of the method from the step's "
            "start (and refine the event time on such steps), not from the dense output; false only to measure "
            "the difference"),
      field("own_dense_output", &Options::own_dense_output, "",
            "evaluate the samples of each step from its dense-output data here instead of one library call "
            "per sample (bitwise the same samples); false only to measure the difference"));
};

}  // namespace vibrodrill

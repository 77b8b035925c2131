#pragma once
/// What one run returns: samples, the event log, counters and what approximations were used.
#include <array>
#include <cstdint>
#include <tuple>
#include <vector>

#include "vibrodrill/errors.hpp"
#include "vibrodrill/fields.hpp"
#include "vibrodrill/model.hpp"
#include "vibrodrill/params.hpp"

namespace vibrodrill {

/// Kinds of discrete events, named as in the event log.
enum class EventKind : std::int8_t { Stick = 0, Slip = 1, Reversal = 2, ContactOn = 3, ContactOff = 4 };

/// The event kinds as the event log names them (EventLog::kind codes; Python's EVENT_KINDS).
template <>
struct EnumTable<EventKind> {
  static constexpr const char* name = "EventKind";
  static constexpr std::array<Enumerator<EventKind>, 5> values{{{EventKind::Stick, "stick"},
                                                                {EventKind::Slip, "slip"},
                                                                {EventKind::Reversal, "reversal"},
                                                                {EventKind::ContactOn, "contact_on"},
                                                                {EventKind::ContactOff, "contact_off"}}};
};
static_assert(enum_is_dense<EventKind>(), "an event's kind code indexes EVENT_KINDS");

/// "stick", "slip", "reversal", "contact_on", "contact_off" (EnumTable<EventKind>), or "unknown".
const char* event_kind_name(EventKind k);

/// Columnar event log; state is row-major (n x 4), the state right after the reset.
struct EventLog {
  std::vector<double> t;               ///< event times [s]
  std::vector<std::int8_t> kind;       ///< EventKind of each event
  std::vector<double> state;           ///< (n x 4) state right after the reset: x1, x2 [m], x1', x2' [m/s]
  std::vector<std::int8_t> bit_mode;   ///< bit mode after the event
  std::vector<std::int8_t> contact;    ///< contact mode after the event
  std::vector<std::int8_t> recovered;  ///< 1 if located by the fallback search after a guard's extremum
  std::vector<double> phi;  ///< with Options::variational: (n x 16) row-major state-transition matrix after each event
  /// Number of events.
  std::size_t size() const { return t.size(); }
};

/// Counters accumulated over all (re)initialisations of the stepper, and time spent per mode. Meanings and
/// units: FieldTable<Stats> below (Solution.stats in Python, a dict in the table's order).
struct Stats {
  /// The stepper's own counters (the nonlinear and linear solver ones with CVODE only; Jacobian and linear
  /// setups with BDF only).
  long steps = 0, rhs_evals = 0, jac_evals = 0, root_evals = 0, nonlinear_iterations = 0,
       nonlinear_convergence_failures = 0, error_test_failures = 0, linear_setups = 0;
  /// The hybrid loop's: restarts at events, events, events found by a fallback search, extremum companions fired.
  long reinits = 0, events = 0, recovered_events = 0, extremum_roots = 0;
  long root_restarts = 0;
  long grazing_saltations = 0;
  double time_stick = 0, time_slip_forward = 0, time_slip_backward = 0, time_touching = 0;
};

template <>
struct FieldTable<Stats> {
  static constexpr auto fields = std::make_tuple(
      field("steps", &Stats::steps, "", "internal steps of the stepper"),
      field("rhs_evals", &Stats::rhs_evals, "", "right-hand side evaluations"),
      field("jac_evals", &Stats::jac_evals, "", "Jacobian evaluations (BDF)"),
      field("root_evals", &Stats::root_evals, "", "root-function (guard) evaluations"),
      field("nonlinear_iterations", &Stats::nonlinear_iterations, "", "nonlinear solver iterations (CVODE)"),
      field("nonlinear_convergence_failures", &Stats::nonlinear_convergence_failures, "",
            "nonlinear solver convergence failures (CVODE)"),
      field("error_test_failures", &Stats::error_test_failures, "", "steps rejected by the local error test"),
      field("linear_setups", &Stats::linear_setups, "", "linear solver setups (BDF)"),
      field("reinits", &Stats::reinits, "", "restarts of the stepper: at events, QR steps and close roots"),
      field("events", &Stats::events, "", "discrete events logged"),
      field("recovered_events", &Stats::recovered_events, "",
            "events found by a fallback search (a guard's extremum, the safety net) rather than the root search"),
      field("extremum_roots", &Stats::extremum_roots, "", "extremum companions that fired (Options::detect_grazing)"),
      field("root_restarts", &Stats::root_restarts, "",
            "restarts after the stepper found a guard exactly zero at and just after a root"),
      field("grazing_saltations", &Stats::grazing_saltations, "",
            "events met tangentially (guard rate ~ 0): the saltation matrix is undefined there and not applied"),
      field("time_stick", &Stats::time_stick, "s", "time the bit spent in stick"),
      field("time_slip_forward", &Stats::time_slip_forward, "s", "time the bit spent sliding forward"),
      field("time_slip_backward", &Stats::time_slip_backward, "s", "time the bit spent sliding backward"),
      field("time_touching", &Stats::time_touching, "s", "time striker and bit spent in contact (eq 6)"));
};

/// Number of energy columns, all [J]: drive work; friction, damper and contact dissipation; the contact release
/// (the contact-spring energy k0 (x2 - gap)^2 / 2 still stored when a damped contact lets go at zero force above
/// the gap, less what a re-engagement above the gap stores again: eq 6 is a force law, so that energy leaves the
/// account at the switch); external (literal Phi) work; stored energy; and the balance residual
/// stored - stored(0) - (drive - dissipations - release + external).
constexpr int kEnergyColumns = 8;
/// The index of each energy column in Solution::energy_end and in the rows of Solution::energy.
enum EnergyColumn : int {
  kDriveWork = 0,
  kFrictionDissipation,
  kDamperDissipation,
  kContactDissipation,
  kContactRelease,
  kExternalWork,
  kStored,
  kResidual,
};
/// The energy columns by name, in order (Python's ENERGY_COLUMNS).
constexpr const char* kEnergyColumnNames[kEnergyColumns] = {
    "drive_work",      "friction_dissipation", "damper_dissipation", "contact_dissipation",
    "contact_release", "external_work",        "stored",             "residual"};

/// One run's result.
struct Solution {
  std::vector<double> t;             ///< sample times [s]
  std::vector<double> y;             ///< row-major (n x 4): x1, x2 [m], x1', x2' [m/s]
  std::vector<double> x_abs;         ///< absolute bit displacement x1 + v t [m]
  std::vector<double> friction;      ///< friction force F [N], positive opposing forward sliding (eq 3)
  std::vector<double> contact_force; ///< contact force I [N] (eq 6), never negative
  std::vector<std::int8_t> bit_mode; ///< BitMode at each sample
  std::vector<std::int8_t> contact;  ///< ContactMode at each sample
  std::vector<double> energy;        ///< row-major (n x kEnergyColumns) when Options::energy, else empty
  EventLog events;
  Stats stats;
  State y_end{};                     ///< state at t_end
  Mode mode_end;                     ///< the discrete mode at t_end
  double t_end = 0;                  ///< where the run ended [s]: t_requested, or where an early stop settled last
  double t_requested = 0;            ///< the end time asked for [s]
  bool complete = false;             ///< whether the run reached t_requested (false in RunStopped::partial)
  /// The decisions the run took from its options and formulation. Why it ended: ReachedEnd, or the early stop.
  StopReason stop_reason = StopReason::ReachedEnd;
  /// Whether event states were taken from real steps of the method (Options::reintegrate_events, which only
  /// the explicit pairs honour: CVODE's interpolant is its method's own polynomial).
  bool reintegrate_events = false;
  /// Whether each guard's extremum was tracked (Options::detect_grazing, which needs located guards: roots,
  /// and a formulation with guards).
  bool detect_grazing = false;
  std::array<double, kEnergyColumns> energy_end{};  ///< energy columns at t_end (when Options::energy)
  std::array<double, 16> phi_end{};  ///< state-transition matrix from t = 0 to t_end, row-major (Options::variational)
  /// With Options::lyapunov_interval: the times of the QR steps [s] and, row-major (n x 4), the running Lyapunov
  /// exponents there [1/s] (the sums of log R_ii over t, in the order of Q's columns; the fourth is -inf from
  /// the first slip -> stick switch on). phi_end and events.phi then hold the orthonormalised frame, not Phi.
  std::vector<double> lyapunov_times;
  std::vector<double> lyapunov_trace;
  Params params;                     ///< the parameters used
  Options options;                   ///< the approximations used
};

}  // namespace vibrodrill

#pragma once
/// The model's continuous dynamics per discrete mode, its guards and its forces (paper eqs 1-6).
///
/// State relative to the drive: y = (x1, x2, x1', x2'); the absolute bit velocity is u = x1' + v.
/// Equations (eq 2 with eqs 3, 4, 6):
///   m1 x1'' = A - F,       A = -k1 x1 - k2 (x1 - x2)  [+ mu I in the literal reading of eq 4]
///   m2 x2'' = -c2 x2' - k2 (x2 - x1) - I
/// F is the friction force (positive when it opposes forward sliding): in slip mu N shape(|u|) sgn(u),
/// in stick F = A (the bit does not accelerate) while |A| <= mu N; N = m1 g (+ I in the normal-force reading).
///
/// Alternative formulations (Options::friction): Regularised replaces sgn(u) by tanh(u / epsilon) in one smooth
/// field for every bit mode (the bit mode is then ignored); Sign uses sgn(u) with sgn(0) = 0 and evaluates the
/// one-sided contact of eq 6 pointwise (both modes ignored).
#include <array>
#include <cstdint>
#include <string>

#include "vibrodrill/fields.hpp"
#include "vibrodrill/params.hpp"

namespace vibrodrill {

/// Dry-friction state of the bit.
enum class BitMode : std::int8_t { Stick = 0, SlipForward = 1, SlipBackward = 2 };

/// The bit modes as results name them (Solution::bit_mode codes; Python's BIT_MODES, STICK, SLIP_FORWARD...).
template <>
struct EnumTable<BitMode> {
  static constexpr const char* name = "BitMode";
  static constexpr std::array<Enumerator<BitMode>, 3> values{{{BitMode::Stick, "stick"},
                                                              {BitMode::SlipForward, "slip_forward"},
                                                              {BitMode::SlipBackward, "slip_backward"}}};
};
static_assert(enum_is_dense<BitMode>(), "a bit mode's code indexes BIT_MODES");

/// Striker-bit contact state (eq 6).
enum class ContactMode : std::int8_t { Free = 0, Touching = 1 };

/// Discrete state of the hybrid system.
struct Mode {
  BitMode bit = BitMode::SlipForward;       ///< dry-friction state of the bit
  ContactMode contact = ContactMode::Free;  ///< striker-bit contact state
  bool operator==(const Mode& o) const { return bit == o.bit && contact == o.contact; }
  bool operator!=(const Mode& o) const { return !(*this == o); }
};

/// "stick", "slip_forward", "slip_backward" (EnumTable<BitMode>), or "unknown".
const char* bit_mode_name(BitMode m);
/// "stick/free", "slip_forward/touching", ...
std::string mode_name(const Mode& m);

/// State relative to the drive: x1, x2 [m], x1', x2' [m/s].
using State = std::array<double, 4>;

/// The slots of the primary guards (the arrays of Model::guards); what a slot watches depends on the mode.
enum class Guard : int {
  Bit = 0,              ///< a slide stops (u reaches 0); a stick slips forward (A reaches +threshold)
  BitBackward = 1,      ///< a stick slips backward (A reaches -threshold); inactive (1) in a slide
  Contact = 2,          ///< free: x2 reaches the gap; touching: the force of eq 6 turns tensile (contact off)
  ContactAboveGap = 3,  ///< free above the gap: the force of eq 6 turns compressive; inactive (1) when touching
};
/// Guard slots of the bit (Bit, BitBackward) and of the contact (Contact, ContactAboveGap).
constexpr int kBitGuards = 2;
constexpr int kContactGuards = 2;
constexpr int kGuards = kBitGuards + kContactGuards;  ///< all primary guard slots
/// The index of a guard slot in the arrays of Model::guards.
constexpr int slot(Guard g) { return static_cast<int>(g); }
/// Whether a slot belongs to the bit (its rounding scale is a velocity or a force balance, not a contact's).
constexpr bool is_bit_guard(Guard g) { return slot(g) < kBitGuards; }

/// Forces at one state in one mode, all in N.
struct Forces {
  double contact_formula;  ///< k0 (x2 - gap) + c0 x2' (eq 6 before the one-sided cut)
  double contact;          ///< I: the formula when touching, else 0
  double applied;          ///< A: spring forces on the bit (+ mu I, literal reading)
  double threshold;        ///< static friction threshold mu N
  double friction;         ///< F, positive opposing forward sliding
};

/// The model with its constants folded once; cheap to copy, no state of its own.
class Model {
 public:
  explicit Model(const Params& p);
  /// The model with a friction formulation; epsilon [m/s] is the tanh width (Regularised only).
  Model(const Params& p, Friction friction, double epsilon);

  /// The formulation of eq 3's dry friction.
  Friction friction_law() const { return law_; }
  /// Smoothed sign of the friction law: sgn(u) (Switched uses the mode instead), tanh(u/eps) or sgn(u).
  double friction_sign(double u) const;

  /// The parameters (validated).
  const Params& params() const { return p_; }

  /// Friction shape of eq 1, 1 - s/v_cr + s^3/(3 v_cr^3), for s = |u| >= 0 (and continued analytically for s < 0).
  double shape(double s) const { return 1.0 - s * inv_vcr_ + s * s * s * inv_3vcr3_; }
  /// d shape / ds.
  double shape_slope(double s) const { return -inv_vcr_ + s * s * 3.0 * inv_3vcr3_; }

  /// The contact law of eq 6 before its one-sided cut, k0 (x2 - gap) + c0 x2' [N]: compressive when positive.
  double contact_law(const double* y) const { return p_.k0 * (y[1] - p_.gap) + p_.c0 * y[3]; }

  /// All forces at state y in mode m.
  Forces forces(const double* y, const Mode& m) const;
  /// dy/dt in mode m (4 components).
  void rhs(const double* y, const Mode& m, double* dydt) const;
  /// d(rhs)/dy, row-major 4x4.
  void jacobian(const double* y, const Mode& m, double* J) const;

  /// Primary guards of mode m, indexed by slot(Guard): each positive inside the mode, the mode is left when one
  /// falls through 0. The contact slots are written only if impact is on. Inactive slots are 1 (the bit guards
  /// with Regularised or Sign friction, the contact guards with Sign).
  /// dout: their time derivatives along the flow f = rhs(y).
  void guards(const double* y, const double* f, const Mode& m, double* out, double* dout) const;

  /// An upper bound of the fastest rate of mode m at state y [1/s]: the undamped frequencies through the trace
  /// bound omega_max^2 <= k12/m1 (unless stuck) + (k2 + k0 when touching)/m2, the striker's damping rate
  /// (c2 + c0 when touching)/m2, the slope of regularised friction mu N/(eps m1) and, unless stuck, the slope of
  /// eq 1's cubic mu N |shape'(|u|)|/m1, both with the current normal force. 1 / rate bounds a safe first step
  /// after an event.
  double fastest_rate(const double* y, const Mode& m) const;
  /// Rounding scale of the bit's force balance at y [N]: 64 ulps of the threshold plus the magnitudes of the
  /// terms of the applied force (so that cancellation in threshold -+ A is covered).
  double force_noise(const double* y, const Mode& m) const;

  /// Energy stored in the springs, the contact and the masses (drive frame) [J].
  double stored_energy(const double* y, const Mode& m) const;
  /// Power flows [W]: drive input v F, friction dissipation F u, damper c2 x2'^2,
  /// contact dissipation c0 x2'^2 (touching), external power of the literal +Phi term.
  void power(const double* y, const Mode& m, double* out5) const;

  /// The mode a sample reports: m itself with Switched friction; otherwise the bit mode from the sign of u
  /// (Stick only at u == 0 exactly) and, with Sign friction, the contact from the pointwise force.
  Mode reported_mode(const double* y, const Mode& m) const;

  /// The mode consistent with a state at rest or sliding (used for the initial state).
  Mode initial_mode(const double* y) const;

  /// Which way the bit goes from rest (u = 0) at y with the given contact mode (switched friction): the force
  /// balance of eq 3 a moment (1 us) ahead, so that a tangency sticks and a threshold being reached slips.
  BitMode mode_at_rest(ContactMode contact, const double* y) const;

  /// Where the striker goes from the contact section x2 = gap at y, with bit mode m.bit: +1 into the bit, -1 away
  /// from it, 0 when y is not on the section (or stays on it to second order). On the section means x2 - gap within
  /// 64 ulps of the gap, or reaching zero within the root finders' time tolerance of now (100 ulps of a first step
  /// bounded by 1 / fastest_rate), where a root is dropped. The direction is the sign of the first derivative of
  /// x2 - gap that outweighs the higher ones within that tolerance: x2', else x2'', x2''', x2'''' of the free
  /// flight (eq 2). 0 without contact guards.
  int section_direction(const double* y, const Mode& m) const;

  /// The guard slots Model::guards writes: the bit's, and the contact's with impact on.
  int num_primary_guards() const { return p_.impact ? kGuards : kBitGuards; }
  /// Whether the bit guards (Bit, BitBackward) exist: only with Switched friction.
  bool has_bit_guards() const { return law_ == Friction::Switched; }
  /// Whether the contact guards (Contact, ContactAboveGap) exist: with impact, unless friction is Sign (pointwise).
  bool has_contact_guards() const { return p_.impact && law_ != Friction::Sign; }

 private:
  /// Whether the contact acts, given the law's value at x2: by the contact mode (event-driven), or pointwise
  /// with Sign friction (x2 >= gap and a compressive law: no modes at all).
  bool contact_acts(double law, double x2, const Mode& m) const;

  Params p_;
  double inv_m1_, inv_m2_, k12_, inv_vcr_, inv_3vcr3_, normal0_;
  bool literal_;
  Friction law_ = Friction::Switched;
  double inv_eps_ = 0.0;
};

}  // namespace vibrodrill

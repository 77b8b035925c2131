#include "vibrodrill/model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vibrodrill {

const char* bit_mode_name(BitMode m) {
  const char* name = enum_label(m);
  return name ? name : "unknown";
}

std::string mode_name(const Mode& m) {
  return std::string(bit_mode_name(m.bit)) + (m.contact == ContactMode::Touching ? "/touching" : "/free");
}

Model::Model(const Params& p)
    : p_(p),
      inv_m1_(1.0 / p.m1),
      inv_m2_(1.0 / p.m2),
      k12_(p.k1 + p.k2),
      inv_vcr_(1.0 / p.v_cr),
      inv_3vcr3_(1.0 / (3.0 * p.v_cr * p.v_cr * p.v_cr)),
      normal0_(p.m1 * p.g),
      literal_(p.added_friction == AddedFriction::Literal) {
  p_.validate();
}

Model::Model(const Params& p, Friction friction, double epsilon) : Model(p) {
  law_ = friction;
  if (friction == Friction::Regularised) {
    if (!(std::isfinite(epsilon) && epsilon > 0.0))
      throw std::invalid_argument("epsilon = " + std::to_string(epsilon) +
                                  " is out of range: must be finite and > 0 with Regularised friction");
    inv_eps_ = 1.0 / epsilon;
  }
}

double Model::friction_sign(double u) const {
  if (law_ == Friction::Regularised) return std::tanh(u * inv_eps_);
  return u > 0.0 ? 1.0 : (u < 0.0 ? -1.0 : 0.0);  // sgn(0) = 0
}

bool Model::contact_acts(double law, double x2, const Mode& m) const {
  if (!p_.impact) return false;
  if (law_ == Friction::Sign) return x2 >= p_.gap && law > 0.0;
  return m.contact == ContactMode::Touching;
}

Mode Model::reported_mode(const double* y, const Mode& m) const {
  if (law_ == Friction::Switched) return m;
  Mode r = m;
  const double u = y[2] + p_.v;
  r.bit = u > 0.0 ? BitMode::SlipForward : (u < 0.0 ? BitMode::SlipBackward : BitMode::Stick);
  if (law_ == Friction::Sign && p_.impact)
    r.contact = contact_acts(contact_law(y), y[1], m) ? ContactMode::Touching : ContactMode::Free;
  return r;
}

Forces Model::forces(const double* y, const Mode& m) const {
  Forces f{};
  const double x1 = y[0], x2 = y[1], v1 = y[2];
  if (p_.impact) {
    f.contact_formula = contact_law(y);  // eq 6
    f.contact = contact_acts(f.contact_formula, x2, m) ? f.contact_formula : 0.0;
  }
  // eq 2: spring forces on the bit; eq 4 literal: +Phi = +mu I is an applied force.
  f.applied = -k12_ * x1 + p_.k2 * x2 + (literal_ ? p_.mu * f.contact : 0.0);
  // eq 4 normal-force reading: the blow adds I to the normal force m1 g.
  f.threshold = p_.mu * (normal0_ + (literal_ ? 0.0 : f.contact));
  const double u = v1 + p_.v;  // absolute bit velocity
  if (law_ != Friction::Switched) {
    // One field for every bit mode: mu N shape(|u|) times tanh(u/eps) or sgn(u) (eq 3's slip branch, smoothed
    // or with sgn(0) = 0). Never a stick branch: where eq 3 would hold the bit, it creeps (or chatters).
    f.friction = f.threshold * shape(std::fabs(u)) * friction_sign(u);
    return f;
  }
  switch (m.bit) {
    case BitMode::Stick: f.friction = f.applied; break;  // eq 3 stick branch: balances A (|A| <= threshold)
    case BitMode::SlipForward: f.friction = f.threshold * shape(u); break;
    case BitMode::SlipBackward: f.friction = -f.threshold * shape(-u); break;
  }
  return f;
}

double Model::fastest_rate(const double* y, const Mode& m) const {
  const bool touching = p_.impact && m.contact == ContactMode::Touching;
  const double k = p_.k2 + (touching ? p_.k0 : 0.0), c = p_.c2 + (touching ? p_.c0 : 0.0);
  const bool stuck = law_ == Friction::Switched && m.bit == BitMode::Stick;
  double rate = std::max(std::sqrt(k * inv_m2_ + (stuck ? 0.0 : k12_ * inv_m1_)), c * inv_m2_);
  if (law_ == Friction::Regularised) {
    const Forces f = forces(y, m);
    rate = std::max(rate, std::fabs(f.threshold) * inv_eps_ * inv_m1_);  // mu N / (eps m1), N with the blow
  }
  if (!stuck) {
    // The slope of eq 1's cubic, mu N |shape'(|u|)| / m1: far above v_cr and under a blow's normal force it is the
    // fastest rate of all (an explicit step past it overflows; found with step-end location, FINDINGS N5).
    const Forces f = forces(y, m);
    rate = std::max(rate, std::fabs(f.threshold * shape_slope(std::fabs(y[2] + p_.v))) * inv_m1_);
  }
  return rate;
}

double Model::force_noise(const double* y, const Mode& m) const {
  const Forces f = forces(y, m);
  const double terms = std::fabs(f.threshold) + k12_ * std::fabs(y[0]) + p_.k2 * std::fabs(y[1]) +
                       (literal_ ? p_.mu * std::fabs(f.contact) : 0.0);
  return 64 * 2.220446049250313e-16 * terms;
}

void Model::rhs(const double* y, const Mode& m, double* dydt) const {
  const Forces f = forces(y, m);
  dydt[0] = y[2];
  dydt[1] = y[3];
  const bool held = law_ == Friction::Switched && m.bit == BitMode::Stick;  // eq 3 stick branch: no acceleration
  dydt[2] = held ? 0.0 : (f.applied - f.friction) * inv_m1_;
  dydt[3] = (-p_.c2 * y[3] - p_.k2 * (y[1] - y[0]) - f.contact) * inv_m2_;
}

void Model::jacobian(const double* y, const Mode& m, double* J) const {
  for (int i = 0; i < 16; ++i) J[i] = 0.0;
  J[0 * 4 + 2] = 1.0;
  J[1 * 4 + 3] = 1.0;
  const double law = p_.impact ? contact_law(y) : 0.0;
  const bool on = contact_acts(law, y[1], m);
  const double dI_dx2 = on ? p_.k0 : 0.0, dI_dv2 = on ? p_.c0 : 0.0;
  // striker row
  J[3 * 4 + 0] = p_.k2 * inv_m2_;
  J[3 * 4 + 1] = (-p_.k2 - dI_dx2) * inv_m2_;
  J[3 * 4 + 3] = (-p_.c2 - dI_dv2) * inv_m2_;
  if (law_ != Friction::Switched) {
    // F = mu N shape(|u|) s(u), s = tanh(u/eps) or sgn(u): dF/du = mu N (shape'(|u|) sgn(u) s(u) + shape(|u|) s'(u)),
    // where sgn(u) s(u) = |s(u)|; dF/dI = mu shape(|u|) s(u) in the normal-force reading.
    const double u = y[2] + p_.v, au = std::fabs(u), su = friction_sign(u);
    const double dsu = law_ == Friction::Regularised ? (1.0 - su * su) * inv_eps_ : 0.0;
    const double normal = normal0_ + (literal_ || !on ? 0.0 : law);
    const double dF_du = p_.mu * normal * (shape_slope(au) * std::fabs(su) + shape(au) * dsu);
    const double dA_dI = literal_ ? p_.mu : 0.0;
    const double dF_dI = literal_ ? 0.0 : p_.mu * shape(au) * su;
    J[2 * 4 + 0] = -k12_ * inv_m1_;
    J[2 * 4 + 1] = (p_.k2 + (dA_dI - dF_dI) * dI_dx2) * inv_m1_;
    J[2 * 4 + 2] = -dF_du * inv_m1_;
    J[2 * 4 + 3] = ((dA_dI - dF_dI) * dI_dv2) * inv_m1_;
    return;
  }
  if (m.bit == BitMode::Stick) return;
  // bit row: a1 = (A - sgn * mu N shape(|u|)) / m1
  const double u = y[2] + p_.v;
  const double sgn = m.bit == BitMode::SlipForward ? 1.0 : -1.0;
  const double s = shape(sgn * u), ds = shape_slope(sgn * u);  // d shape(sgn u)/du = sgn ds
  const double normal = normal0_ + (literal_ ? 0.0 : (on ? law : 0.0));
  const double dA_dI = literal_ ? p_.mu : 0.0;
  const double dFr_dI = literal_ ? 0.0 : sgn * p_.mu * s;  // friction = sgn mu N s
  J[2 * 4 + 0] = -k12_ * inv_m1_;
  J[2 * 4 + 1] = (p_.k2 + (dA_dI - dFr_dI) * dI_dx2) * inv_m1_;
  J[2 * 4 + 2] = -(p_.mu * normal * ds) * inv_m1_;  // sgn * sgn = 1
  J[2 * 4 + 3] = ((dA_dI - dFr_dI) * dI_dv2) * inv_m1_;
}

void Model::guards(const double* y, const double* f, const Mode& m, double* out, double* dout) const {
  const Forces F = forces(y, m);
  const bool touching = p_.impact && m.contact == ContactMode::Touching;
  const double dformula = p_.impact ? p_.k0 * y[3] + p_.c0 * f[3] : 0.0;
  const double dcontact = touching ? dformula : 0.0;
  const double dA = -k12_ * f[0] + p_.k2 * f[1] + (literal_ ? p_.mu * dcontact : 0.0);
  const double dFs = literal_ ? 0.0 : p_.mu * dcontact;
  if (law_ != Friction::Switched) {  // no bit modes: the bit guards are inactive
    out[0] = out[1] = 1.0, dout[0] = dout[1] = 0.0;
  } else switch (m.bit) {
    case BitMode::SlipForward:  // leave when u = x1' + v falls to 0
      out[0] = y[2] + p_.v, dout[0] = f[2];
      out[1] = 1.0, dout[1] = 0.0;
      break;
    case BitMode::SlipBackward:  // leave when -u falls to 0
      out[0] = -(y[2] + p_.v), dout[0] = -f[2];
      out[1] = 1.0, dout[1] = 0.0;
      break;
    case BitMode::Stick:  // leave when A reaches +threshold (slot 0) or -threshold (slot 1)
      out[0] = F.threshold - F.applied, dout[0] = dFs - dA;
      out[1] = F.threshold + F.applied, dout[1] = dFs + dA;
      break;
  }
  if (!p_.impact) return;
  if (law_ == Friction::Sign) {  // pointwise contact: no contact guards
    out[2] = out[3] = 1.0, dout[2] = dout[3] = 0.0;
    return;
  }
  if (touching) {  // contact ends when the force of eq 6 would turn tensile
    out[2] = F.contact_formula, dout[2] = dformula;
    out[3] = 1.0, dout[3] = 0.0;
  } else {  // contact starts when x2 reaches the gap, or (above the gap) when the formula turns compressive
    out[2] = p_.gap - y[1], dout[2] = -y[3];
    out[3] = -F.contact_formula, dout[3] = -dformula;
  }
}

double Model::stored_energy(const double* y, const Mode& m) const {
  const double x1 = y[0], x2 = y[1], v1 = y[2], v2 = y[3];
  double e = 0.5 * p_.m1 * v1 * v1 + 0.5 * p_.m2 * v2 * v2 + 0.5 * p_.k1 * x1 * x1 +
             0.5 * p_.k2 * (x1 - x2) * (x1 - x2);
  if (contact_acts(p_.impact ? contact_law(y) : 0.0, x2, m)) e += 0.5 * p_.k0 * (x2 - p_.gap) * (x2 - p_.gap);
  return e;
}

void Model::power(const double* y, const Mode& m, double* out5) const {
  const Forces F = forces(y, m);
  const double u = y[2] + p_.v;
  const bool on = contact_acts(F.contact_formula, y[1], m);
  const bool held = law_ == Friction::Switched && m.bit == BitMode::Stick;
  out5[0] = p_.v * F.friction;                         // drive input: the surface moves at -v in the drive frame
  out5[1] = held ? 0.0 : F.friction * u;               // friction dissipation (>= 0)
  out5[2] = p_.c2 * y[3] * y[3];                       // dashpot 8
  out5[3] = on ? p_.c0 * y[3] * y[3] : 0.0;            // contact damping of eq 6
  out5[4] = literal_ ? p_.mu * F.contact * y[2] : 0.0;  // power of the literal +Phi force
}

namespace {
// How far ahead mode_at_rest looks [s].
constexpr double kRestLookahead = 1e-6;
}  // namespace

// The force balance a moment ahead, so that a tangency (A touching -threshold and turning back) sticks instead of
// starting a slide whose exit guard would sit on zero and then leave it on the wrong side unseen.
BitMode Model::mode_at_rest(ContactMode contact, const double* y) const {
  const Mode stick{BitMode::Stick, contact};
  double f[4], g[kGuards], dg[kGuards];
  rhs(y, stick, f);
  guards(y, f, stick, g, dg);  // Bit: threshold - A, BitBackward: threshold + A
  const int fwd = slot(Guard::Bit), back = slot(Guard::BitBackward);
  // Look ahead by kRestLookahead: a slide that would turn back within it never reaches a bit velocity that
  // x1' = u - v can even represent (u stays below ~1e-12 m/s next to v), so it is merged into the stick.
  // The other way round, a force that will exceed the threshold within the window but is still inside it now
  // (beyond rounding) means a stick first: a slide started now would decelerate, dip below u = 0 and be stopped
  // at once, the same decision again at the same t, forever (found by a sweep point: the step budget ran out at
  // a constant t). The stick's exit is its force guard, which leaves zero at a rate, and fires within the window.
  const double ahead0 = g[fwd] + kRestLookahead * dg[fwd], ahead1 = g[back] + kRestLookahead * dg[back];
  // Both guards must be inside beyond rounding for that stick (it must start with both exits ahead of it).
  const double noise = force_noise(y, stick);
  const bool inside = g[fwd] > noise && g[back] > noise;
  if (ahead0 < 0.0 && ahead0 <= ahead1) return inside ? BitMode::Stick : BitMode::SlipForward;
  if (ahead1 < 0.0) return inside ? BitMode::Stick : BitMode::SlipBackward;
  return BitMode::Stick;
}

int Model::section_direction(const double* y, const Mode& m) const {
  if (!has_contact_guards()) return 0;
  constexpr double eps = 2.220446049250313e-16;
  Mode free = m;
  free.contact = ContactMode::Free;
  double f[4];
  rhs(y, free, f);
  // The root finders' time tolerance at t = 0 is 100 ulps of the first step (CVODE's and ARKODE's ttol); the first
  // step is bounded by the mode's fastest time scale.
  const double t_tol = 100.0 * eps / fastest_rate(y, free);
  // x2 - gap and its derivatives in free flight, from m2 x2'' = -c2 x2' - k2 (x2 - x1) (eq 2) differentiated:
  // a launch at rest on the gap with x1 = x2 and x1' > 0 only moves in at third order.
  constexpr int n = 5;
  double d[n];
  d[0] = y[1] - p_.gap, d[1] = y[3], d[2] = f[3];
  d[3] = (-p_.c2 * d[2] - p_.k2 * (d[1] - y[2])) * inv_m2_;
  d[4] = (-p_.c2 * d[3] - p_.k2 * (d[2] - f[2])) * inv_m2_;
  // Each derivative's reach within t_tol, |d_k| t_tol^k / k!, and the reach of all those above it.
  double reach[n], above[n], power = 1.0, sum = 0.0;
  for (int k = 0; k < n; ++k) reach[k] = std::fabs(d[k]) * power, power *= t_tol / (k + 1);
  for (int k = n - 1; k >= 0; --k) above[k] = sum, sum += reach[k];
  const double noise = 64.0 * eps * std::max(p_.gap, std::fabs(y[1]));
  if (!(reach[0] <= noise + above[0])) return 0;  // not at the gap, nor reaching it within t_tol
  // The first derivative that outweighs all the higher ones within t_tol gives the direction.
  for (int k = 1; k < n; ++k)
    if (reach[k] > above[k]) return d[k] > 0.0 ? 1 : -1;
  return 0;
}

Mode Model::initial_mode(const double* y) const {
  Mode m;
  if (p_.impact) {
    // On the contact section (x2 = gap within rounding, or reached within the root finder's tolerance of t = 0)
    // both contact guards start at zero, where the library drops them: the direction the striker takes decides.
    const int dir = section_direction(y, m);
    if (dir != 0)
      m.contact = dir > 0 ? ContactMode::Touching : ContactMode::Free;
    else
      m.contact = (y[1] >= p_.gap && (contact_law(y) > 0.0 || y[3] > 0.0)) ? ContactMode::Touching : ContactMode::Free;
  }
  const double u = y[2] + p_.v;
  if (law_ != Friction::Switched) return reported_mode(y, m);  // no stick branch: the sign of u only
  if (u > 0.0) {
    m.bit = BitMode::SlipForward;
  } else if (u < 0.0) {
    m.bit = BitMode::SlipBackward;
  } else {
    // At rest the force balance decides, looking ahead: a threshold reached exactly at t = 0 (its guard on zero,
    // which the library drops) by a force still rising slips now.
    m.bit = mode_at_rest(m.contact, y);
  }
  return m;
}

}  // namespace vibrodrill

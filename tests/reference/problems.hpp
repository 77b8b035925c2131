#pragma once
// Shared reference problems with known answers, used by the C++ tests and the benchmarks.
#include <cmath>

#include "vibrodrill/params.hpp"
#include "vibrodrill/model.hpp"

namespace vibrodrill::reference {

constexpr double kPi = 3.14159265358979323846;

/// The paper's case (section 4.2.1) with the package defaults.
inline Params paper(bool impact) {
  Params p;
  p.impact = impact;
  return p;
}

/// 1-DOF Coulomb block: the striker decoupled (k2 -> 0), friction constant (v_cr -> infinity), no impact.
/// From the paper's launch (x1 = 0, x1' = 0, sliding at u = v) the block, m1 x1'' = -k1 x1 - Fs, first stops at
/// t1 = asin(v k1 / (Fs w)) / w (needs v k1 < Fs w), sticks for ts = (Fs / k1) cos(w t1) / v, then slips again.
struct CoulombBlock {
  Params p;
  State y0{0.0, 0.0, 0.0, 0.0};
  double omega, t_stop, t_stick;
};

/// The block with drive speed chosen so that the stick lasts `stick_duration` seconds.
inline CoulombBlock coulomb_block(double stick_duration = 0.0) {
  CoulombBlock c;
  Params& p = c.p;
  p.m1 = 1.0, p.k1 = 100.0, p.k2 = 1e-9, p.m2 = 1.0, p.c2 = 0.0, p.mu = 0.5, p.g = 9.81, p.v_cr = 1e9;
  p.impact = false;
  const double fs = p.mu * p.m1 * p.g, w = std::sqrt(p.k1 / p.m1), vmax = fs * w / p.k1;
  if (stick_duration > 0) {
    // ts = (fs/k1) cos(w t1) / v with sin(w t1) = v / vmax: solve for v by bisection on (0, vmax).
    double lo = 1e-9 * vmax, hi = vmax * (1 - 1e-15);
    for (int i = 0; i < 200; ++i) {
      const double v = 0.5 * (lo + hi);
      const double s = v / vmax, ts = (fs / p.k1) * std::sqrt(1 - s * s) / v;
      (ts > stick_duration ? lo : hi) = v;
    }
    p.v = 0.5 * (lo + hi);
  } else {
    p.v = 0.5 * vmax;
  }
  c.omega = w;
  const double s = p.v / vmax;
  c.t_stop = std::asin(s) / w;
  c.t_stick = (fs / p.k1) * std::cos(w * c.t_stop) / p.v;
  return c;
}

/// Striker in free flight to the gap (k2 -> 0, c2 = 0): x2 = x20 + V t reaches the gap at (gap - x20) / V, then
/// the Kelvin-Voigt contact of eq 6 (m2 d'' = -k0 d - c0 d') releases when k0 d + c0 d' = 0, after
/// tau = (pi - atan(c0 wd / (k0 - c0 a))) / wd with a = c0 / (2 m2), wd = sqrt(k0/m2 - a^2).
struct FreeFlight {
  Params p;
  State y0;
  double t_on, t_off, rebound_velocity;
};

inline FreeFlight free_flight(double c0 = 0.1) {
  FreeFlight f;
  Params& p = f.p;
  p.k2 = 1e-9, p.c2 = 0.0, p.m2 = 100.0, p.k0 = 9e6, p.c0 = c0, p.gap = 0.02;
  const double V = 1.0, x20 = -0.01;
  f.y0 = {0.0, x20, 0.0, V};
  f.t_on = (p.gap - x20) / V;
  const double a = p.c0 / (2 * p.m2), wd = std::sqrt(p.k0 / p.m2 - a * a);
  const double tau = (kPi - std::atan(p.c0 * wd / (p.k0 - p.c0 * a))) / wd;
  f.t_off = f.t_on + tau;
  // delta = (V / wd) e^{-a t} sin(wd t); velocity at release
  f.rebound_velocity = (V / wd) * std::exp(-a * tau) * (-a * std::sin(wd * tau) + wd * std::cos(wd * tau));
  return f;
}

/// Grazing contact: the bit stuck (huge friction, a creeping drive), the striker oscillating on k2 (c2 = 0)
/// from x2 = -X at rest, so x2 = -X cos(w2 t) + O(v t) peaks at +X at t = pi / w2. The gap sits `depth` below
/// the peak, so the contact lasts about 2 sqrt(2 depth / (X w2^2)).
struct Grazing {
  Params p;
  State y0;
  double t_peak, duration;
};

inline Grazing grazing(double depth) {
  Grazing g;
  Params& p = g.p;
  const double X = 0.05;
  p.v = 1e-12, p.mu = 50.0, p.c2 = 0.0, p.k2 = 35156.0, p.m2 = 100.0, p.gap = X - depth;
  g.y0 = {0.0, -X, -p.v, 0.0};
  const double w2 = std::sqrt(p.k2 / p.m2);
  g.t_peak = kPi / w2;
  g.duration = 2 * std::sqrt(2 * depth / (X * w2 * w2));
  return g;
}

}  // namespace vibrodrill::reference

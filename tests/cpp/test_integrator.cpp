// The hybrid integrator against problems with known answers (tests/reference/problems.hpp).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "reference/problems.hpp"
#include "reference/solution_helpers.hpp"
#include "vibrodrill/integrator.hpp"

using namespace vibrodrill;
namespace ref = vibrodrill::reference;
using ref::events_of;

namespace {

std::vector<double> grid(double t_end, int n) {
  std::vector<double> t(n + 1);
  for (int i = 0; i <= n; ++i) t[i] = t_end * i / n;
  t[n] = t_end;
  return t;
}

Options tol(double rtol, double atol) {
  Options o;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

}  // namespace

// Fact: with friction negligible and no impact, eq 5 is linear, x(t) = expm(S t) x0 exactly.
TEST(Integrator, LinearSystemMatchesMatrixExponential) {
  for (Method method : {Method::Bdf, Method::Adams}) {
    Params p = ref::paper(false);
    p.mu = 1e-12;  // friction force 2.5e-9 N: below the tolerance, and the bit never stops (u > 0)
    Options o = tol(1e-11, 1e-13);
    o.method = method;
    const State y0{0.01, -0.01, 0.0, 0.0};
    const auto t = grid(5.0, 50);
    const Solution s = simulate(p, o, 5.0, y0, t);
    ASSERT_EQ(s.t.size(), t.size());
    EXPECT_EQ(s.events.size(), 0u);
    Eigen::Matrix4d S = Eigen::Matrix4d::Zero();
    S(0, 2) = S(1, 3) = 1.0;
    S(2, 0) = -(p.k1 + p.k2) / p.m1, S(2, 1) = p.k2 / p.m1;
    S(3, 0) = p.k2 / p.m2, S(3, 1) = -p.k2 / p.m2, S(3, 3) = -p.c2 / p.m2;
    const Eigen::Vector4d x0(y0[0], y0[1], y0[2], y0[3]);
    double worst = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      const Eigen::Vector4d exact = (S * t[k]).exp() * x0;
      for (int i = 0; i < 2; ++i) worst = std::max(worst, std::fabs(s.y[4 * k + i] - exact[i]));
    }
    EXPECT_LT(worst, 1e-8) << "method " << static_cast<int>(method);  // amplitude 1e-2 m
  }
}

// Fact: the 1-DOF Coulomb block first stops at t1 = asin(v k1/(Fs w))/w and sticks for (Fs/k1) cos(w t1)/v.
TEST(Integrator, CoulombBlockStickAndSlipTimes) {
  const auto c = ref::coulomb_block();
  for (double rtol : {1e-6, 1e-10}) {
    const Solution s = simulate(c.p, tol(rtol, rtol * 1e-2), 1.0, c.y0, {});
    const auto sticks = events_of(s, EventKind::Stick), slips = events_of(s, EventKind::Slip);
    ASSERT_GE(sticks.size(), 1u);
    ASSERT_GE(slips.size(), 1u);
    EXPECT_NEAR(sticks[0], c.t_stop, 50 * rtol);
    EXPECT_NEAR(slips[0] - sticks[0], c.t_stick, 50 * rtol);
    EXPECT_TRUE(events_of(s, EventKind::Reversal).empty());
  }
}

// Fact: a stick of one millisecond is found at every tolerance, with the right duration.
TEST(Integrator, MillisecondStickFoundAtAnyTolerance) {
  const auto c = ref::coulomb_block(1e-3);
  ASSERT_NEAR(c.t_stick, 1e-3, 1e-9);
  for (double rtol : {1e-3, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12}) {
    const Solution s = simulate(c.p, tol(rtol, 1e-6 * rtol), 0.9 * (c.t_stop + 2 * ref::kPi / c.omega), c.y0, {});
    const auto sticks = events_of(s, EventKind::Stick), slips = events_of(s, EventKind::Slip);
    ASSERT_EQ(sticks.size(), 1u) << "rtol " << rtol;
    ASSERT_EQ(slips.size(), 1u) << "rtol " << rtol;
    EXPECT_NEAR(sticks[0], c.t_stop, 1e-6 + 10 * rtol) << "rtol " << rtol;
    EXPECT_NEAR(slips[0] - sticks[0], 1e-3, 1e-6 + 10 * rtol) << "rtol " << rtol;
  }
}

// Fact: in stick the bit's absolute position does not move and its velocity is exactly zero (no creep).
TEST(Integrator, StickHasZeroCreep) {
  const auto c = ref::coulomb_block();
  const auto t = grid(1.0, 2000);
  const Solution s = simulate(c.p, tol(1e-6, 1e-8), 1.0, c.y0, t);
  double x_stick = std::nan("");
  int n_stick = 0;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    if (s.bit_mode[k] != static_cast<std::int8_t>(BitMode::Stick)) continue;
    ++n_stick;
    EXPECT_EQ(s.y[4 * k + 2], -c.p.v);  // exactly: u = x1' + v = 0
    if (std::isnan(x_stick)) x_stick = s.x_abs[k];
    EXPECT_NEAR(s.x_abs[k], x_stick, 1e-14);
  }
  EXPECT_GT(n_stick, 10);
}

// Fact: a bit pushed back by a compressed spring reverses where u = 0 with A < -Fs, at
// sin(w t) = v / ((x0 - x*) w), x* = -Fs/k1; then it slides backward.
TEST(Integrator, ReversalIsHandled) {
  auto c = ref::coulomb_block();
  const double fs = c.p.mu * c.p.m1 * c.p.g, xs = -fs / c.p.k1, x0 = 0.5;
  const State y0{x0, 0.0, 0.0, 0.0};
  const double t_rev = std::asin(c.p.v / ((x0 - xs) * c.omega)) / c.omega;
  const auto t = grid(0.2, 400);
  const Solution s = simulate(c.p, tol(1e-10, 1e-12), 0.2, y0, t);
  const auto rev = events_of(s, EventKind::Reversal);
  ASSERT_FALSE(rev.empty());
  EXPECT_NEAR(rev[0], t_rev, 1e-8);
  bool backward = false;
  for (std::size_t k = 0; k < s.t.size(); ++k)
    if (s.t[k] > rev[0] && s.t[k] < rev[0] + 0.05) {
      backward = true;
      EXPECT_EQ(s.bit_mode[k], static_cast<std::int8_t>(BitMode::SlipBackward));
      EXPECT_LT(s.y[4 * k + 2] + c.p.v, 0.0);
      EXPECT_LT(s.friction[k], 0.0);  // friction opposes backward sliding
    }
  EXPECT_TRUE(backward);
}

// Fact: the striker in free flight reaches the gap at (gap - x20)/V; the Kelvin-Voigt contact releases after
// the closed-form time and rebounds with the closed-form velocity.
TEST(Integrator, FreeFlightContactTimes) {
  for (double c0 : {0.0, 0.1, 6000.0}) {
    const auto f = ref::free_flight(c0);
    for (Method method : {Method::Bdf, Method::Adams}) {
      Options o = tol(1e-10, 1e-12);
      o.method = method;
      const Solution s = simulate(f.p, o, 0.1, f.y0, {});
      const auto on = events_of(s, EventKind::ContactOn), off = events_of(s, EventKind::ContactOff);
      ASSERT_EQ(on.size(), 1u) << "c0 " << c0;
      ASSERT_EQ(off.size(), 1u) << "c0 " << c0;
      EXPECT_NEAR(on[0], f.t_on, 1e-9);
      EXPECT_NEAR(off[0], f.t_off, 1e-8) << "c0 " << c0;
      // rebound velocity at release
      std::size_t k = 0;
      while (s.events.kind[k] != static_cast<std::int8_t>(EventKind::ContactOff)) ++k;
      EXPECT_NEAR(s.events.state[4 * k + 3], f.rebound_velocity, 1e-6) << "c0 " << c0;
      EXPECT_EQ(s.mode_end.contact, ContactMode::Free);
    }
  }
}

// Fact: a grazing contact, the striker 1 nm past the gap for ~20 us, is found at the analytic time when the
// tolerance resolves a nanometre; the end-of-step sign test alone (detect_grazing off) misses it.
TEST(Integrator, GrazingContactAtTightTolerance) {
  for (double depth : {1e-9, 1e-8}) {
    const auto g = ref::grazing(depth);
    ASSERT_LT(g.duration, 1e-4);
    for (double rtol : {1e-11, 1e-12}) {
      Options o = tol(rtol, 1e-14);
      const Solution s = simulate(g.p, o, 1.5 * g.t_peak, g.y0, {});
      const auto on = events_of(s, EventKind::ContactOn), off = events_of(s, EventKind::ContactOff);
      ASSERT_EQ(on.size(), 1u) << "rtol " << rtol << " depth " << depth;
      ASSERT_EQ(off.size(), 1u) << "rtol " << rtol << " depth " << depth;
      EXPECT_NEAR(on[0], g.t_peak - 0.5 * g.duration, 0.05 * g.duration);
      EXPECT_NEAR(off[0], g.t_peak + 0.5 * g.duration, 0.05 * g.duration);
      o.detect_grazing = false;
      const Solution naive = simulate(g.p, o, 1.5 * g.t_peak, g.y0, {});
      EXPECT_TRUE(events_of(naive, EventKind::ContactOn).empty()) << "the naive sign test should miss it";
    }
  }
}

// Fact: at any tolerance, every crossing of the gap that the solver's own interpolated trajectory makes is
// reported. The naive run (no extremum guards) takes the same steps; where its interpolant, sampled every
// microsecond, rises above the gap, the default run must report contact there.
TEST(Integrator, GrazingContactFoundAtAnyTolerance) {
  const auto g = ref::grazing(1e-9);
  int crossings_in_interpolant = 0;
  for (double rtol : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12}) {
    Options o = tol(rtol, 1e-14);
    o.detect_grazing = false;
    std::vector<double> t;
    for (double tk = g.t_peak - 0.02; tk < g.t_peak + 0.02; tk += 1e-6) t.push_back(tk);
    const Solution naive = simulate(g.p, o, g.t_peak + 0.03, g.y0, t);
    double first_above = -1;
    for (std::size_t k = 0; k < naive.t.size() && first_above < 0; ++k)
      if (naive.y[4 * k + 1] > g.p.gap) first_above = naive.t[k];
    o.detect_grazing = true;
    const Solution s = simulate(g.p, o, g.t_peak + 0.03, g.y0, {});
    const auto on = events_of(s, EventKind::ContactOn);
    if (first_above >= 0) {
      ++crossings_in_interpolant;
      ASSERT_EQ(on.size(), 1u) << "rtol " << rtol;
      EXPECT_NEAR(on[0], first_above, 2e-6) << "rtol " << rtol;
    }
  }
  EXPECT_GE(crossings_in_interpolant, 3);  // the scene does graze at several tolerances
}

// Fact: energy is conserved: stored - stored(0) = drive work - dissipation - contact release (+ external work),
// to 1e-8 of the drive work over 30 s in both readings of eq 4, with impacts. What is left is BDF's own error in
// the integrated powers, which falls with the tolerance (1.1e-8 at rtol 1e-10, 1.5e-9 at 1e-11).
TEST(Integrator, EnergyBalanceCloses) {
  for (auto reading : {AddedFriction::NormalForce, AddedFriction::Literal}) {
    Params p = ref::paper(true);
    p.added_friction = reading;
    Options o = tol(1e-11, 1e-13);
    o.energy = true;
    const Solution s = simulate(p, o, 30.0, State{0, 0, 0, 0}, {});
    const auto& e = s.energy_end;
    ASSERT_GT(e[kDriveWork], 0.0);
    EXPECT_GT(e[kFrictionDissipation], 0.0);
    EXPECT_GT(e[kDamperDissipation], 0.0);
    EXPECT_GE(e[kContactDissipation], 0.0);
    EXPECT_LT(std::fabs(e[kResidual]), 1e-8 * e[kDriveWork])
        << "residual " << e[kResidual] << " of drive work " << e[kDriveWork];
    EXPECT_GT(events_of(s, EventKind::ContactOn).size(), 10u);  // the scene has impacts
  }
}

// Fact: samples come from the interpolant: the sample at T equals the end state of a run that stops at T.
TEST(Integrator, SamplesMatchEndStateOfShorterRun) {
  const Params p = ref::paper(true);
  const Options o = tol(1e-10, 1e-12);
  const Solution full = simulate(p, o, 12.0, State{0, 0, 0, 0}, grid(12.0, 120));
  const Solution part = simulate(p, o, 9.0, State{0, 0, 0, 0}, {});
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(full.y[4 * 90 + i], part.y_end[i], 2e-7);
  EXPECT_EQ(full.t[90], 9.0);
}

// Fact: BDF and Adams integrate the same hybrid system: same event sequence, close times.
TEST(Integrator, BdfAndAdamsAgree) {
  const Params p = ref::paper(true);
  Options a = tol(1e-10, 1e-12), b = a;
  b.method = Method::Adams;
  const Solution sa = simulate(p, a, 25.0, State{0, 0, 0, 0}, {});
  const Solution sb = simulate(p, b, 25.0, State{0, 0, 0, 0}, {});
  ASSERT_EQ(sa.events.size(), sb.events.size());
  ASSERT_GT(sa.events.size(), 5u);
  for (std::size_t i = 0; i < sa.events.size(); ++i) {
    EXPECT_EQ(sa.events.kind[i], sb.events.kind[i]);
    EXPECT_NEAR(sa.events.t[i], sb.events.t[i], 1e-5);  // 25 s of self-excited motion at rtol 1e-10
  }
}

TEST(Integrator, CountersAccumulateAcrossReinit) {
  const Solution s = simulate(ref::paper(true), Options(), 30.0, State{0, 0, 0, 0}, {});
  EXPECT_GT(s.stats.events, 10);
  EXPECT_LE(s.stats.reinits, s.stats.events);  // simultaneous events share one ReInit
  EXPECT_GT(s.stats.steps, 1000);
  EXPECT_GE(s.stats.rhs_evals, s.stats.steps);
  EXPECT_GT(s.stats.jac_evals, 0);
  EXPECT_GT(s.stats.root_evals, s.stats.steps);
  EXPECT_NEAR(s.stats.time_stick + s.stats.time_slip_forward + s.stats.time_slip_backward, 30.0, 1e-9);
}

TEST(Integrator, BudgetsRaiseTypedErrors) {
  Options o;
  o.max_steps = 100;
  try {
    simulate(ref::paper(true), o, 10.0, State{0, 0, 0, 0}, {});
    FAIL() << "expected BudgetError";
  } catch (const BudgetError& e) {
    EXPECT_GT(e.t(), 0.0);
    EXPECT_NE(std::string(e.what()).find("max_steps"), std::string::npos);
    EXPECT_FALSE(e.mode().empty());
  }
  o = Options();
  o.max_events = 3;
  auto c = ref::coulomb_block();
  c.p.v_cr = 0.5;  // falling friction: steady stick-slip, two events a cycle
  EXPECT_THROW(simulate(c.p, o, 10.0, c.y0, {}), BudgetError);
}

// Fact: accumulating events are reported as Zeno with where they happened (here forced by a wide window).
TEST(Integrator, ZenoGuardReportsTimeAndMode) {
  Options o;
  o.zeno_dt = 10.0;
  o.zeno_events = 4;
  auto c = ref::coulomb_block();
  c.p.v_cr = 0.5;
  try {
    simulate(c.p, o, 10.0, c.y0, {});
    FAIL() << "expected ZenoError";
  } catch (const ZenoError& e) {
    EXPECT_GT(e.t(), 0.0);
    EXPECT_NE(std::string(e.what()).find("Zeno"), std::string::npos);
  }
}

TEST(Integrator, BadArgumentsThrowInvalidArgument) {
  const Params p;
  EXPECT_THROW(simulate(p, Options(), 0.0, State{0, 0, 0, 0}, {}), std::invalid_argument);
  EXPECT_THROW(simulate(p, Options(), 1.0, State{0, 0, 0, 0}, {0.5, 0.2}), std::invalid_argument);
  EXPECT_THROW(simulate(p, Options(), 1.0, State{0, 0, 0, 0}, {2.0}), std::invalid_argument);
  EXPECT_THROW(simulate(p, Options(), 1.0, State{std::nan(""), 0, 0, 0}, {}), std::invalid_argument);
  Options o;
  o.rtol = 0;
  EXPECT_THROW(simulate(p, o, 1.0, State{0, 0, 0, 0}, {}), std::invalid_argument);
}

// Fact: a damped contact lets go at zero force while still pressed in, delta = (V / wd) e^{-a tau} sin(wd tau) > 0
// (the Kelvin-Voigt reference), and the contact-spring energy k0 delta^2 / 2 stored then is the contact release:
// booked, the balance closes to 1e-9 of the blow's energy; left out, the residual would be the whole release.
TEST(Integrator, ContactReleaseIsTheSpringEnergyLeftAtTheRelease) {
  for (double c0 : {1e2, 1e4}) {
    const auto f = ref::free_flight(c0);
    Options o = tol(1e-12, 1e-14);
    o.energy = true;
    const Solution s = simulate(f.p, o, f.t_off + 0.01, f.y0, {});
    const double a = c0 / (2 * f.p.m2), wd = std::sqrt(f.p.k0 / f.p.m2 - a * a), tau = f.t_off - f.t_on;
    const double delta = std::exp(-a * tau) * std::sin(wd * tau) / wd;  // V = 1 m/s
    const double release = 0.5 * f.p.k0 * delta * delta;
    const auto& e = s.energy_end;
    const double kinetic = 0.5 * f.p.m2 * f.y0[3] * f.y0[3];  // the energy of the blow, 50 J
    EXPECT_NEAR(e[kContactRelease], release, 1e-6 * release) << "c0 = " << c0;
    EXPECT_LT(std::fabs(e[kResidual]), 1e-9 * kinetic) << "c0 = " << c0;
    if (c0 >= 1e4) {
      EXPECT_GT(release, 1e3 * std::fabs(e[kResidual]));  // what an account without the release would miss
    }
  }
}

// Fact: every early stop carries the run up to its last settled time, marked incomplete.
TEST(Integrator, EarlyStopsCarryThePartialSolution) {
  Options o;
  o.max_steps = 300;
  o.energy = true;
  try {
    simulate(ref::paper(true), o, 10.0, State{0, 0, 0, 0}, grid(10.0, 1000));
    FAIL() << "expected BudgetError";
  } catch (const BudgetError& e) {
    ASSERT_TRUE(e.partial());
    const Solution& s = *e.partial();
    EXPECT_FALSE(s.complete);
    EXPECT_EQ(s.t_requested, 10.0);
    EXPECT_GT(s.t_end, 0.0);
    EXPECT_LE(s.t_end, e.t());
    ASSERT_FALSE(s.t.empty());
    EXPECT_LE(s.t.back(), s.t_end);
    EXPECT_EQ(s.y.size(), 4 * s.t.size());
    EXPECT_GE(s.stats.steps, 300);
    EXPECT_EQ(s.options.max_steps, 300);
    EXPECT_LT(std::fabs(s.energy_end[kResidual]), 1e-6 * s.energy_end[kDriveWork]);
  }
  Options z;
  z.zeno_dt = 10.0;
  z.zeno_events = 4;
  auto c = ref::coulomb_block();
  c.p.v_cr = 0.5;
  try {
    simulate(c.p, z, 10.0, c.y0, {});
    FAIL() << "expected ZenoError";
  } catch (const ZenoError& e) {
    ASSERT_TRUE(e.partial());
    EXPECT_EQ(e.partial()->events.size(), 4u);  // the events that made the Zeno point, all kept
    EXPECT_EQ(e.partial()->t_end, e.t());
  }
  const Solution full = simulate(c.p, Options(), 1.0, c.y0, {});
  EXPECT_TRUE(full.complete);
  EXPECT_EQ(full.t_end, 1.0);
}

// Fact: the cancellation hook is polled about every kCancelPollSeconds of wall time, and stopping raises
// Interrupted (not an IntegrationError) with the partial Solution.
TEST(Integrator, CancelHookStopsTheRunWithInterrupted) {
  static_assert(!std::is_base_of_v<IntegrationError, Interrupted>, "an interrupt is not a failure");
  int polls = 0;
  const auto start = std::chrono::steady_clock::now();
  const CancelHook hook = [&] { return ++polls == 10; };
  try {
    simulate(ref::paper(true), Options(), 1e5, State{0, 0, 0, 0}, {}, hook);
    FAIL() << "expected Interrupted";
  } catch (const Interrupted& e) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(polls, 10);
    EXPECT_GT(wall, 8 * kCancelPollSeconds);  // the polls are spaced in wall time, not in steps
    EXPECT_LT(wall, 1.0);
    ASSERT_TRUE(e.partial());
    EXPECT_EQ(e.partial()->t_end, e.t());
    EXPECT_GT(e.partial()->stats.events, 0);
    EXPECT_NE(std::string(e.what()).find("interrupted at t = "), std::string::npos);
  }
  const Solution s = simulate(ref::paper(true), Options(), 1.0, State{0, 0, 0, 0}, {}, [] { return false; });
  EXPECT_TRUE(s.complete);
}

// Fact: the default step budget scales with the run (kStepsPerSecond, at least kStepFloor); max_steps overrides.
TEST(Integrator, DefaultStepBudgetScalesWithTheRun) {
  Options o;
  EXPECT_EQ(o.max_steps, 0);
  EXPECT_EQ(o.step_budget(1.0), kStepFloor);
  EXPECT_EQ(o.step_budget(100.0), 100 * kStepsPerSecond);
  EXPECT_EQ(o.step_budget(1e300), std::numeric_limits<long>::max());
  o.max_steps = 123;
  EXPECT_EQ(o.step_budget(1e6), 123);
  const Solution s = simulate(ref::paper(true), Options(), 5.0, State{0, 0, 0, 0}, {});
  EXPECT_EQ(s.options.max_steps, kStepFloor);  // the budget used is recorded
  const Solution l = simulate(ref::paper(true), Options(), 30.0, State{0, 0, 0, 0}, {});
  EXPECT_EQ(l.options.max_steps, 30 * kStepsPerSecond);
}

// Fact: inputs that would reach SUNDIALS as an invalid call, or allocate without bound, are refused naming them.
TEST(Integrator, InputsThatNeedTEndAreCheckedNamingThem) {
  const Params p;
  auto message = [&](const Options& o, double t_end, const std::vector<double>& t_eval) -> std::string {
    try {
      simulate(p, o, t_end, State{0, 0, 0, 0}, t_eval);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message(Options(), 1e-300, {}).rfind("t_end = 1e-300 is out of range: must be >= 1e-150 s", 0), 0u);
  EXPECT_EQ(message(Options(), 1e15, {}).rfind("t_end = 1000000000000000.0 is out of range: must be <= ", 0), 0u);
  Options o;
  o.max_step = 5e-324;
  EXPECT_EQ(message(o, 1.0, {}).rfind("max_step = 5e-324 is out of range: must be >= ", 0), 0u);
  o = Options();
  o.method = Method::DormandPrince;
  o.fixed_step = 2.0;
  EXPECT_EQ(message(o, 1.0, {}).rfind("fixed_step = 2.0 is out of range: must be <= t_end = 1.0 s", 0), 0u);
  o = Options();
  o.max_samples = 10;
  EXPECT_EQ(message(o, 1.0, grid(1.0, 10)).rfind("t_eval = <11 times> is out of range: 11 samples", 0), 0u);
  EXPECT_EQ(message(o, 1.0, grid(1.0, 9)), "");
  o = Options();
  o.rtol = 1.0;
  EXPECT_EQ(message(o, 1.0, {}).rfind("rtol = 1.0 is out of range: must be <= 0.001", 0), 0u);
  o = Options();
  o.atol = 5e-324;
  EXPECT_EQ(message(o, 1.0, {}).rfind("atol = 5e-324 is out of range: must be >= 1e-30", 0), 0u);
  for (Method m : {Method::Bdf, Method::Adams, Method::DormandPrince, Method::Verner}) {
    o = Options();
    o.method = m;
    EXPECT_TRUE(simulate(p, o, 1e-150, State{0, 0, 0, 0}, {0.0, 1e-150}).complete);  // tiny but valid
  }
}

namespace {

// The striker on the gap at rest, pulled inward by the bit (x1' = 0.5 stretches spring 6): x2' = 0, x2'' > 0.
Params on_the_gap_pulled_in() {
  Params p;
  p.m1 = 316.0, p.k1 = 1e5, p.k2 = 31623.0, p.c2 = 0.0, p.v = 1.0, p.mu = 0.316, p.v_cr = 1.0;
  p.gap = 0.0, p.k0 = 1e6, p.c0 = 0.0;
  return p;
}

// Whether every sample of a free striker is outside the bit (x2 <= gap + tol).
bool free_means_outside(const Solution& s, double gap, double tol) {
  for (std::size_t k = 0; k < s.t.size(); ++k)
    if (s.contact[k] == static_cast<std::int8_t>(ContactMode::Free) && s.y[4 * k + 1] > gap + tol) return false;
  return true;
}

}  // namespace

// Fact: a launch on the gap with x2' = 0 that the forces push inward (x2'' > 0) touches from t = 0; both contact
// guards start at zero there and the library drops them, so a run that missed the touch would pass 3 cm into the bit
// untouched.
TEST(Integrator, ALaunchOnTheGapPulledInwardTouchesAtOnce) {
  const Params p = on_the_gap_pulled_in();
  const State y0{0.0, 0.0, 0.5, 0.0};
  EXPECT_EQ(Model(p).section_direction(y0.data(), Mode{}), 1);
  EXPECT_EQ(Model(p).initial_mode(y0.data()).contact, ContactMode::Touching);
  for (Method m : {Method::Bdf, Method::Adams, Method::DormandPrince, Method::Verner}) {
    Options o;
    o.method = m;
    const Solution s = simulate(p, o, 0.5, y0, grid(0.5, 5000));
    EXPECT_EQ(s.contact[0], static_cast<std::int8_t>(ContactMode::Touching)) << static_cast<int>(m);
    EXPECT_TRUE(free_means_outside(s, p.gap, 1e-9)) << static_cast<int>(m);
  }
  // Pushed outward (x1' = -0.5 compresses spring 6), the same launch starts free.
  const State out{0.0, 0.0, -0.5, 0.0};
  EXPECT_EQ(Model(p).initial_mode(out.data()).contact, ContactMode::Free);
}

// Fact: a launch 1e-300 m below the gap moving in reaches it at t ~ 1e-299 s, inside the root finder's tolerance of
// t = 0, where the library drops the root (left to it, contact would come 4.6 ms late): it touches from t = 0. Far
// below the gap, or moving out, it is free.
TEST(Integrator, ALaunchAHairBelowTheGapTouchesAtOnce) {
  Params p = on_the_gap_pulled_in();
  p.c0 = 0.1;
  const Model model(p);
  EXPECT_EQ(model.initial_mode(State{-0.02694, -1e-300, -0.18187, 0.10045}.data()).contact, ContactMode::Touching);
  EXPECT_EQ(model.initial_mode(State{-0.02694, -1e-300, -0.18187, -0.10045}.data()).contact, ContactMode::Free);
  EXPECT_EQ(model.initial_mode(State{-0.02694, -1e-3, -0.18187, 0.10045}.data()).contact, ContactMode::Free);
  Options o = tol(1e-8, 1e-10);
  o.method = Method::DormandPrince;
  const Solution s = simulate(p, o, 0.1, State{-0.02694, -1e-300, -0.18187, 0.10045}, grid(0.1, 1000));
  EXPECT_EQ(s.contact[0], static_cast<std::int8_t>(ContactMode::Touching));
  EXPECT_TRUE(free_means_outside(s, p.gap, 1e-9));
}

// Fact: a state that overflows is reported as such (which component, when) with what to do, not in the library's
// words alone ("the right-hand side failed in a recoverable manner, but no recovery is possible").
TEST(Integrator, AnOverflowSaysTheStateBecameNonFinite) {
  Params p;
  p.v_cr = 1e-12;  // eq 1's cubic is 1e36 times the static friction at |u| = 1.5 m/s
  for (Method m : {Method::DormandPrince, Method::Verner}) {
    Options o;
    o.method = m;
    try {
      simulate(p, o, 1.0, State{0, 0, 0, 0}, {});
      ADD_FAILURE() << "no SolverError, method " << static_cast<int>(m);
    } catch (const SolverError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("the derivative of the state became non-finite (x1'' = "), std::string::npos) << what;
      EXPECT_NE(what.find("the scene is unstable, or too stiff for this method"), std::string::npos) << what;
    }
  }
}

// Fact: the first step after a switch is capped by the slope of eq 1's cubic too. With step-end location a blow
// is switched on 2 cm deep at 6 m/s of bit velocity, where mu N shape'(u) / m1 is 100 times the contact's
// frequency; the cap from the springs alone let Dormand-Prince's first step overflow (ARK_UNREC_RHSFUNC_ERR).
TEST(Integrator, StepEndSwitchIntoAStiffSlideIsCappedByTheFrictionSlope) {
  Params p;
  p.m1 = 125.0, p.m2 = 42.34, p.k1 = 78125.0, p.k2 = 24047.0, p.c2 = 14.14, p.v = 0.559, p.mu = 0.2723;
  p.v_cr = 1.0, p.gap = 0.000886, p.k0 = 8.12e7, p.c0 = 1.0;
  const State y{-0.39975, 0.02211, 5.5429, 29.055};  // the state of that switch
  const Model model(p);
  const Forces f = model.forces(y.data(), Mode{BitMode::SlipForward, ContactMode::Touching});
  EXPECT_GE(model.fastest_rate(y.data(), Mode{BitMode::SlipForward, ContactMode::Touching}),
            f.threshold * model.shape_slope(y[2] + p.v) / p.m1);
  Options o = tol(4.5e-8, 5.7e-10);
  o.method = Method::DormandPrince;
  o.event_location = EventLocation::StepEnd;
  EXPECT_TRUE(simulate(p, o, 3.0, State{0.0, -0.04457, -0.34, 0.0}, {}).complete);
}

// Fact: a launch at rest with the applied force exactly at the threshold and rising slips from t = 0. The stick's
// exit guard starts on zero there, the library drops it, and the bit stayed stuck for 4.4 ms past its threshold.
TEST(Integrator, ALaunchAtRestOnItsThresholdWithTheForceRisingSlipsAtOnce) {
  const Params p;
  const double threshold = p.mu * (p.m1 * p.g);
  double x2 = threshold / p.k2;  // x1 = 0: A = k2 x2
  while (p.k2 * x2 != threshold) x2 = std::nextafter(x2, p.k2 * x2 < threshold ? 1.0 : -1.0);
  // A' = -(k1 + k2) x1' + k2 x2' with x1' = -v: rising for x2' = 0.5, falling back for x2' = -2 (k1 + k2) v / k2.
  const State rising{0.0, x2, -p.v, 0.5}, falling{0.0, x2, -p.v, -2.0 * (p.k1 + p.k2) * p.v / p.k2};
  const Model model(p);
  EXPECT_EQ(model.initial_mode(rising.data()).bit, BitMode::SlipForward);
  EXPECT_EQ(model.initial_mode(falling.data()).bit, BitMode::Stick);
  for (Method m : {Method::Bdf, Method::DormandPrince}) {
    Options o;
    o.method = m;
    const Solution s = simulate(p, o, 0.01, rising, grid(0.01, 10));
    EXPECT_EQ(s.bit_mode[0], static_cast<std::int8_t>(BitMode::SlipForward)) << static_cast<int>(m);
    EXPECT_GT(s.y[4 * 1 + 2] + p.v, 0.0) << static_cast<int>(m);  // sliding forward at 1 ms
  }
}

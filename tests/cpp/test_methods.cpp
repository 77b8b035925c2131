// The pluggable methods and the alternative formulations against problems with known answers
// (tests/reference/problems.hpp): explicit Runge-Kutta with root finding, regularised friction, the plain sign
// function on a fixed step, and the paper's step-end test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "reference/problems.hpp"
#include "reference/solution_helpers.hpp"
#include "vibrodrill/integrator.hpp"

using namespace vibrodrill;
namespace ref = vibrodrill::reference;
using ref::events_of;

namespace {

Options with(Method method, double rtol, double atol) {
  Options o;
  o.method = method;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

std::vector<double> grid(double t0, double t1, double dt) {
  std::vector<double> t;
  for (double tk = t0; tk <= t1; tk += dt) t.push_back(tk);
  return t;
}

const char* name(Method m) {
  switch (m) {
    case Method::Bdf: return "bdf";
    case Method::Adams: return "adams";
    case Method::DormandPrince: return "dopri5";
    case Method::Verner: return "verner";
    case Method::Fehlberg: return "fehlberg8";
  }
  return "?";
}

constexpr Method kExplicit[] = {Method::DormandPrince, Method::Verner};

}  // namespace

// Fact: the explicit pairs locate the Coulomb block's stop at asin(v k1/(Fs w))/w and its stick duration
// (Fs/k1) cos(w t1)/v as well as CVODE does (error ~ tolerance).
TEST(Methods, ExplicitCoulombBlockStickAndSlipTimes) {
  const auto c = ref::coulomb_block();
  for (Method m : kExplicit)
    for (double rtol : {1e-6, 1e-10}) {
      const Solution s = simulate(c.p, with(m, rtol, rtol * 1e-2), 1.0, c.y0, {});
      const auto sticks = events_of(s, EventKind::Stick), slips = events_of(s, EventKind::Slip);
      ASSERT_GE(sticks.size(), 1u) << name(m);
      ASSERT_GE(slips.size(), 1u) << name(m);
      EXPECT_NEAR(sticks[0], c.t_stop, 50 * rtol) << name(m) << " rtol " << rtol;
      EXPECT_NEAR(slips[0] - sticks[0], c.t_stick, 50 * rtol) << name(m) << " rtol " << rtol;
      EXPECT_TRUE(events_of(s, EventKind::Reversal).empty());
      EXPECT_GT(s.stats.rhs_evals, 6 * s.stats.steps) << "an explicit pair costs >= 6 stages a step";
      EXPECT_EQ(s.stats.jac_evals, 0);
    }
}

// Fact: the explicit pairs find the striker's free-flight contact at (gap - x20)/V and its Kelvin-Voigt release
// at the closed-form time, with the closed-form rebound velocity.
TEST(Methods, ExplicitFreeFlightContactTimes) {
  for (double c0 : {0.0, 0.1, 6000.0}) {
    const auto f = ref::free_flight(c0);
    for (Method m : kExplicit) {
      const Solution s = simulate(f.p, with(m, 1e-10, 1e-12), 0.1, f.y0, {});
      const auto on = events_of(s, EventKind::ContactOn), off = events_of(s, EventKind::ContactOff);
      ASSERT_EQ(on.size(), 1u) << name(m) << " c0 " << c0;
      ASSERT_EQ(off.size(), 1u) << name(m) << " c0 " << c0;
      EXPECT_NEAR(on[0], f.t_on, 1e-9) << name(m);
      EXPECT_NEAR(off[0], f.t_off, 1e-8) << name(m) << " c0 " << c0;
      std::size_t k = 0;
      while (s.events.kind[k] != static_cast<std::int8_t>(EventKind::ContactOff)) ++k;
      EXPECT_NEAR(s.events.state[4 * k + 3], f.rebound_velocity, 1e-6) << name(m);
    }
  }
}

// Fact: the extremum companions work with ARKODE's root finding too: a 1-ms stick is found once, with its
// duration, at every tolerance from 1e-4 to 1e-12; at 1e-3, where it may be absent, it is missing only if the
// solver's own trajectory (its dense output, sampled every microsecond) never reaches u = 0.
TEST(Methods, ExplicitMillisecondStickFoundAtAnyTolerance) {
  const auto c = ref::coulomb_block(1e-3);
  const auto t = grid(c.t_stop - 0.05, c.t_stop + 0.05, 1e-6);
  for (Method m : kExplicit)
    for (double rtol : {1e-3, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12}) {
      const Solution s =
          simulate(c.p, with(m, rtol, 1e-6 * rtol), 0.9 * (c.t_stop + 2 * ref::kPi / c.omega), c.y0, t);
      const auto sticks = events_of(s, EventKind::Stick), slips = events_of(s, EventKind::Slip);
      if (rtol == 1e-3 && sticks.empty()) {
        double u_min = 1e300;
        for (std::size_t k = 0; k < s.t.size(); ++k) u_min = std::min(u_min, s.y[4 * k + 2] + c.p.v);
        EXPECT_GT(u_min, 0.0) << name(m) << ": the trajectory reaches u = 0 but no stick was reported";
        continue;
      }
      ASSERT_EQ(sticks.size(), 1u) << name(m) << " rtol " << rtol;
      ASSERT_EQ(slips.size(), 1u) << name(m) << " rtol " << rtol;
      // The stop is nearly tangential: u' = -(Fs/m1) cos(w t1) ~ -0.05 m/s^2 there, so a global velocity error
      // of a few rtol x 0.5 m/s moves it by tens of rtol seconds (Verner's large steps show it).
      EXPECT_NEAR(sticks[0], c.t_stop, 1e-6 + 100 * rtol) << name(m) << " rtol " << rtol;
      EXPECT_NEAR(slips[0] - sticks[0], 1e-3, 1e-6 + 100 * rtol) << name(m) << " rtol " << rtol;
    }
}

// Fact: a 1-nm, ~20-us grazing contact is found by the explicit pairs at a tolerance that resolves it.
TEST(Methods, ExplicitGrazingContactFound) {
  const auto g = ref::grazing(1e-9);
  for (Method m : kExplicit) {
    const Solution s = simulate(g.p, with(m, 1e-11, 1e-14), 1.5 * g.t_peak, g.y0, {});
    const auto on = events_of(s, EventKind::ContactOn), off = events_of(s, EventKind::ContactOff);
    ASSERT_EQ(on.size(), 1u) << name(m);
    ASSERT_EQ(off.size(), 1u) << name(m);
    EXPECT_NEAR(on[0], g.t_peak - 0.5 * g.duration, 0.05 * g.duration) << name(m);
    EXPECT_NEAR(off[0], g.t_peak + 0.5 * g.duration, 0.05 * g.duration) << name(m);
  }
}

// Fact: all four methods integrate the same hybrid system: the same event sequence over 25 s of the paper's
// case with impact, event times close at a tight tolerance.
TEST(Methods, AllMethodsAgreeOnThePaperCase) {
  const Params p = ref::paper(true);
  const Solution base = simulate(p, with(Method::Bdf, 1e-11, 1e-13), 25.0, State{0, 0, 0, 0}, {});
  ASSERT_GT(base.events.size(), 5u);
  for (Method m : {Method::Adams, Method::DormandPrince, Method::Verner}) {
    const Solution s = simulate(p, with(m, 1e-11, 1e-13), 25.0, State{0, 0, 0, 0}, {});
    ASSERT_EQ(s.events.size(), base.events.size()) << name(m);
    for (std::size_t i = 0; i < s.events.size(); ++i) {
      EXPECT_EQ(s.events.kind[i], base.events.kind[i]) << name(m) << " event " << i;
      EXPECT_NEAR(s.events.t[i], base.events.t[i], 1e-5) << name(m) << " event " << i;
    }
  }
}

// Fact: the fixed-step option takes exactly ceil(T/h) steps of size h (no error control) between events.
TEST(Methods, FixedStepTakesTheGivenStep) {
  Params p = ref::paper(false);
  p.mu = 1e-12;  // frictionless and smooth: no events
  Options o = with(Method::DormandPrince, 1e-8, 1e-10);
  o.fixed_step = 1e-3;
  const Solution s = simulate(p, o, 1.0, State{0.01, -0.01, 0, 0}, {});
  EXPECT_EQ(s.events.size(), 0u);
  EXPECT_NEAR(static_cast<double>(s.stats.steps), 1000.0, 1.0);
  EXPECT_EQ(s.stats.error_test_failures, 0);
}

// Fact: tanh(x'/epsilon) friction converges to the switched solution as epsilon -> 0, at first order: the
// creep during the stick moves the bit by O(epsilon), with a stiff (BDF) and with an explicit solver.
TEST(Methods, RegularisedConvergesToSwitched) {
  const auto c = ref::coulomb_block();
  const double t_check = c.t_stop + c.t_stick + 0.05;  // in the slip after the first stick
  const Solution exact = simulate(c.p, with(Method::Bdf, 1e-11, 1e-13), t_check, c.y0, {});
  for (Method m : {Method::Bdf, Method::DormandPrince}) {
    std::vector<double> err;
    for (double eps : {1e-2, 1e-3, 1e-4, 1e-5}) {
      Options o = with(m, 1e-10, 1e-12);
      o.friction = Friction::Regularised;
      o.epsilon = eps;
      const Solution s = simulate(c.p, o, t_check, c.y0, {});
      EXPECT_EQ(s.events.size(), 0u) << "no bit modes, no events";
      double e = 0;
      for (int i = 0; i < 4; ++i) e = std::max(e, std::fabs(s.y_end[i] - exact.y_end[i]));
      err.push_back(e);
    }
    for (std::size_t k = 1; k < err.size(); ++k)
      EXPECT_LT(err[k], 0.3 * err[k - 1]) << name(m) << " error " << err[k] << " after " << err[k - 1];
    EXPECT_LT(err.back(), 1e-3) << name(m);
  }
}

// Fact: the regularised field's Jacobian (tanh width 1e-3 m/s) matches central differences, in slip and in
// the regularisation band, touching and free.
TEST(Methods, RegularisedJacobianMatchesDifferences) {
  for (auto reading : {AddedFriction::NormalForce, AddedFriction::Literal}) {
    Params p = ref::paper(true);
    p.added_friction = reading;
    const Model model(p, Friction::Regularised, 1e-3);
    for (double u : {0.3, 2e-4, -5e-4})
      for (ContactMode contact : {ContactMode::Free, ContactMode::Touching}) {
        const double y[4] = {0.01, p.gap + 1e-4, u - p.v, 0.5};
        const Mode mode{BitMode::SlipForward, contact};
        double J[16];
        model.jacobian(y, mode, J);
        for (int j = 0; j < 4; ++j) {
          const double h = 1e-8 * std::max(1e-3, std::fabs(y[j]));
          double yp[4], ym[4], fp[4], fm[4];
          std::copy(y, y + 4, yp), std::copy(y, y + 4, ym);
          yp[j] += h, ym[j] -= h;
          model.rhs(yp, mode, fp), model.rhs(ym, mode, fm);
          for (int i = 0; i < 4; ++i) {
            const double fd = (fp[i] - fm[i]) / (2 * h);
            EXPECT_NEAR(J[4 * i + j], fd, 1e-5 * std::max(1.0, std::fabs(fd))) << i << "," << j << " u " << u;
          }
        }
      }
  }
}

// Fact: the paper's step-end test switches at the first step end past the crossing, so the stop time errs by
// less than one step and the error shrinks with the step (fixed steps 1e-3, 1e-4, 1e-5 s).
TEST(Methods, StepEndErrorScalesWithStep) {
  const auto c = ref::coulomb_block();
  std::vector<double> err;
  for (double h : {1e-3, 1e-4, 1e-5}) {
    Options o = with(Method::DormandPrince, 1e-8, 1e-10);
    o.event_location = EventLocation::StepEnd;
    o.fixed_step = h;
    const Solution s = simulate(c.p, o, 1.0, c.y0, {});
    const auto sticks = events_of(s, EventKind::Stick), slips = events_of(s, EventKind::Slip);
    ASSERT_GE(sticks.size(), 1u) << "h " << h;
    ASSERT_GE(slips.size(), 1u) << "h " << h;
    const double e = sticks[0] - c.t_stop;
    EXPECT_GE(e, 0.0) << "switched at a step end after the crossing";
    EXPECT_LE(e, h * (1 + 1e-9)) << "within one step";
    EXPECT_NEAR(slips[0], c.t_stop + c.t_stick, 2 * h) << "h " << h;
    err.push_back(std::max(std::fabs(e), std::fabs(slips[0] - c.t_stop - c.t_stick)));
  }
  EXPECT_LT(err[2], err[0]);
  // Adaptive steps: no root location, so the error is set by the step the solver happens to take there.
  Options o = with(Method::Bdf, 1e-8, 1e-10);
  o.event_location = EventLocation::StepEnd;
  o.max_step = 1e-4;
  const Solution s = simulate(c.p, o, 1.0, c.y0, {});
  const auto sticks = events_of(s, EventKind::Stick);
  ASSERT_GE(sticks.size(), 1u);
  EXPECT_GE(sticks[0], c.t_stop);
  EXPECT_LE(sticks[0], c.t_stop + 1e-4 * (1 + 1e-9));
}

// Fact: the plain sign function on a fixed step holds the block near rest during the stick (the velocity
// chatters within a few h Fs/m1 of zero) and lets it go near the closed-form slip time; no events at all.
TEST(Methods, SignFrictionFixedStepChattersAtStick) {
  const auto c = ref::coulomb_block();
  const double h = 1e-5, fs = c.p.mu * c.p.m1 * c.p.g, chatter = h * fs / c.p.m1;
  Options o = with(Method::DormandPrince, 1e-8, 1e-10);
  o.friction = Friction::Sign;
  o.fixed_step = h;
  const auto t = grid(0.0, 1.0, 1e-4);
  const Solution s = simulate(c.p, o, 1.0, c.y0, t);
  EXPECT_EQ(s.events.size(), 0u);
  double worst_in_stick = 0;
  double t_resume = -1;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    const double u = s.y[4 * k + 2] + c.p.v;
    if (s.t[k] > c.t_stop + 0.01 && s.t[k] < c.t_stop + c.t_stick - 0.01)
      worst_in_stick = std::max(worst_in_stick, std::fabs(u));
    if (t_resume < 0 && s.t[k] > c.t_stop + 0.5 * c.t_stick && u > 10 * chatter) t_resume = s.t[k];
  }
  EXPECT_LT(worst_in_stick, 10 * chatter) << "chatter amplitude " << worst_in_stick;
  // u = k1 v (t - ts)^2 / (2 m1) reaches 10 h Fs/m1 about 6 ms after the exact slip time
  EXPECT_NEAR(t_resume, c.t_stop + c.t_stick + 0.006, 0.003);
}

// Fact: with the plain sign function the contact of eq 6 acts pointwise: the striker's release happens near
// the closed-form time (the first sample without contact force), for a step well below the contact period.
TEST(Methods, SignFrictionContactPointwise) {
  const auto f = ref::free_flight(0.1);
  Options o = with(Method::Verner, 1e-8, 1e-10);
  o.friction = Friction::Sign;
  o.fixed_step = 1e-6;
  const auto t = grid(0.0, 0.1, 1e-6);
  const Solution s = simulate(f.p, o, 0.1, f.y0, t);
  double t_on = -1, t_off = -1;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    if (t_on < 0 && s.contact_force[k] > 0) t_on = s.t[k];
    if (t_on > 0 && t_off < 0 && s.contact_force[k] == 0) t_off = s.t[k];
  }
  EXPECT_NEAR(t_on, f.t_on, 2e-6);
  EXPECT_NEAR(t_off, f.t_off, 2e-6);
}

// Fact: option combinations that make no sense are refused with the field named.
TEST(Methods, BadCombinationsThrow) {
  const auto c = ref::coulomb_block();
  auto expect_bad = [&](const Options& o, const std::string& field) {
    try {
      simulate(c.p, o, 0.1, c.y0, {});
      ADD_FAILURE() << "expected invalid_argument naming " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(field, 0), 0u) << e.what();
    }
  };
  Options o;
  o.friction = Friction::Regularised;  // no epsilon
  expect_bad(o, "epsilon");
  o = Options();
  o.epsilon = 1e-3;  // epsilon without regularisation
  expect_bad(o, "epsilon");
  o = Options();
  o.fixed_step = 1e-4;  // BDF with a fixed step
  expect_bad(o, "fixed_step");
  o = Options();
  o.method = Method::DormandPrince;
  o.friction = Friction::Sign;  // sign needs a fixed step
  expect_bad(o, "fixed_step");
  o.fixed_step = 1e-4;
  o.event_location = EventLocation::StepEnd;  // sign has no guards
  expect_bad(o, "event_location");
  o = Options();
  o.method = static_cast<Method>(7);
  expect_bad(o, "method");
}

// Fact: ARKODE failures arrive as typed errors: the step budget as BudgetError, a right-hand side that
// overflows as SolverError naming ERKStepEvolve and the flag.
TEST(Methods, ExplicitErrorsAreTyped) {
  const auto c = ref::coulomb_block();
  Options o = with(Method::DormandPrince, 1e-8, 1e-10);
  o.max_steps = 10;
  EXPECT_THROW(simulate(c.p, o, 1.0, c.y0, {}), BudgetError);
  o = with(Method::Verner, 1e-8, 1e-10);
  try {
    simulate(c.p, o, 1.0, State{1e306, 0, 0, 0}, {});
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    EXPECT_EQ(e.call(), "ERKStepEvolve");
    EXPECT_FALSE(e.flag().empty());
    EXPECT_FALSE(e.mode().empty());
  }
}

// Adversarial inputs to the core's Lyapunov option: an input the run cannot finish is refused before it starts.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "hybrid/lyapunov.hpp"
#include "reference/problems.hpp"
#include "vibrodrill/errors.hpp"
#include "vibrodrill/integrator.hpp"

using namespace vibrodrill;
namespace ref = vibrodrill::reference;

namespace {

Options lyapunov_options(double interval, long max_steps) {
  Options o;
  o.variational = true;
  o.lyapunov_interval = interval;
  o.max_steps = max_steps;
  return o;
}

}  // namespace

// Fact: every QR step restarts the integrator (at most one QR step a step), so more intervals than budgeted steps
// cannot finish; such an interval is an invalid_argument naming lyapunov_interval, its value and the bound
// t_end / budget, before anything runs (before: a BudgetError after a million steps at t = 3.5e-6 s of 1 s).
TEST(Adversarial, LyapunovIntervalBelowTheBudgetsBoundIsRefused) {
  const Params p = ref::paper(true);
  for (const double interval : {1e-300, 1e-12, 1e-7}) {
    try {
      simulate(p, lyapunov_options(interval, 0), 1.0, State{}, {});
      FAIL() << "lyapunov_interval = " << interval << " must be refused";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("lyapunov_interval = ", 0), 0u) << what;
      EXPECT_NE(what.find("must be >= 1e-06 s for t_end = 1.0 s and the step budget 1000000"), std::string::npos)
          << what;
    }
  }
  // The bound follows the budget given; the bound itself is necessary, not sufficient: Dormand-Prince runs at it
  // (BDF, which restarts at order 1, exhausts the same budget with a BudgetError carrying its partial run).
  EXPECT_THROW(simulate(p, lyapunov_options(1e-4, 2000), 1.0, State{}, {}), std::invalid_argument);
  Options o = lyapunov_options(1e-5, 50'000);
  o.method = Method::DormandPrince;
  const Solution s = simulate(p, o, 0.5, State{}, {});
  EXPECT_TRUE(s.complete);
  EXPECT_GT(s.lyapunov_times.size(), 5000u);
  // A fixed step takes t_end / fixed_step steps whatever the interval: no bound, a QR step at most each step.
  Options f = lyapunov_options(1e-6, 5000);
  f.method = Method::DormandPrince;
  f.fixed_step = 1e-4;
  const Solution fixed = simulate(p, f, 0.1, State{}, {});
  EXPECT_TRUE(fixed.complete);
  EXPECT_NEAR(static_cast<double>(fixed.lyapunov_times.size()), 1000.0, 2.0);
}

// Fact: the recorder reserves every column for all of t_eval up front; a run stopped early (here cancelled at
// its first poll) carries a partial Solution whose columns hold only its samples, not the reservation (before:
// the capacity of all 2^20 samples for the few taken).
TEST(Adversarial, PartialSolutionReleasesTheUnusedSampleReservation) {
  const Params p = ref::paper(true);
  std::vector<double> t_eval(1u << 20);
  for (std::size_t k = 0; k < t_eval.size(); ++k) t_eval[k] = 100.0 * static_cast<double>(k) / (t_eval.size() - 1);
  Options o;
  o.energy = true;
  try {
    simulate(p, o, 100.0, State{}, t_eval, [] { return true; });
    FAIL() << "a cancel hook returning true must stop the run";
  } catch (const Interrupted& e) {
    ASSERT_TRUE(e.partial());
    const Solution& s = *e.partial();
    ASSERT_LT(s.t.size(), t_eval.size());
    EXPECT_EQ(s.t.capacity(), s.t.size());
    EXPECT_EQ(s.y.capacity(), s.y.size());
    EXPECT_EQ(s.x_abs.capacity(), s.x_abs.size());
    EXPECT_EQ(s.friction.capacity(), s.friction.size());
    EXPECT_EQ(s.contact_force.capacity(), s.contact_force.size());
    EXPECT_EQ(s.bit_mode.capacity(), s.bit_mode.size());
    EXPECT_EQ(s.contact.capacity(), s.contact.size());
    EXPECT_EQ(s.energy.capacity(), s.energy.size());
  }
}

// Fact: a QR step comes once Phi has stretched by kMaxStretch (at the next tested point), before its interval is due (the sums are
// additive, so it changes nothing but rounding), and not otherwise; the log sums stay exact and finite.
TEST(Adversarial, LyapunovReorthonormalisesAStretchedFrameBeforeItsInterval) {
  Mode slip;
  slip.bit = BitMode::SlipForward;
  detail::Lyapunov l(1e300, slip, 1e-8, 1e-10);
  std::array<double, 16> phi{};
  for (int i = 0; i < 4; ++i) phi[static_cast<std::size_t>(5 * i)] = 1.0;
  // The stretch is tested every kStretchCheck points: true at the first tested point past the bound.
  const auto points_to_qr = [&](double t0) {
    for (long k = 1; k <= detail::Lyapunov::kStretchCheck; ++k)
      if (l.update(t0 + static_cast<double>(k), slip, phi.data())) return k;
    return 0L;
  };
  phi[0] = 1e7;  // within the bound: no QR step
  EXPECT_EQ(points_to_qr(0.0), 0L);
  phi[0] = 1e9;  // beyond it
  EXPECT_EQ(points_to_qr(10.0), detail::Lyapunov::kStretchCheck);
  EXPECT_DOUBLE_EQ(l.log_sums()[0], std::log(1e9));
  EXPECT_EQ(l.log_sums()[1], 0.0);
  EXPECT_DOUBLE_EQ(phi[0], 1.0);
  phi[15] = 1e-9;  // a contracting direction far below the others
  EXPECT_EQ(points_to_qr(20.0), detail::Lyapunov::kStretchCheck);
  EXPECT_DOUBLE_EQ(l.log_sums()[3], std::log(1e-9));
}

// Fact: a frame that shrinks uniformly (every exponent negative, a stable equilibrium) is re-orthonormalised once it
// falls below the scale its tolerances resolve, rtol + atol / s within kShrinkPrecisionLoss of the unit frame's
// rtol + atol, before its interval; the log sums carry the shrink exactly.
TEST(Adversarial, LyapunovReorthonormalisesAShrinkingFrameBeforeItFallsUnderTheTolerances) {
  const double rtol = 1e-8, atol = 1e-10;
  const double s_min = detail::Lyapunov::smallest_scale(rtol, atol);
  EXPECT_NEAR((rtol + atol / s_min) / (rtol + atol), detail::Lyapunov::kShrinkPrecisionLoss, 1e-12);
  // an atol far above rtol: the frame shrinks by kShrinkPrecisionLoss at most
  EXPECT_NEAR(detail::Lyapunov::smallest_scale(1e-12, 1e-3), 1.0 / detail::Lyapunov::kShrinkPrecisionLoss, 1e-9);
  Mode slip;
  slip.bit = BitMode::SlipForward;
  detail::Lyapunov l(1e300, slip, rtol, atol);
  std::array<double, 16> phi{};
  const auto uniform = [&](double s) {
    for (int i = 0; i < 4; ++i) phi[static_cast<std::size_t>(5 * i)] = s;
  };
  const auto points_to_qr = [&](double t0) {
    for (long k = 1; k <= detail::Lyapunov::kStretchCheck; ++k)
      if (l.update(t0 + static_cast<double>(k), slip, phi.data())) return k;
    return 0L;
  };
  uniform(2.0 * s_min);  // shrunk, but resolved: no QR step
  EXPECT_EQ(points_to_qr(0.0), 0L);
  uniform(0.5 * s_min);  // below the scale: a QR step at the next tested point
  EXPECT_EQ(points_to_qr(10.0), detail::Lyapunov::kStretchCheck);
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(l.log_sums()[static_cast<std::size_t>(i)], std::log(0.5 * s_min));
  EXPECT_DOUBLE_EQ(phi[0], 1.0);
}

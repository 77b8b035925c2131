// Adversarial inputs to the core's Lyapunov option: an input the run cannot finish is refused before it starts.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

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
}
